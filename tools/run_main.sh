#!/usr/bin/env bash
# README command 1: sets up, builds and runs headclone's main job on its built-in default input:
# `headclone demo` makes a known synthetic subject, photographs it, clones it from the photos and
# reports the shape error against the truth, then plays examples/expressions.txt on the clone and
# writes a web page of it.
# The clone is then read back as a range scan (`headclone scan`), the Lee Perry-Smith scans are
# batch-converted when ../shared/data is present, and the generic head is converted and rendered.
# Outputs go to out/ (or the folder given as the first argument).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
out="${1:-out}"
mkdir -p "$out"
hc=./build/headclone
$hc demo --out "$out/demo"
$hc animate "$out/demo" --script examples/expressions.txt -o "$out/demo_animation" \
  --size 384 --view three-quarter --video "$out/demo_animation/expressions.mp4"
# The clone and its expressions as a web page (docs/web.md; serve it with an http server).
$hc web "$out/demo_animation" --out "$out/demo_web" ||
  echo "main job: the web page was not written (the error above says why)"
# The range-scan path on a built-in input: the demo clone read back as a scan (OBJ, textured).
$hc scan "$out/demo/head.obj" --out "$out/demo_scan"
# With the shared test data present, the two Lee Perry-Smith scans as a batch.
lps=../shared/data/scans/lee-perry-smith
if [ -f "$lps/lps_front_scan.wrl" ]; then
  $hc batch "$lps/lps_front_scan.wrl" "$lps/lps_full_scan.wrl" --out "$out/lps_heads" -j 2
fi
$hc convert generic_models/generic_head.wrl "$out/generic_head.glb" --mpa-targets
for view in front side three-quarter; do
  $hc render "$out/generic_head.glb" -o "$out/generic_head_$view.png" --view "$view" --size 768
done
echo "main job: outputs in $out/ (demo/preview.png shows the photos, the points and the clone;"
echo "          demo_animation/ has the clone's expression frames, a video and animation.glb;"
echo "          demo_web/ shows it in a browser: python3 -m http.server -d $out/demo_web 8000;"
echo "          demo_scan/ is the clone fitted again as a range scan; lps_heads/ the LPS scans)"
