# headclone batch as a Kubernetes Indexed Job (Kubernetes 1.29 or later: backoffLimitPerIndex):
# pod I of N converts shard I/N of /data/scans into /data/heads. `--shard auto` reads
# JOB_COMPLETION_INDEX; a pod is not told the Job's completions, so --shard-count repeats them:
# keep completions, parallelism and --shard-count equal. docs/range_scans.md has the procedure:
#
#   kubectl apply -f deploy/k8s/headclone-batch-job.yaml
#   kubectl wait --for=jsonpath='{.status.active}'=0 --timeout=24h job/headclone-batch
#   kubectl apply -f deploy/k8s/headclone-merge-job.yaml     # headclone batch --merge
#   kubectl logs -f job/headclone-merge
#
# Exit codes 2-5 (bad options; inputs that failed, which the shard's report lists) fail that
# index only, without retries: a malformed scan stays malformed, and the merge lists it. Any
# other failure (exit 143 on SIGTERM, an OOM kill) is retried up to backoffLimitPerIndex times,
# and an evicted or pre-empted pod without counting; with --resume a retried pod converts only
# what its shard has left. The volume must be one every pod can write (ReadWriteMany: NFS,
# CephFS): the shards share the output folder and its lock (flock; NFSv4 passes it on to the
# server). Set the image to your build of headclone.
apiVersion: batch/v1
kind: Job
metadata:
  name: headclone-batch
spec:
  completions: 16
  parallelism: 16
  completionMode: Indexed
  backoffLimitPerIndex: 3
  podFailurePolicy:
    rules:
      - action: FailIndex
        onExitCodes: {containerName: headclone, operator: In, values: [2, 3, 4, 5]}
      - action: Ignore
        onPodConditions: [{type: DisruptionTarget}]
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: headclone
          image: registry.example/headclone:latest
          command: [headclone, batch, /data/scans, --out, /data/heads, --resume, -j, "2",
                    --shard, auto, --shard-count, "16"]
          resources:
            requests: {cpu: "2", memory: 4Gi}
            limits: {cpu: "2", memory: 4Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: scans}
