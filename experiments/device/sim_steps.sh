#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full/, .device/debs-rt/ from pack_full.sh): the
# simulation's collision steps (simulation.collision_steps, collision_tolerance) and the
# wavefront's strands a lane group (simulation.wavefront_strands), alone and with the SDF's
# gradient in half floats, side by side on one warm GPU. On the training scene training-long
# (where the defaults are chosen) and on hero (judged), the simulation effect alone,
# unshadowed at 640x360, each pass a median of 9 frames after 3 warm-up frames (no warm-up
# seconds: results/perf/h200-2026-12-24d/); the defaults first and last (drift). Writes
# $OUT/sim-steps/<scene>-<variant>.json and prints simulate's time.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/sim-steps"
exe=.device/full/strandlab-rt
source experiments/device/rt_env.sh "$exe" "$d"
one() {  # name settings...
  local name=$1; shift
  local sets=()
  for s in "$@"; do sets+=(--set "simulation.$s"); done
  "$exe" render "experiments/scenes/$scene.json" --method unshadowed --device nvidia --warmup 3 --warmup-s 0 \
    --frames-timed 9 --set resolution=640,360 --set 'effects=["simulation"]' "${sets[@]}" \
    --out "/tmp/sim-steps/$scene-$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
  cp "/tmp/sim-steps/$scene-$name/unshadowed.json" "$d/$scene-$name.json" 2>/dev/null ||
    echo "sim_steps.sh: $scene-$name produced no JSON" >&2
}
gh=(sdf_gradient=true sdf_half=true)
for scene in training-long hero; do
  one default-1
  one steps-1 collision_steps=1
  one steps-2 collision_steps=2
  one tolerance-0.05 collision_tolerance=0.05
  one tolerance-0.2 collision_tolerance=0.2
  one strands-2 wavefront_strands=2
  one strands-4 wavefront_strands=4
  one strands-8 wavefront_strands=8
  one gradient-half "${gh[@]}"
  one gradient-half-steps-1 "${gh[@]}" collision_steps=1
  one gradient-half-tolerance-0.05 "${gh[@]}" collision_tolerance=0.05
  one steps-1-strands-2 collision_steps=1 wavefront_strands=2
  one gradient-half-steps-1-strands-2 "${gh[@]}" collision_steps=1 wavefront_strands=2
  one tolerance-0.05-strands-2 collision_tolerance=0.05 wavefront_strands=2
  one default-2
done
python3 experiments/device/pass_times.py "$d" simulate
