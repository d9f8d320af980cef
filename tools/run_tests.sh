#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (README command 2; CI runs this).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
# The Khronos glTF validator for the .glb tests (npm; the tests skip with a message without it).
if command -v npm > /dev/null 2>&1; then
  (cd tools/gltf_validator && npm ci --no-audit --no-fund --loglevel=error) ||
    echo "run_tests: gltf-validator could not be installed; its tests will skip"
fi
ctest --test-dir build --output-on-failure -j"$(nproc)"
