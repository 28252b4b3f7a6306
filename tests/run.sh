#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the whole test suite (GPU tests on Mesa
# lavapipe with the Vulkan validation layer on), then a short fuzz run of every loader and
# the scene parser (tests/fuzz/run.sh: clang, ASan + UBSan, build-fuzz/; 20 s per target,
# STRANDLAB_FUZZ_SECONDS to change, 0 to skip).
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
FUZZ_SECONDS=${STRANDLAB_FUZZ_SECONDS:-20}
if [ "$FUZZ_SECONDS" != 0 ]; then
  STRANDLAB_FUZZ_SEED=${STRANDLAB_FUZZ_SEED:-1} bash tests/fuzz/run.sh "$FUZZ_SECONDS" --summary build-fuzz/smoke.md
fi
