#!/usr/bin/env bash
# `headclone batch --shard auto` under a real scheduler (issue #27): brings up a one-node Slurm
# cluster on this machine, runs deploy/slurm/headclone-batch.sbatch as an array of 4 tasks over
# 16 copies of each Lee Perry-Smith scan (32 inputs), and checks that the merged outputs are
# byte-identical (timings aside) to one local `batch -j 2` of the same inputs; then runs the array
# again, cancels one task (scancel) after its first scans, resubmits it alone, and checks that the
# resubmitted task converts exactly what was left and the outputs are identical again. Prints the
# throughput of the array against `batch -j 2`. Tears the cluster down on exit.
#
#   sudo tools/slurm_check.sh [BINARY] [--install] [--keep]
#
# Root (slurmd runs jobs as their user; munged, slurmctld and slurmd run as root here). Debian's
# slurm-wlm and munge must be installed (--install runs apt-get for them). The cluster is private:
# its own munge key and socket, slurm.conf, state, logs and ports (chosen at random, 20000-39999)
# in a temporary folder; nothing in /etc is touched and no systemd unit is started. The data:
# ../shared/data/scans/lee-perry-smith (the scans are linked, the texture copied: the readers
# refuse a texture linked from outside the model's folder). --keep leaves the folder (printed).
# Not run by CI: docs/range_scans.md says why. Exit 0 when every check passed, 1 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$(pwd)"
bin="build/headclone"
install=0
keep=0
for a in "$@"; do
  case "$a" in
    --install) install=1 ;;
    --keep) keep=1 ;;
    *) bin="$a" ;;
  esac
done
bin="$(realpath "$bin")"
lps="$repo/../shared/data/scans/lee-perry-smith"
copies=16
tasks=4

say() { echo "slurm_check: $*"; }
die() { say "FAILED: $*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || die "run as root (slurmd and munged are started here)"
[ -x "$bin" ] || die "no headclone binary at $bin"
[ -f "$lps/lps_front_scan.wrl" ] || die "no Lee Perry-Smith scans in $lps"
if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
  [ "$install" = 1 ] || die "slurm-wlm and munge are not installed (apt-get install slurm-wlm munge, or --install)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge
fi

work="$(mktemp -d /tmp/slurm_check.XXXXXX)"
chmod 755 "$work"
export SLURM_CONF="$work/slurm.conf"
teardown() {
  set +e
  if [ -f "$work/slurmctld.pid" ]; then  # the jobs first: their slurmstepd outlive slurmd
    scancel --quiet --full --user=root > /dev/null 2>&1
    for _ in $(seq 50); do
      [ -z "$(squeue -h -o %i 2> /dev/null)" ] && break
      sleep 0.2
    done
  fi
  for p in slurmd slurmctld; do
    [ -f "$work/$p.pid" ] && kill "$(cat "$work/$p.pid")" 2> /dev/null
  done
  sleep 1
  [ -f "$work/munge/munged.pid" ] && kill "$(cat "$work/munge/munged.pid")" 2> /dev/null
  if [ "$keep" = 1 ]; then say "kept $work"; else rm -rf "$work"; fi
}
trap teardown EXIT

# --- the cluster -----------------------------------------------------------------------------
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log" "$work/logs"
chmod 755 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/munge.sock" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/munged.seed" \
  --log-file="$work/log/munged.log"
host="$(hostname -s)"
port=$((20000 + RANDOM % 10000 * 2))
cat > "$SLURM_CONF" << EOF
ClusterName=headclone-check
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
KillWait=60
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=check Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  sinfo -h -o %T 2> /dev/null | grep -q idle && break
  sleep 0.5
done
sinfo -h -o %T | grep -q idle || die "the node did not come up (logs in $work/log; use --keep)"
say "cluster up: $host, $(nproc) CPUs, ports $port-$((port + 1)), $SLURM_CONF"

# --- the inputs and the local reference -------------------------------------------------------
mkdir -p "$work/in"
cp "$lps/Map-COL.jpg" "$work/in/"
for k in $(seq -w 1 $copies); do
  ln -s "$lps/lps_front_scan.wrl" "$work/in/lps_front_scan_$k.wrl"
  ln -s "$lps/lps_full_scan.wrl" "$work/in/lps_full_scan_$k.wrl"
done
inputs=$((2 * copies))
now() { date +%s.%N; }
local_batch() {  # OUT: its wall time in seconds (the peak memory in $work/OUT.rss, kB)
  local t0
  t0=$(now)
  /usr/bin/time -f %M -o "$work/$(basename "$1").rss" "$bin" -q batch "$work/in" --out "$1" -j 2 ||
    die "the local batch failed"
  echo "$(now) - $t0" | bc
}
local_s=$(local_batch "$work/local")
say "local batch -j 2: $inputs inputs in $local_s s (peak RSS $(cat "$work/local.rss") kB)"

# Every output of the local batch and of OUT, compared (JSON without its timings, the output
# folders' paths made relative); OUT's merged batch.json must list the same inputs, outputs,
# statuses (skipped counts as ok: an output of an earlier run) and errors.
compare() {  # OUT
  python3 - "$work/local" "$1" << 'PY'
import json, os, sys
local, out = sys.argv[1], sys.argv[2]
def is_timing(k): return k == "seconds" or k.endswith("_seconds") or k.startswith("seconds_")
def clean(v, root):
    if isinstance(v, dict): return {k: clean(x, root) for k, x in v.items() if not is_timing(k)}
    if isinstance(v, list): return [clean(x, root) for x in v]
    if isinstance(v, str) and v.startswith(root): return v[len(root):]
    return v
own = lambda n: n == "batch.json" or n == "batch-rerun.txt" or n.startswith("batch-shard-") \
    or n.startswith(".headclone")
bad = []
folders = sorted(n for n in os.listdir(local) if not own(n))
theirs = sorted(n for n in os.listdir(out) if not own(n))
if folders != theirs: bad.append(f"folders differ: {sorted(set(folders) ^ set(theirs))}")
files = 0
for d in folders:
    for name in sorted(os.listdir(os.path.join(local, d))):
        a, b = os.path.join(local, d, name), os.path.join(out, d, name)
        if not os.path.isfile(b): bad.append(f"{d}/{name}: missing"); continue
        files += 1
        if name.endswith(".json"):
            same = clean(json.load(open(a)), local) == clean(json.load(open(b)), out)
        else:
            same = open(a, "rb").read() == open(b, "rb").read()
        if not same: bad.append(f"{d}/{name}: differs")
    if sorted(os.listdir(os.path.join(local, d))) != sorted(os.listdir(os.path.join(out, d))):
        bad.append(f"{d}: other files")
ref, merged = json.load(open(os.path.join(local, "batch.json"))), json.load(open(os.path.join(out, "batch.json")))
def items(report, root):
    return [(clean(i["input"], root), clean(i["output"], root),
             "ok" if i["status"] == "skipped" else i["status"], i["error"], i["exit_code"])
            for i in report["items"]]
if items(ref, local) != items(merged, out): bad.append("merged batch.json: its items differ")
if not merged["ok"] or merged["failed"] or merged["pending"]: bad.append("merged batch.json: not ok")
for b in bad: print("  " + b)
print(f"  {len(folders)} output folders, {files} files compared, {len(bad)} differences")
sys.exit(1 if bad else 0)
PY
}

# --- an array of 4 tasks ----------------------------------------------------------------------
sbatch_script="$repo/deploy/slurm/headclone-batch.sbatch"
submit() {  # ARRAY OUT [extra sbatch options]: the job id
  local array="$1" out="$2"
  shift 2
  HEADCLONE="$bin" sbatch --parsable --array="$array" --cpus-per-task=1 \
    --output="$work/logs/%x-%A_%a.log" --export=ALL "$@" "$sbatch_script" "$out" "$work/in"
}
wait_job() {  # JOB
  while [ -n "$(squeue -h -j "$1" -o %i 2> /dev/null)" ]; do sleep 0.2; done
}
t0=$(now)
job=$(submit 0-$((tasks - 1)) "$work/array")
wait_job "$job"
array_s=$(echo "$(now) - $t0" | bc)
say "array $job: $tasks tasks (-j 1 each, $(nproc) at a time) in $array_s s from sbatch to the last task's end"
"$bin" batch --merge "$work/array" || die "the merge of the array's shards failed"
compare "$work/array" || die "the array's outputs differ from the local batch's"
local2_s=$(local_batch "$work/local2")
say "local batch -j 2 again, after the array: $local2_s s"
shard_s=$(python3 -c "import json; print(' '.join('%.1f' % json.load(open('$work/array/batch-shard-%d-of-$tasks.json' % i))['seconds'] for i in range($tasks)))")
say "each shard's own time (s): $shard_s"

# --- one task cancelled, resubmitted alone ----------------------------------------------------
victim=1
job=$(submit 0-$((tasks - 1)) "$work/cancel")
log="$work/logs/headclone-batch-${job}_$victim.log"
for _ in $(seq 600); do  # until the victim has finished two scans
  grep -q '^\[2/' "$log" 2> /dev/null && break
  sleep 0.1
done
grep -q '^\[2/' "$log" || die "task $victim did not get going ($log)"
scancel "${job}_$victim"
wait_job "$job"
report="$work/cancel/batch-shard-$victim-of-$tasks.json"
read -r cancelled pending converted < <(python3 -c "import json; r = json.load(open('$report')); print(r['cancelled'], r['pending'], r['converted'])")
say "task $victim cancelled after $converted scans: cancelled=$cancelled, $pending pending"
[ "$cancelled" = True ] && [ "$pending" -gt 0 ] || die "the cancelled task left nothing pending ($report)"
set +e
"$bin" -q batch --merge "$work/cancel"
code=$?
set -e
[ "$code" = 4 ] || die "the merge with inputs pending exited $code, not 4"
rerun=$(wc -l < "$work/cancel/batch-rerun.txt")
[ "$rerun" = "$pending" ] || die "batch-rerun.txt lists $rerun inputs, not the $pending pending"
grep -q '"rerun_shards": \[' "$work/cancel/batch.json" || die "no rerun_shards in batch.json"
job=$(submit $victim "$work/cancel" --export=ALL,HEADCLONE_SHARDS=$tasks)
wait_job "$job"
read -r skipped converted < <(python3 -c "import json; r = json.load(open('$report')); print(r['skipped'], r['converted'])")
say "task $victim resubmitted alone: $converted converted, $skipped skipped"
[ "$converted" = "$pending" ] || die "the resubmitted task converted $converted, not the $pending left"
"$bin" batch --merge "$work/cancel" || die "the merge after the resubmission failed"
compare "$work/cancel" || die "the outputs after the resubmission differ from the local batch's"

python3 - "$inputs" "$local_s" "$local2_s" "$array_s" << 'PY'
import sys
n, local, local2, array = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
rates = [60 * n / local, 60 * n / local2]
mean = sum(rates) / 2
print(f"slurm_check: throughput: local batch -j 2 {rates[0]:.0f} and {rates[1]:.0f} scans/min "
      f"(before and after the array); the Slurm array of 4 tasks {60 * n / array:.0f} scans/min, "
      f"sbatch to the last task's end ({60 * n / array / mean:.2f} times the local mean)")
PY
say "all checks passed"
