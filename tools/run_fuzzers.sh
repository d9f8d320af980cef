#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ in build-fuzz/ (clang, ASan + UBSan; only the harnesses
# and the libraries they link) and replays each over its seed corpus fuzz/corpus/<name>/: any
# crash, leak, UBSan report or timeout fails the run (CI runs this). With --long or --runs it
# fuzzes instead, writing new inputs and crash files under $HEADCLONE_FUZZ_WORK (default
# /tmp/headclone-fuzz), never into fuzz/corpus. docs/hardening.md describes both.
# Usage: tools/run_fuzzers.sh [--no-build] [--long SECONDS] [--runs N] [--keep-going] [HARNESS...]
#   e.g. tools/run_fuzzers.sh                     (replay every harness: CI)
#        tools/run_fuzzers.sh --long 3600 vrml    (fuzz the VRML/Inventor harness for an hour)
# --keep-going fuzzes in a child process (libFuzzer -fork=1) that is restarted after a crash,
# leak, out-of-memory or timeout (each saved under $HEADCLONE_FUZZ_WORK/<harness>/) instead of
# stopping at the first one.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

mode=replay build=1 limits=() keep_going=()
harnesses=()
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) build=0 ;;
    --keep-going) keep_going=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1) ;;
    --long) mode=long limits+=("-max_total_time=${2:?--long needs SECONDS}"); shift ;;
    --runs) mode=long limits+=("-runs=${2:?--runs needs N}"); shift ;;
    -h | --help) sed -n '2,12p' "$0"; exit 0 ;;
    -*) echo "run_fuzzers: unknown option $1" >&2; exit 2 ;;
    *) harnesses+=("$1") ;;
  esac
  shift
done
all=(vrml obj ply glb image fap script features)
[ ${#harnesses[@]} -gt 0 ] || harnesses=("${all[@]}")

# The largest input each harness is fuzzed with (text formats: 64 KB).
max_len() {
  case "$1" in
    image) echo 16384 ;;
    *) echo 65536 ;;
  esac
}

if [ "$build" = 1 ]; then
  bash tools/setup.sh
  start=$(date +%s)
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_COMPILER=clang++ -DHEADCLONE_BUILD_FUZZERS=ON -DHEADCLONE_BUILD_TESTS=OFF > /dev/null
  # The build runs make_face_detector (instrumented too): no leak report from it.
  ASAN_OPTIONS=detect_leaks=0 cmake --build build-fuzz --target fuzzers -j"$(nproc)"
  echo "run_fuzzers: built in $(($(date +%s) - start)) s"
fi

work=${HEADCLONE_FUZZ_WORK:-/tmp/headclone-fuzz}
mkdir -p "$work"
# Process-lifetime allocations inside third-party libraries are not leaks (fuzz/lsan.supp).
export LSAN_OPTIONS="suppressions=$root/fuzz/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
common=(-rss_limit_mb=2048 -timeout=10)

passed=0 failed=0
for h in "${harnesses[@]}"; do
  bin="$root/build-fuzz/fuzz/fuzz_$h"
  corpus="$root/fuzz/corpus/$h"
  if [ ! -x "$bin" ] || [ ! -d "$corpus" ]; then
    echo "run_fuzzers: $h: no harness $bin or corpus $corpus" >&2
    failed=$((failed + 1))
    continue
  fi
  mkdir -p "$work/$h/corpus"
  log="$work/$h/$mode.log"
  start=$(date +%s)
  if [ "$mode" = replay ]; then
    # Each seed once (files given one by one: libFuzzer runs them and exits).
    cmd=("$bin" "${common[@]}" "-artifact_prefix=$work/$h/" "$corpus"/*)
  else
    cmd=("$bin" "${common[@]}" "${limits[@]}" "-max_len=$(max_len "$h")" -print_final_stats=1
         "${keep_going[@]}" "-artifact_prefix=$work/$h/" "$work/$h/corpus" "$corpus")
  fi
  # A finding is a failure even when --keep-going made libFuzzer carry on past it.
  findings() { find "$work/$h" -maxdepth 1 -name 'crash-*' -o -name 'leak-*' -o -name 'oom-*' -o -name 'timeout-*' | wc -l; }
  before=$(findings)
  if (cd "$work/$h" && "${cmd[@]}") > "$log" 2>&1 && [ "$(findings)" = "$before" ]; then
    result=ok passed=$((passed + 1))
  else
    result=FAILED failed=$((failed + 1))
    tail -n 60 "$log" >&2
  fi
  # In-process runs end with stat:: lines, --keep-going runs with a "#N: cov: ..." line.
  stats=$( (grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$log" ||
    grep -E '^#[0-9]+: cov:' "$log" | tail -n 1) | sed 's/^stat:://' | tr -s ' \n' ' ' || true)
  echo "run_fuzzers: $h: $result in $(($(date +%s) - start)) s ${stats}(log: $log)"
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
