#!/usr/bin/env bash
# Runs on the GPU machine (see README "Running on an NVIDIA GPU"): unpacks the Vulkan loader
# carried in .gl/, then renders the given scenes with the given methods on the NVIDIA device,
# writing reports to $OUT (or results/device).
set -uo pipefail
for f in .gl/*.deb; do dpkg -x "$f" /; done
ldconfig
export LD_LIBRARY_PATH="$PWD/.device/lib:${LD_LIBRARY_PATH:-}"
if ! .device/bin/strandlab-rt info | grep -qi nvidia; then
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
fi
.device/bin/strandlab-rt info
dest="${OUT:-results/device}"
methods="${METHODS:-unshadowed}"
for scene in ${SCENES:-experiments/scenes/hero.json experiments/scenes/sintel.json}; do
  name=$(basename "$scene" .json)
  for m in $methods; do
    .device/bin/strandlab-rt render "$scene" --method "$m" --device nvidia --out "$dest/$name" --frames-timed 9 --warmup 3 \
      ${EXTRA_SETS:-} || echo "FAILED: $scene $m"
  done
done
