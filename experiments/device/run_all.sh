#!/usr/bin/env bash
# The GPU run behind results/device/: every suite scene with every runtime method (baked-sh
# where a bake was carried in .device/bake/), and the production-pipeline scenes (effects).
# Writes $OUT/device.tar.gz (JSON reports and PNG previews).
set -uo pipefail
for f in .gl/*.deb; do dpkg -x "$f" /; done
ldconfig
export LD_LIBRARY_PATH="$PWD/.device/lib:${LD_LIBRARY_PATH:-}"
.device/bin/strandlab-rt info | grep -qi nvidia || export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
rt=.device/bin/strandlab-rt
dest=/tmp/device-results
render() {  # scene-label scene-file method [sets...]
  local label=$1 scene=$2 method=$3; shift 3
  local sets=(); for s in "$@"; do sets+=(--set "$s"); done
  $rt render "$scene" --method "$method" --device nvidia --out "$dest/$label" --frames-timed 9 --warmup 3 "${sets[@]}" \
    2>&1 | grep -E "frame|error" || echo "FAILED: $label $method"
}
S=experiments/scenes
for m in unshadowed volume-raymarch deep-opacity probes; do
  render hero $S/hero.json $m
  render sintel $S/sintel.json $m
  render backlit $S/backlit.json $m
  render curly $S/curly.json $m
  render short-fur $S/short-fur.json $m
done
[ -f .device/bake/hero.bsh ] && render hero $S/hero.json baked-sh file=.device/bake/hero.bsh
[ -f .device/bake/sintel.bsh ] && render sintel $S/sintel.json baked-sh file=.device/bake/sintel.bsh
for s in crowd hat wind head_turn; do
  [ -f $S/$s.json ] && render $s $S/$s.json unshadowed
done
$rt bench raster $S/crowd.json --device nvidia > $dest/bench_raster_crowd.txt 2>&1 || true
mkdir -p "$OUT"
tar czf "$OUT/device.tar.gz" --exclude="*.pfm" -C "$dest" .
ls -la "$OUT"
