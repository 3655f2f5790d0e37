#!/usr/bin/env bash
# Installs every Debian package semroad needs to build, run and test. Idempotent: safe to rerun.
# Run as root on Debian 12 (bookworm).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libceres-dev libopencv-dev libopengv-dev
  libembree-dev libosmesa6-dev
  libtinygltf-dev libstb-dev
  libgeographiclib-dev libyaml-cpp-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev zlib1g-dev
  libtorch-dev
  # An optimized BLAS (the highest-priority libblas.so.3 alternative), single-threaded so that
  # results do not depend on the core count: libtorch's 1x1 convolutions run through it, 9x
  # faster than the reference BLAS.
  libopenblas0-serial
  nodejs npm jq
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm may come with nodejs from another source; then the Debian package is not needed.
if command -v npm >/dev/null 2>&1; then
  missing=("${missing[@]/npm/}")
  missing=("${missing[@]/nodejs/}")
fi
missing=($(printf '%s\n' "${missing[@]}" | grep -v '^$' || true))

if [ ${#missing[@]} -gt 0 ]; then
  echo "install_deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install_deps: all Debian packages present"
fi

# The Khronos glTF validator, used by the test suite on generated worlds.
repo=$(cd "$(dirname "$0")/.." && pwd)
validator_dir="$repo/tools/gltf_validator"
if [ ! -d "$validator_dir/node_modules/gltf-validator" ]; then
  echo "install_deps: installing gltf-validator (npm)"
  (cd "$validator_dir" && npm install --no-audit --no-fund --silent)
fi
echo "install_deps: done"
