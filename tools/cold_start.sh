#!/usr/bin/env bash
# Cold start of two headclone binaries, measured the honest way (issue #25): whole processes,
# wall time, the two binaries taking turns on the same inputs so that the host's load falls on
# both alike. Jobs: `photos` on the studio LPS pair (../shared/data/bench/lps) and `demo`.
# Prints every run with the host's 1-minute load, then per job the medians and new/old.
#
#   tools/cold_start.sh OLD_BINARY [NEW_BINARY] [--runs N]     (NEW: build/headclone; N: 5)
set -euo pipefail
cd "$(dirname "$0")/.."
old="${1:?usage: tools/cold_start.sh OLD_BINARY [NEW_BINARY] [--runs N]}"
new=build/headclone
runs=5
shift
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    *) new="$1"; shift ;;
  esac
done
pair=../shared/data/bench/lps
[ -f "$pair/front.png" ] || { echo "cold_start.sh: $pair/front.png is missing" >&2; exit 2; }
work="$(mktemp -d /tmp/cold_start.XXXXXX)"
trap 'rm -rf "$work"' EXIT
log="$work/runs.txt"

wall() {  # seconds the command takes
  local s e
  s=$(date +%s.%N)
  "$@" > /dev/null
  e=$(date +%s.%N)
  echo "$e - $s" | bc
}

for ((i = 1; i <= runs; ++i)); do
  for side in old new; do
    bin="$old"; [ "$side" = new ] && bin="$new"
    out="$work/$side$i"
    t=$(wall "$bin" -q photos --front "$pair/front.png" --side "$pair/side.png" --out "$out/p")
    echo "photos $side $t load $(cut -d' ' -f1 /proc/loadavg)" | tee -a "$log"
    t=$(wall "$bin" -q demo --out "$out/d")
    echo "demo $side $t load $(cut -d' ' -f1 /proc/loadavg)" | tee -a "$log"
    rm -rf "$out"
  done
done
python3 - "$log" <<'EOF'
import statistics, sys
runs = {}
for line in open(sys.argv[1]):
    job, side, t = line.split()[:3]
    runs.setdefault((job, side), []).append(float(t))
for job in ("photos", "demo"):
    o, n = statistics.median(runs[(job, "old")]), statistics.median(runs[(job, "new")])
    print(f"{job}: old median {o:.2f} s, new median {n:.2f} s, new/old {n / o:.3f}")
EOF
