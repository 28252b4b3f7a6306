#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full/ and .device/debs-rt/ from pack_full.sh): the
# raster in the cull pass's order without the sort pass (pipeline.raster_order=cull) against the
# talk's bucket order, side by side on one warm GPU, 1920x1080, each render a median of 9 frames
# after 3 warm-up frames (no warm-up seconds, as targets.sh): hero with LOD and occlusion culling,
# all of hero with occlusion culling (volume-raymarch), the crowd; ROUNDS rounds (2). Then bench
# raster's rows of the naive loop and the exact column spans on hero (the 1.5x target's).
# Writes $OUT/raster-order/<render>-<order>-<round>.json and bench-hero.txt; prints the passes.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/raster-order"
bin=.device/full/strandlab-rt
source experiments/device/rt_env.sh "$bin" "$d"
for round in $(seq 1 "${ROUNDS:-2}"); do
  for cfg in hero-lod hero-culled-vr crowd; do
    scene=hero method=unshadowed extra=(--set 'effects=["lod","occlusion-culling"]')
    case $cfg in
      hero-culled-vr) method=volume-raymarch extra=(--set 'effects=["occlusion-culling"]') ;;
      crowd) scene=crowd extra=() ;;
    esac
    for order in bucket cull; do
      name="$cfg-$order-$round"
      "$bin" render "experiments/scenes/$scene.json" --method "$method" "${extra[@]}" --set "pipeline.raster_order=$order" \
        --device nvidia --warmup 3 --warmup-s 0 --frames-timed 9 --out "/tmp/raster-order/$name" 2>&1 |
        grep -v -E '[0-9]+% \(' | tail -1
      cp "/tmp/raster-order/$name/$method.json" "$d/$name.json" 2>/dev/null || echo "raster_order.sh: $name produced no JSON" >&2
    done
  done
done
python3 experiments/device/pass_times.py "$d" cull sort raster
"$bin" bench raster experiments/scenes/hero.json --device nvidia --repeat 9 \
  --only 'naive 2D loop, unsorted' 'naive 2D loop, bucket' 'exact column spans' > "$d/bench-hero.txt" 2>&1
grep -E "naive 2D loop|exact column spans|replayed|warn" "$d/bench-hero.txt"
