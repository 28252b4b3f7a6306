#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (gcc), in its own
# build folder build-asan/: every target is compiled with
#   -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
# at -O1 with line tables and assertions on (no NDEBUG), then ctest runs every test there
# (GPU tests on lavapipe with the validation layer, as in tests/run.sh). Any ASan, LSan or
# UBSan report fails the test it happens in. tests/sanitizer.supp holds the (narrow,
# commented) leak suppressions for code that is not ours.
#
# Usage: tests/sanitize.sh [-j JOBS] [extra ctest arguments, e.g. -R Scene]
# Not part of CI: a cold build takes far longer than the CI budget on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=$(nproc)
if [ "${1:-}" = "-j" ]; then JOBS=$2; shift 2; fi

export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/strandlab-ccache}"
# The same options at build time: gtest_discover_tests runs the test executables.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:check_initialization_order=1:strict_init_order=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

cmake -S . -B build-asan -G Ninja \
  -DCMAKE_C_COMPILER=gcc -DCMAKE_CXX_COMPILER=g++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DSTRANDLAB_SANITIZE=address,undefined >/dev/null
ninja -C build-asan -j"$JOBS"
ctest --test-dir build-asan --output-on-failure -j"$JOBS" --timeout 1800 "$@"
