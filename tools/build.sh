#!/usr/bin/env bash
# Installs the Debian packages headclone needs (tools/setup.sh), installs three.js for
# `headclone web` (npm ci in web/, from its package-lock.json), configures and builds headclone in
# build/ (Release). Idempotent: a second run only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
# Skipped when the pinned version is installed already (npm ci empties node_modules first, which
# would take three.js away on a machine offline).
want=$(sed -n 's/^ *"three": "\(.*\)"$/\1/p' web/package.json)
have=$(sed -n 's/^ *"version": "\(.*\)",$/\1/p' web/node_modules/three/package.json 2>/dev/null || true)
if [ "$want" != "$have" ]; then
  (cd web && npm ci --no-audit --no-fund --loglevel=error) ||
    echo "build: three.js could not be installed (npm ci in web/); headclone web will say so"
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
