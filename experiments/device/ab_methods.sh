#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full/, .device/debs-rt/ from pack_full.sh, and the
# runtime binary of the commit before in .device/base/: strandlab-rt and shaders/): hero's
# runtime methods that march the density volume (volume-raymarch, probes) with the base
# binary and this one, alternating on one warm GPU, on every segment and with the talk's LOD,
# 1920x1080, each render a median of 9 frames after 3 warm-up frames and 2 s. METHODS
# overrides the list, CFGS the configurations (all lod), ROUNDS the rounds (2). Writes
# $OUT/ab-methods/{base,new}-<method>-<all|lod>-<round>.json and prints the method's passes.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/ab-methods"
mkdir -p "$d"
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > "$d/gpu.txt" 2>&1
RT=1 bash experiments/device/run_full.sh info > /dev/null 2>&1  # unpacks the libraries, finds the driver
export LD_LIBRARY_PATH="/tmp/strandlab-root/usr/lib/x86_64-linux-gnu:/tmp/strandlab-root/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}"
.device/full/strandlab-rt info 2>/dev/null | grep -qi nvidia ||
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
for round in $(seq 1 "${ROUNDS:-2}"); do
  for m in ${METHODS:-volume-raymarch probes}; do
    for cfg in ${CFGS:-all lod}; do
      for bin in base new; do
        exe=.device/full/strandlab-rt
        [ "$bin" = base ] && exe=.device/base/strandlab-rt
        extra=()
        [ "$cfg" = lod ] && extra=(--set 'effects=["lod","occlusion-culling"]')
        name="$bin-$m-$cfg-$round"
        "$exe" render experiments/scenes/hero.json --method "$m" "${extra[@]}" --device nvidia --warmup 3 --warmup-s 2 \
          --frames-timed 9 --out "/tmp/ab-methods/$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
        cp "/tmp/ab-methods/$name/$m.json" "$d/$name.json" 2>/dev/null || echo "ab_methods.sh: $name produced no JSON" >&2
      done
    done
  done
done
python3 experiments/device/pass_times.py "$d" raymarch probes density
