#!/usr/bin/env bash
# The main job: installs the dependencies, builds, and measures what each visibility method's
# accuracy costs in time on the default scene: every method's frame time (median of GPU
# frames after warm-up), its image error against the exact-visibility reference (rendered,
# then cached by scene hash under build/cache/) and its per-vertex transmittance error,
# with an image grid and error-vs-time plots, into results/default/.
#
#   CONFIG=experiments/configs/main-full.json bash experiments/run.sh   # hero at 1920x1080, full groom
#   DEVICE=nvidia bash experiments/run.sh                               # on a GPU (default: lavapipe)
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
CONFIG="${CONFIG:-experiments/configs/main.json}"
OUT="${OUT:-results/default}"
mkdir -p "$OUT"
./build/bin/strandlab experiment "$CONFIG" --out "$OUT" ${DEVICE:+--device "$DEVICE"}
# Debian's python has matplotlib (a pyenv python3 first on PATH may not).
/usr/bin/python3 experiments/summarize.py "$OUT" > "$OUT/summary.md"
cat "$OUT/summary.md"
echo "image grid: $OUT/plots/image_grid.png"
