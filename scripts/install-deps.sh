#!/usr/bin/env bash
# Installs the Debian 12 packages fapkit needs to build, test and run.
# Idempotent: packages already present are skipped, so a second run takes a second.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libopencv-dev opencv-data libeigen3-dev libtinygltf-dev libglm-dev
  libosmesa6-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libstb-dev libisal-dev libdlib-dev libdlib-data
  # Blender: a real glTF client the tests import exports with (headless, 1.4 s a file).
  blender python3-numpy
  # scripts/judge/landmark-agreement.py reads videos with OpenCV's Python binding.
  python3-opencv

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

# Real clients and judges from the npm registry, into build/node: the Khronos glTF
# validator and three.js (the tests check exports with them), and face-api with
# TensorFlow.js's WebAssembly backend (scripts/judge/face-judge.cjs: a face detector,
# 68 landmarks and an expression classifier trained on real photographs, which fapkit
# itself does not use — the independent judge of its output). Without node those tests
# skip with a message.
root="$(cd "$(dirname "$0")/.." && pwd)"
npm_packages=(gltf-validator three @vladmandic/face-api@1.7.15 @tensorflow/tfjs@4.22.0
  @tensorflow/tfjs-backend-wasm@4.22.0 pngjs@7.0.0 jpeg-js@0.4.4)
if command -v npm >/dev/null 2>&1; then
  nm="$root/build/node/node_modules"
  if [ -d "$nm/gltf-validator" ] && [ -d "$nm/three" ] && [ -d "$nm/@vladmandic/face-api" ] \
     && [ -d "$nm/@tensorflow/tfjs-backend-wasm" ] && [ -d "$nm/pngjs" ] && [ -d "$nm/jpeg-js" ]; then
    echo "install-deps: npm packages present (glTF validator, three.js, face-api)"
  else
    mkdir -p "$root/build/node"
    (cd "$root/build/node" && npm install --silent --no-audit --no-fund --no-save "${npm_packages[@]}" >/dev/null) \
      && echo "install-deps: installed ${npm_packages[*]}" \
      || echo "install-deps: npm install failed; the glTF client and face-judge tests will skip"
  fi
else
  echo "install-deps: npm not found; the glTF client and face-judge tests will skip"
fi
