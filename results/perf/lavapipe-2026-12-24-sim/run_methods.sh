#!/usr/bin/env bash
# See README.md here. Run from anywhere; BASE names the binary of 07296f7.
cd "$(dirname "$0")/../../.."
d=${D:-results/perf/lavapipe-2026-12-24-sim/methods}
mkdir -p $d
for m in volume-raymarch probes; do
  for bin in base new; do
    exe=build/bin/strandlab; [ $bin = base ] && exe=${BASE:?BASE: the strandlab binary of 07296f7 (its shaders/ beside it)}
    $exe render experiments/scenes/training-long.json --method $m --device llvmpipe --warmup 2 --frames-timed 5 --set resolution=640,360 --out /tmp/lavapipe-m/$bin-$m > /dev/null 2>&1
    cp /tmp/lavapipe-m/$bin-$m/$m.json $d/training-long-$bin-$m.json
  done
done
