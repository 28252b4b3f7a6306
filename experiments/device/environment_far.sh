#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full/ and .device/debs-rt/ from pack_full.sh):
# volume-raymarch's environment far field (`environment_near`, methods/environment_far.h)
# against the whole march, side by side on one warm GPU: hero on every segment, hero with LOD
# and occlusion culling, training-long and the crowd (12 grooms, 12 grids), 1920x1080 (the
# training scene at its own 512x512), each render a median of 9 frames after 3 warm-up frames
# (no warm-up seconds: light frames then run at a low clock, as targets.sh notes; the crowd did
# in h200-2026-12-25f/). VARIANTS overrides the settings ("near:steps:cell[:vertices[:interpolation]]", the
# parameters environment_near, _near_steps, _far_cell, _far_vertices, _far_interpolation;
# "0" the whole march), ROUNDS the rounds (2). Writes $OUT/environment-far/<scene>-<variant>-<round>.json and prints the
# method's passes.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/environment-far"
source experiments/device/rt_env.sh .device/full/strandlab-rt "$d"
for round in $(seq 1 "${ROUNDS:-2}"); do
  for cfg in hero-all hero-lod training-long crowd; do
    scene=hero extra=()
    case $cfg in
      hero-lod) extra=(--set 'effects=["lod","occlusion-culling"]') ;;
      training-long) scene=training-long ;;
      crowd) scene=crowd ;;
    esac
    for v in ${VARIANTS:-0 1:2:4 2:2:4 1:2:8}; do
      IFS=: read -r near steps cell vertices interpolation <<< "$v"
      set_far=(--set "environment_near=$near")
      [ "$near" != 0 ] && set_far+=(--set "environment_near_steps=$steps" --set "environment_far_cell=$cell")
      [ -n "$vertices" ] && set_far+=(--set "environment_far_vertices=$vertices")
      [ -n "$interpolation" ] && set_far+=(--set "environment_far_interpolation=$interpolation")
      name="$cfg-${v//:/-}-$round"
      .device/full/strandlab-rt render "experiments/scenes/$scene.json" --method volume-raymarch "${extra[@]}" \
        "${set_far[@]}" --device nvidia --warmup 3 --warmup-s 0 --frames-timed 9 --out "/tmp/environment-far/$name" 2>&1 |
        grep -v -E '[0-9]+% \(' | tail -1
      cp "/tmp/environment-far/$name/volume-raymarch.json" "$d/$name.json" 2>/dev/null ||
        echo "environment_far.sh: $name produced no JSON" >&2
    done
  done
done
python3 experiments/device/pass_times.py "$d" density environment_far volume_raymarch
