#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): the probes' trace reading the
# density buffer against sampling its 3D image copy (density_image), on hero with all segments
# and with the talk's LOD (lod + occlusion culling), alternating on one warm GPU, 1920x1080,
# each render a median of 9 frames after 3 warm-up frames and 2 s. Then the GPU tests of the
# probes, the volume and the drawn-vertex buffers on the NVIDIA driver (validation on).
# Writes $OUT/probes-image/<render>.{json,png} and $OUT/probes-image/gpu-tests.txt.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/probes-image"
mkdir -p "$d" /tmp/probes-image
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > "$d/gpu.txt" 2>&1
lod=(--set 'effects=["lod","occlusion-culling"]')
for round in 1 2; do
  for image in false true; do
    for l in all lod; do
      extra=()
      [ "$l" = lod ] && extra=("${lod[@]}")
      name="hero-$l-image-$image-$round"
      bash experiments/device/run_full.sh render experiments/scenes/hero.json --method probes --set "density_image=$image" \
        "${extra[@]}" --device nvidia --warmup 3 --warmup-s 2 --frames-timed 9 --out "/tmp/probes-image/$name" 2>&1 |
        grep -v -E '[0-9]+% \(' | tail -1
      cp "/tmp/probes-image/$name/probes.json" "$d/$name.json" 2>/dev/null || echo "probes_image.sh: $name produced no JSON" >&2
      [ "$round" = 1 ] && cp "/tmp/probes-image/$name/probes.png" "$d/hero-$l-image-$image.png" 2>/dev/null
    done
  done
done
OUT="$d" GTEST_FILTER='Probes*:VolumeRaymarch*:DensityVolume*:DrawnVertex*:LodFrame*:Lod*:Raster*:Cull*:Sort*' \
  bash experiments/device/gpu_tests.sh > /dev/null 2>&1
ls "$d"
