#!/usr/bin/env bash
# Proves that a restructuring changed no output: runs two headclone binaries on the same jobs and
# compares every file they write, byte for byte. JSON files are compared with their timings left
# out (keys named seconds, seconds_*, *_seconds: they differ run to run), and
# "output"/"input" paths are made relative to each run's folder; the lock files (a process id)
# are not compared.
#
#   tools/compare_builds.sh OLD_BINARY [NEW_BINARY] [--quick]
#   OLD_GENERIC_MODELS=DIR tools/compare_builds.sh ...   (the old binary reads its generic head
#                                                       from DIR, e.g. `git archive REV
#                                                       generic_models | tar -x -C /tmp/old`)
#
# NEW_BINARY defaults to build/headclone. The jobs: the demo subject (photos -> head), its
# animation (frames and animation.glb), the demo clone fitted again as a scan, the generic head
# converted and rendered, and, with ../shared/data present, both Lee Perry-Smith scans (scan and
# a two-scan batch) and the LPS studio photo pair. --quick leaves out the LPS full scan and the
# batch. Exit 0 when every output is identical, 1 with the differing files listed otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
old="${1:?usage: tools/compare_builds.sh OLD_BINARY [NEW_BINARY] [--quick]}"
new="build/headclone"
quick=0
for a in "${@:2}"; do
  if [ "$a" = "--quick" ]; then quick=1; else new="$a"; fi
done
old="$(realpath "$old")"
new="$(realpath "$new")"
work="$(mktemp -d /tmp/compare_builds.XXXXXX)"
trap 'rm -rf "$work"' EXIT
lps=../shared/data/scans/lee-perry-smith
pair=../shared/data/bench/lps

run_jobs() {  # BINARY OUT (HEADCLONE_GENERIC_MODELS: the generic head that binary reads)
  local models="${HEADCLONE_GENERIC_MODELS:-generic_models}"
  local hc="$1" out="$2"
  mkdir -p "$out"
  "$hc" -q demo --out "$out/demo" --size 512
  "$hc" -q animate "$out/demo" --script examples/expressions.txt -o "$out/anim" --size 256 \
    --view three-quarter
  "$hc" -q scan "$out/demo/head.obj" --out "$out/demo_scan"
  "$hc" -q convert "$models/generic_head.wrl" "$out/generic_head.glb" --mpa-targets
  "$hc" -q render "$out/generic_head.glb" -o "$out/generic_head.png" --view three-quarter \
    --size 384
  if [ -f "$lps/lps_front_scan.wrl" ]; then
    "$hc" -q scan "$lps/lps_front_scan.wrl" --out "$out/lps_front"
    if [ "$quick" = 0 ]; then
      "$hc" -q scan "$lps/lps_full_scan.wrl" --out "$out/lps_full"
      "$hc" -q batch "$lps/lps_front_scan.wrl" "$lps/lps_full_scan.wrl" --out "$out/lps_batch" \
        -j 2
    fi
  fi
  if [ -f "$pair/front.png" ]; then
    "$hc" -q photos --front "$pair/front.png" --side "$pair/side.png" --out "$out/lps_photos"
  fi
}

echo "old: $old"
echo "new: $new"
for side in old new; do
  bin="$old"; [ "$side" = new ] && bin="$new"
  echo "running $side ..."
  if [ "$side" = old ] && [ -n "${OLD_GENERIC_MODELS:-}" ]; then
    HEADCLONE_GENERIC_MODELS="$(realpath "$OLD_GENERIC_MODELS")" run_jobs "$bin" "$work/$side"
  else
    run_jobs "$bin" "$work/$side"
  fi
done

python3 - "$work/old" "$work/new" <<'EOF'
import json, os, sys

old_root, new_root = sys.argv[1], sys.argv[2]

def is_timing(key):
    return key == "seconds" or key.endswith("_seconds") or key.startswith("seconds_")

def clean(value, root):
    if isinstance(value, dict):
        return {k: clean(v, root) for k, v in value.items() if not is_timing(k)}
    if isinstance(value, list):
        return [clean(v, root) for v in value]
    if isinstance(value, str) and value.startswith(root):
        return value[len(root):]
    return value

def diff_paths(a, b, path=""):
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{path}/{k} (only in {'old' if k in a else 'new'})")
            else:
                out += diff_paths(a[k], b[k], f"{path}/{k}")
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += diff_paths(x, y, f"{path}[{i}]")
        return out
    return [] if a == b else [f"{path}: {json.dumps(a)[:60]} -> {json.dumps(b)[:60]}"]

def files(root):
    out = set()
    for d, _, names in os.walk(root):
        for n in names:
            out.add(os.path.relpath(os.path.join(d, n), root))
    return out

a, b = files(old_root), files(new_root)
bad = []
for rel in sorted(a ^ b):
    bad.append(f"only in {'old' if rel in a else 'new'}: {rel}")
for rel in sorted(a & b):
    pa, pb = os.path.join(old_root, rel), os.path.join(new_root, rel)
    if os.path.basename(rel) == ".headclone.lock":
        continue  # the running process's id
    if rel.endswith(".json"):
        with open(pa) as fa, open(pb) as fb:
            ja, jb = clean(json.load(fa), old_root), clean(json.load(fb), new_root)
        same = ja == jb
        if not same:
            paths = diff_paths(ja, jb)
            bad.append(f"differs: {rel}: " + "; ".join(paths[:5]) +
                       (f" (+{len(paths) - 5} more)" if len(paths) > 5 else ""))
            continue
    else:
        with open(pa, "rb") as fa, open(pb, "rb") as fb:
            same = fa.read() == fb.read()
    if not same:
        bad.append(f"differs: {rel}")
print(f"{len(a & b)} files compared")
for line in bad:
    print(line)
sys.exit(1 if bad else 0)
EOF
echo "all outputs identical"
