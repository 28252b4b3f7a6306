#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from experiments/device/pack.sh): `bench raster`
# on hero, sintel and crowd at their own resolution (1920x1080) on the NVIDIA device: every
# raster variant (rule64 / rule32, naive / flattened / flattened + request stacks, sorted /
# cull order) timed in one run against the speed-of-light kernel, with whether each
# variant's atlas equals the shipped pass's bit for bit. Writes $OUT/gpu.txt and
# $OUT/bench_raster_<scene>.txt (SCENES and REPEAT override the defaults).
set -uo pipefail
cd "$(dirname "$0")/../.."
for f in .gl/*.deb; do dpkg -x "$f" /; done
ldconfig
export LD_LIBRARY_PATH="$PWD/.device/lib:${LD_LIBRARY_PATH:-}"
rt=.device/bin/strandlab-rt
$rt info | grep -qi nvidia || export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
OUT="${OUT:-/tmp/strandlab-out}"
mkdir -p "$OUT"
{ nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm --format=csv; $rt info; } > "$OUT/gpu.txt" 2>&1
status=0
for s in ${SCENES:-hero sintel crowd}; do
  if ! $rt bench raster "experiments/scenes/$s.json" --device nvidia --repeat "${REPEAT:-15}" \
      > "$OUT/bench_raster_$s.txt" 2>&1; then
    echo "FAILED: $s (see bench_raster_$s.txt)"
    status=1
  fi
  cat "$OUT/bench_raster_$s.txt"
done
ls -la "$OUT"
exit $status
