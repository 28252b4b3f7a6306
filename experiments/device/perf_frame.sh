#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): the frame of hero, sintel
# and crowd at 1920x1080 with per-pass times (each pass timed alone, a barrier between
# passes) and the measured whole frame (the same passes untimed, one timestamp pair), plus
# `bench raster` of each, into $OUT/perf/ (one JSON per scene and method, bench-*.txt).
#   PERF_SCENES (default "hero sintel crowd"), PERF_METHODS (default "unshadowed deep-opacity").
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
mkdir -p "$OUT/perf"
run() { bash experiments/device/run_full.sh "$@"; }
for s in ${PERF_SCENES:-hero sintel crowd}; do
  for m in ${PERF_METHODS:-unshadowed deep-opacity}; do
    run render "experiments/scenes/$s.json" --method "$m" --device nvidia --warmup 3 --warmup-s 2 \
      --frames-timed 9 --out "/tmp/perf/$s" 2>&1 | grep -v -E '[0-9]+% \(' | tail -2
    cp "/tmp/perf/$s/$m.json" "$OUT/perf/${s}_$m.json" 2>/dev/null
  done
  run bench raster "experiments/scenes/$s.json" --device nvidia --repeat 9 > "$OUT/perf/bench-$s.txt" 2>&1
done
ls -la "$OUT/perf"
