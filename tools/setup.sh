#!/usr/bin/env bash
# Installs every Debian package headclone needs to build, test and run (chromium: the web page's
# test, in headless mode). Idempotent: packages that
# are already installed are left alone, and apt is only called when something is missing.
# Usage: sudo tools/setup.sh     (or as root)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev
  libopencv-dev libopencv-contrib-dev opencv-data
  libcgal-dev libceres-dev libnanoflann-dev
  libopenimageio-dev
  libgl-dev libegl-dev libgles-dev libosmesa6-dev libegl-mesa0 libgl1-mesa-dri libglfw3-dev
  xvfb xauth
  libgtest-dev
  libdlib-dev libdlib-data
  libcoin-dev
  nlohmann-json3-dev libtinygltf-dev libcli11-dev libspdlog-dev libfmt-dev libtbb-dev
  libimgui-dev
  clang libclang-rt-14-dev
  python3 chromium
)
# npm installs three.js for `headclone web` (web/) and the glTF validator of the tests
# (tools/gltf_validator). Debian's nodejs and npm unless an npm is there already (NodeSource's
# nodejs carries its own npm and conflicts with Debian's).
if ! command -v npm > /dev/null 2>&1; then packages+=(nodejs npm); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "setup: done"
