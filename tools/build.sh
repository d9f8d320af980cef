#!/usr/bin/env bash
# Installs the Debian packages headclone needs (tools/setup.sh), configures and builds it in
# build/ (Release). Idempotent: a second run only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
