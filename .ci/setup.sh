#!/usr/bin/env bash
# Installs the Debian packages strandlab needs (once) and builds it into build/.
# Sourced by experiments/run.sh and tests/run.sh; safe to run again.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools glslang-tools spirv-tools
  libglm-dev nlohmann-json3-dev libcli11-dev libfmt-dev libspdlog-dev libstb-dev libtinyobjloader-dev
  libembree-dev libopenvdb-dev libboost-iostreams-dev libopenexr-dev libtbb-dev libassimp-dev
  libgtest-dev libbenchmark-dev python3-matplotlib python3-numpy python3-pil
  clang llvm libclang-rt-dev
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/strandlab-ccache}"
# Paths relative to the checkout in the cache keys: another clone (CI) hits the same entries.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
ninja -C build -j"$(nproc)"
