#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh, plus a second packed binary
# in .device/base/: its strandlab and shaders/): the same hero and crowd renders with the
# base binary and this one (.device/full/), alternating, on one warm GPU, for a change's
# before/after ratio measured side by side. 1920x1080, each render a median of 9 frames after
# 3 warm-up frames and 2 s. Hero's 16-ray bake runs first in its own process (a bake in the
# timed process leaves the GPU at its idle clock: results/perf/h200-2026-12-20b/).
# Writes $OUT/ab/{base,new}-<render>.json.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/ab"
mkdir -p "$d" /tmp/ab
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > "$d/gpu.txt" 2>&1
bash experiments/device/run_full.sh bake experiments/scenes/hero.json --set rays=16 --out /tmp/ab/hero-16.bsh \
  2>&1 | grep -v -E '[0-9]+% \(' | tail -1
# run_full.sh has unpacked the libraries and found the driver; the base binary runs the same way.
export LD_LIBRARY_PATH="/tmp/strandlab-root/usr/lib/x86_64-linux-gnu:/tmp/strandlab-root/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}"
.device/full/strandlab info 2>/dev/null | grep -qi nvidia ||
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
lod=(--set 'effects=["lod","occlusion-culling"]')
for round in 1 2; do
  for bin in base new; do
    exe=.device/full/strandlab
    [ "$bin" = base ] && exe=.device/base/strandlab
    for r in hero-lod-unshadowed hero-lod-baked-sh crowd-unshadowed; do
      case $r in
        hero-lod-unshadowed) args=(experiments/scenes/hero.json --method unshadowed "${lod[@]}") ;;
        hero-lod-baked-sh) args=(experiments/scenes/hero.json --method baked-sh "${lod[@]}" --set rays=16
                                 --set file=/tmp/ab/hero-16.bsh) ;;
        crowd-unshadowed) args=(experiments/scenes/crowd.json --method unshadowed) ;;
      esac
      "$exe" render "${args[@]}" --device nvidia --warmup 3 --warmup-s 2 --frames-timed 9 --out "/tmp/ab/$bin-$r" \
        2>&1 | grep -v -E '[0-9]+% \(' | tail -1
      m=$(ls /tmp/ab/$bin-$r/*.json | head -1)
      cp "$m" "$d/$bin-$r-$round.json"
    done
  done
done
ls "$d"
