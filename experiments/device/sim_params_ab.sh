#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full/, .device/debs-rt/ from pack_full.sh, the runtime
# binary of the commit before in .device/base/ (strandlab-rt and shaders/), and this commit's
# shaders with simulate's parameters back in a storage buffer in .device/shaders-ssbo/): the
# simulation of the commit before against this commit's, which reads each vertex's rest length
# with its position (sim_pos.w) and its parameters from a uniform block, each part alone, and
# this commit's collision settings; side by side on one warm GPU. training-long (where defaults
# are chosen) and hero (judged), the simulation effect alone, unshadowed at 640x360, each pass a
# median of 9 frames after 3 warm-up frames; the base first and last (drift). Writes
# $OUT/sim-params/<scene>-<variant>.json and prints simulate's time.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/sim-params"
source experiments/device/rt_env.sh .device/full/strandlab-rt "$d"
one() {  # name exe shaders-dir settings...
  local name=$1 exe=$2 shaders=$3; shift 3
  local sets=()
  for s in "$@"; do sets+=(--set "$s"); done
  STRANDLAB_SHADERS="$shaders" "$exe" render "experiments/scenes/$scene.json" --method unshadowed --device nvidia \
    --warmup 3 --warmup-s 0 --frames-timed 9 --set resolution=640,360 --set 'effects=["simulation"]' "${sets[@]}" \
    --out "/tmp/sim-params/$scene-$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
  cp "/tmp/sim-params/$scene-$name/unshadowed.json" "$d/$scene-$name.json" 2>/dev/null ||
    echo "sim_params_ab.sh: $scene-$name produced no JSON" >&2
}
base=.device/base/strandlab-rt new=.device/full/strandlab-rt
bs="$PWD/.device/base/shaders" ns="$PWD/.device/full/shaders" ss="$PWD/.device/shaders-ssbo"
for scene in training-long hero; do
  one base-1 $base "$bs"
  one new $new "$ns"
  one new-ssbo $new "$ss"
  one new-tolerance-0.05 $new "$ns" simulation.collision_tolerance=0.05
  one new-steps-1 $new "$ns" simulation.collision_steps=1
  one new-gradient-half $new "$ns" simulation.sdf_gradient=true simulation.sdf_half=true
  one new-gradient-half-tolerance-0.05 $new "$ns" simulation.sdf_gradient=true simulation.sdf_half=true \
    simulation.collision_tolerance=0.05
  one base-2 $base "$bs"
done
scene=hero
one base-substeps-2 $base "$bs" simulation.substeps=2
one new-substeps-2 $new "$ns" simulation.substeps=2
one base-strands-16384 $base "$bs" grooms[0].procedural.strands=16384
one new-strands-16384 $new "$ns" grooms[0].procedural.strands=16384
python3 experiments/device/pass_times.py "$d" simulate
