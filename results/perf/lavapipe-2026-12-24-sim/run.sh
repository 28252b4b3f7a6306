#!/usr/bin/env bash
# See README.md here. Run from anywhere; BASE names the binary of 07296f7.
cd "$(dirname "$0")/../../.."
d=results/perf/lavapipe-2026-12-24-sim; mkdir -p /tmp/lavapipe-sim
one() { name=$1 exe=$2; shift 2; sets=(); for s in "$@"; do sets+=(--set "$s"); done
  $exe render experiments/scenes/$scene.json --method unshadowed --device llvmpipe --warmup 2 --frames-timed 5 --set resolution=320,180 --set 'effects=["simulation"]' "${sets[@]}" --out /tmp/lavapipe-sim/$scene-$name > /dev/null 2>&1
  cp /tmp/lavapipe-sim/$scene-$name/unshadowed.json $d/$scene-$name.json; }
new=build/bin/strandlab base=${BASE:?BASE: the strandlab binary of 07296f7 (its shaders/ beside it)}
for scene in training-long hero; do
  one base-private $base simulation.state=private
  one private-differences $new simulation.state=private
  one private-gradient $new simulation.state=private simulation.sdf_gradient=true
  one workgroup-differences $new simulation.state=workgroup
  one wavefront-differences $new simulation.state=wavefront
  one wavefront-gradient $new simulation.state=wavefront simulation.sdf_gradient=true
done
