#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh, plus the binary before the
# LOD density fix in .device/base/): hero's density methods (volume-raymarch, probes) with and
# without the talk's LOD (lod + occlusion culling), with the binary before the fix (base) and
# after (new), on one warm GPU, 1920x1080, each render a median of 9 frames after 3 warm-up
# frames and 2 s. Writes $OUT/lod-density/{base,new}-<render>.{json,png}.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/lod-density"
mkdir -p "$d" /tmp/lod-density
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > "$d/gpu.txt" 2>&1
# run_full.sh unpacks the libraries and finds the driver; the base binary then runs the same way.
bash experiments/device/run_full.sh info > "$d/info.txt" 2>&1
export LD_LIBRARY_PATH="/tmp/strandlab-root/usr/lib/x86_64-linux-gnu:/tmp/strandlab-root/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}"
.device/full/strandlab info 2>/dev/null | grep -qi nvidia ||
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
lod=(--set 'effects=["lod","occlusion-culling"]')
for bin in base new; do
  exe=.device/full/strandlab
  [ "$bin" = base ] && exe=.device/base/strandlab
  for m in volume-raymarch probes; do
    for l in lod all; do
      extra=()
      [ "$l" = lod ] && extra=("${lod[@]}")
      name="$bin-hero-$l-$m"
      STRANDLAB_SHADERS="$(dirname "$exe")/shaders" "$exe" render experiments/scenes/hero.json --method "$m" "${extra[@]}" \
        --device nvidia --warmup 3 --warmup-s 2 --frames-timed 9 --out "/tmp/lod-density/$name" 2>&1 |
        grep -v -E '[0-9]+% \(' | tail -1
      cp "/tmp/lod-density/$name/$m.json" "$d/$name.json" 2>/dev/null || echo "lod_density.sh: $name produced no JSON" >&2
      cp "/tmp/lod-density/$name/$m.png" "$d/$name.png" 2>/dev/null
    done
  done
done
ls "$d"
