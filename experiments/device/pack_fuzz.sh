#!/usr/bin/env bash
# Packs the fuzz targets (build them first: any tests/fuzz/run.sh run, e.g. `tests/fuzz/run.sh 1`) as
# .device/fuzz.tar.xz for experiments/device/fuzz.sh on the GPU machine. Their libraries
# (spdlog, fmt, assimp and its codecs) are among pack_full.sh's packages.
set -euo pipefail
cd "$(dirname "$0")/../.."
ls build-fuzz/bin/fuzz_* >/dev/null 2>&1 || { echo "pack_fuzz.sh: no build-fuzz/bin/fuzz_* (run tests/fuzz/run.sh first)" >&2; exit 1; }
mkdir -p .device
tar cf - -C build-fuzz bin | xz -T0 -6 > .device/fuzz.tar.xz
du -h .device/fuzz.tar.xz
