#!/usr/bin/env bash
# The main job: installs the dependencies, builds, and renders the default scene with
# every visibility method that exists, writing images, timings and a summary to
# results/default/ (override the scene, folder or device with SCENE=, OUT=, DEVICE=).
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
SCENE="${SCENE:-experiments/scenes/hero.json}"
OUT="${OUT:-results/default}"
mkdir -p "$OUT"
methods=$(./build/bin/strandlab methods --json | python3 -c 'import json,sys; print(" ".join(m["name"] for m in json.load(sys.stdin)))')
for m in $methods; do
  extra=()
  # The shipped method bakes in-process first; 16 rays per vertex keeps the default
  # scene's bake (2.1M vertices) to minutes on two cores.
  [ "$m" = baked-sh ] && extra=(--set rays=16)
  ./build/bin/strandlab render "$SCENE" --method "$m" --out "$OUT" --frames-timed 3 ${DEVICE:+--device "$DEVICE"} "${extra[@]}"
done
python3 experiments/summarize.py "$OUT" > "$OUT/summary.md"
cat "$OUT/summary.md"
