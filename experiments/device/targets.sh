#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): every target of issue 9 in
# one call, side by side on one warm GPU, 1920x1080, each render a median of 9 frames after
# 3 warm-up frames (no warm-up seconds: after 2 s of light frames an H200 ran them at 0.4x the
# speed it ran them at without, results/perf/h200-2026-12-24d/ "warm-up"):
#   hero with the talk's LOD (lod + occlusion culling): unshadowed (also with the 12-byte
#     float shaded entries, pipeline.shaded_format=float), baked-sh (16 rays, baked
#     first in its own process: an in-process bake leaves the GPU at its idle clock,
#     results/perf/h200-2026-12-20b/), volume-raymarch, probes
#   hero without LOD: volume-raymarch and probes (the "2 ms each on hero" target; also with
#     occlusion culling, every segment drawn and the per-vertex passes on the visible ones), the
#     simulation effect (the 0.3 ms target), unshadowed (memory at the cap)
#   crowd unshadowed (its own lod and culling): the "1.2x the hero frame" target
#   bench raster on hero and crowd: the variants against the speed-of-light kernel
# Writes $OUT/targets/<name>.json, bench-<scene>.txt, gpu.txt (tabled here by experiments/figures/targets_table.py),
# and the SM clock of every render (clocks.csv, marks.txt; experiments/device/clock_report.py: clocks.txt).
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/targets"
mkdir -p "$d" /tmp/targets
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > "$d/gpu.txt" 2>&1
source experiments/device/clocks.sh
clock_log_start "$d"
render() {  # name, scene, method, then arguments
  local name=$1 scene=$2 method=$3; shift 3
  clock_mark "$name" start
  bash experiments/device/run_full.sh render "experiments/scenes/$scene.json" --method "$method" --device nvidia \
    --warmup 3 --warmup-s 0 --frames-timed 9 "$@" --out "/tmp/targets/$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
  clock_mark "$name" end
  cp "/tmp/targets/$name/$method.json" "$d/$name.json" 2>/dev/null || echo "targets.sh: $name produced no JSON" >&2
}
lod=(--set 'effects=["lod","occlusion-culling"]')
bash experiments/device/run_full.sh bake experiments/scenes/hero.json --set rays=16 --out /tmp/targets/hero-16.bsh \
  2>&1 | grep -v -E '[0-9]+% \(' | tail -1
render hero-lod-unshadowed hero unshadowed "${lod[@]}"
render hero-lod-float hero unshadowed "${lod[@]}" --set pipeline.shaded_format=float
render hero-lod-baked-sh hero baked-sh "${lod[@]}" --set rays=16 --set file=/tmp/targets/hero-16.bsh
render hero-lod-volume-raymarch hero volume-raymarch "${lod[@]}"
render hero-lod-probes hero probes "${lod[@]}"
render hero-unshadowed hero unshadowed
render hero-volume-raymarch hero volume-raymarch
render hero-probes hero probes
render hero-culled-volume-raymarch hero volume-raymarch --set 'effects=["occlusion-culling"]'
render hero-culled-probes hero probes --set 'effects=["occlusion-culling"]'
render hero-simulation hero unshadowed --set 'effects=["simulation"]'
render crowd-unshadowed crowd unshadowed
for s in hero crowd; do
  clock_mark "bench-$s" start
  bash experiments/device/run_full.sh bench raster "experiments/scenes/$s.json" --device nvidia --repeat 9 \
    > "$d/bench-$s.txt" 2>&1
  clock_mark "bench-$s" end
done
clock_log_stop
python3 experiments/device/clock_report.py "$d" > "$d/clocks.txt" 2>&1
cat "$d/clocks.txt"
ls -la "$d"
