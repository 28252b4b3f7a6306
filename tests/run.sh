#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the whole test suite (GPU tests on Mesa
# lavapipe with the Vulkan validation layer on).
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
cd build
ctest --output-on-failure -j"$(nproc)" --timeout 600
