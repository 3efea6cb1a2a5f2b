#!/usr/bin/env bash
# Installs the Debian 12 packages fapkit needs to build, test and run.
# Idempotent: packages already present are skipped, so a second run takes a second.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libopencv-dev opencv-data libeigen3-dev libtinygltf-dev libglm-dev
  libosmesa6-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libstb-dev libpng-dev libdlib-dev libdlib-data
  # Blender: a real glTF client the tests import exports with (headless, 1.4 s a file).
  blender python3-numpy

)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages present"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "install-deps: Debian packages done"
fi

# The real glTF clients the tests check exports with (npm registry), into build/node.
# Without node the glTF client tests skip with a message.
root="$(cd "$(dirname "$0")/.." && pwd)"
if command -v npm >/dev/null 2>&1; then
  if [ -d "$root/build/node/node_modules/gltf-validator" ] && [ -d "$root/build/node/node_modules/three" ]; then
    echo "install-deps: gltf-validator and three present"
  else
    mkdir -p "$root/build/node"
    (cd "$root/build/node" && npm install --silent --no-audit --no-fund --no-save gltf-validator three >/dev/null) \
      && echo "install-deps: installed gltf-validator and three" \
      || echo "install-deps: npm install failed; the glTF client tests will skip"
  fi
else
  echo "install-deps: npm not found; the glTF client tests will skip"
fi
