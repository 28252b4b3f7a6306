#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full/, .device/debs-rt/ from pack_full.sh, the runtime
# binary of 2746c42 in .device/base/ and of the commit before in .device/prev/, each with its
# shaders/): the simulation with its divisions as reciprocal products (this commit) against the
# commit before (rest length in sim_pos.w, parameters in a uniform block) and 2746c42, with the
# collision settings; side by side on one warm GPU. training-long (where defaults are chosen)
# and hero (judged), the simulation effect alone, unshadowed at 640x360, each pass a median of
# 9 frames after 3 warm-up frames; 2746c42 first and last (drift). Writes
# $OUT/sim-divisions/<scene>-<variant>.json and prints simulate's time.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/sim-divisions"
source experiments/device/rt_env.sh .device/full/strandlab-rt "$d"
one() {  # name binary-folder settings...
  local name=$1 dir=$2; shift 2
  local sets=()
  for s in "$@"; do sets+=(--set "simulation.$s"); done
  STRANDLAB_SHADERS="$PWD/$dir/shaders" "$dir/strandlab-rt" render "experiments/scenes/$scene.json" --method unshadowed \
    --device nvidia --warmup 3 --warmup-s 0 --frames-timed 9 --set resolution=640,360 --set 'effects=["simulation"]' \
    "${sets[@]}" --out "/tmp/sim-divisions/$scene-$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
  cp "/tmp/sim-divisions/$scene-$name/unshadowed.json" "$d/$scene-$name.json" 2>/dev/null ||
    echo "sim_divisions_ab.sh: $scene-$name produced no JSON" >&2
}
for scene in training-long hero; do
  one base-1 .device/base
  one prev .device/prev
  one prev-tolerance-0.05 .device/prev collision_tolerance=0.05
  one new-tolerance-0 .device/full collision_tolerance=0
  one new .device/full
  one new-steps-1 .device/full collision_steps=1 collision_tolerance=0
  one new-gradient-half .device/full sdf_gradient=true sdf_half=true
  one base-2 .device/base
done
python3 experiments/device/pass_times.py "$d" simulate
