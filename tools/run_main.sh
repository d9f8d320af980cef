#!/usr/bin/env bash
# README command 1: sets up, builds and runs headclone's main job on its built-in default input.
# Until the photo pipeline lands (issue #4 makes this `headclone demo`), the main job is what
# exists end to end: the generic head is inspected, converted to glTF, Open Inventor and OBJ, and
# rendered from three views. Outputs go to out/ (or the folder given as the first argument).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
out="${1:-out}"
mkdir -p "$out"
hc=./build/headclone
$hc info generic_models/generic_head.wrl
$hc convert generic_models/generic_head.wrl "$out/generic_head.glb"
$hc convert generic_models/generic_head.wrl "$out/generic_head.iv"
$hc convert generic_models/generic_head.wrl "$out/generic_head.obj"
for view in front side three-quarter; do
  $hc render "$out/generic_head.glb" -o "$out/generic_head_$view.png" --view "$view" --size 768
done
echo "main job: outputs in $out/"
