#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): the frame of hero, sintel
# and crowd at 1920x1080 with per-pass times (each pass timed alone, a barrier between
# passes) and the measured whole frame (the same passes untimed, one timestamp pair), plus
# `bench raster` of each, into $OUT/perf/ (one JSON per scene and method, bench-*.txt).
# hero and sintel also with the lod effect and baked-sh (16 rays, baked on this machine's cores).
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
  # LOD as the talk uses it (issue 9 item 3): the same frame with the lod effect, whose
  # report in the JSON gives the segments before and after.
  if [ "$s" != crowd ]; then
    run render "experiments/scenes/$s.json" --method baked-sh --device nvidia --warmup 3 --warmup-s 2 \
      --frames-timed 9 --set 'effects=["lod"]' --set rays=16 --out "/tmp/perf/$s-lod" 2>&1 | grep -v -E '[0-9]+% \(' | tail -2
    cp "/tmp/perf/$s-lod/baked-sh.json" "$OUT/perf/${s}_lod_baked-sh.json" 2>/dev/null
  fi
  run bench raster "experiments/scenes/$s.json" --device nvidia --repeat 9 > "$OUT/perf/bench-$s.txt" 2>&1
done
ls -la "$OUT/perf"
