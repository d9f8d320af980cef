# The merge after deploy/k8s/headclone-batch-job.yaml has ended (no pod active): the shards'
# reports in /data/heads combined into /data/heads/batch.json, and the inputs to redo listed in
# /data/heads/batch-rerun.txt. Exit 0 when every input was converted; otherwise the highest exit
# code among the failures (4 when inputs are only pending). docs/range_scans.md.
apiVersion: batch/v1
kind: Job
metadata:
  name: headclone-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: headclone
          image: registry.example/headclone:latest
          command: [headclone, batch, --merge, /data/heads]
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: scans}
