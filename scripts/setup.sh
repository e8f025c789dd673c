#!/usr/bin/env bash
# Installs every Debian package the build, the tests and the demo need, the Khronos glTF
# validator (npm) the writer's tests use, and three.js + puppeteer-core (npm) for the report's
# 3D viewer and its browser test (Debian's chromium, headless). Quick when everything is already there.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev nlohmann-json3-dev libcli11-dev libassimp-dev libpng-dev libstb-dev
  libtbb-dev zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev libcpp-httplib-dev
  python3 clang-format clang-tidy clang libclang-rt-dev nodejs npm chromium
  # Blender 3.4 headless: the acceptance tests import a3syn's GLBs and round-trip FBX with it.
  blender python3-numpy
  # libtorch: the TorchScript backends (optional in CMake: -DA3SYN_TORCH=OFF builds without);
  # python3-torch makes the tiny models their tests run.
  libtorch-dev python3-torch
)
missing=()
for p in "${packages[@]}"; do
  # Node from another source (nodesource bundles npm) satisfies nodejs/npm; Debian's npm
  # package would conflict with it.
  case "$p" in nodejs) command -v node >/dev/null 2>&1 && continue ;; npm) command -v npm >/dev/null 2>&1 && continue ;; esac
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}" >/dev/null
fi

if [ ! -d tools/gltf-validate/node_modules/gltf-validator ]; then
  echo "setup: installing gltf-validator (npm)" >&2
  (cd tools/gltf-validate && npm ci --silent --no-audit --no-fund >/dev/null 2>&1 || npm install --silent --no-audit --no-fund >/dev/null)
fi

if [ ! -d tools/viewer/node_modules/three ] || [ ! -d tools/viewer/node_modules/puppeteer-core ]; then
  echo "setup: installing three.js and puppeteer-core (npm)" >&2
  (cd tools/viewer && npm ci --silent --no-audit --no-fund >/dev/null 2>&1 || npm install --silent --no-audit --no-fund >/dev/null)
fi
