#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): issue 9 item 4, the
# simulation's variants side by side on one warm GPU: where the substeps keep a strand's
# state (simulation.state = global, workgroup, private) and where the head SDF is read from
# (simulation.sdf_image = false: the buffer, trilinear in the shader; true: a 3D image, the
# texture unit's filter). On the training scene (training-long, where the defaults are
# chosen) and on hero (65,536 strands x 32 segments, the issue's size, judged), the
# simulation effect alone, unshadowed at 640x360 (the simulation does not depend on the
# resolution), each pass a median of 9 frames after 3 warm-up frames and 2 s.
# Writes $OUT/sim-variants/<scene>-<state>-<sdf>.json.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/sim-variants"
mkdir -p "$d"
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > "$d/gpu.txt" 2>&1
for scene in training-long hero; do
  for state in global workgroup private; do
    for sdf in false true; do
      name="$scene-$state-$([ $sdf = true ] && echo image || echo buffer)"
      bash experiments/device/run_full.sh render "experiments/scenes/$scene.json" --method unshadowed --device nvidia \
        --warmup 3 --warmup-s 2 --frames-timed 9 --set resolution=640,360 --set 'effects=["simulation"]' \
        --set "simulation.state=$state" --set "simulation.sdf_image=$sdf" --out "/tmp/sim-variants/$name" 2>&1 |
        grep -v -E '[0-9]+% \(' | tail -1
      cp "/tmp/sim-variants/$name/unshadowed.json" "$d/$name.json" 2>/dev/null || echo "sim_variants.sh: $name produced no JSON" >&2
    done
  done
done
python3 experiments/device/pass_times.py "$d" simulate
