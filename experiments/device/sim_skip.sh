#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): simulation.collision_skip
# off and on, with the defaults otherwise (private state, SDF from its image), on the
# training scene training-long and on hero, as sim_variants.sh renders them (simulation
# effect alone, unshadowed at 640x360, median of 9 frames after 3 warm-up frames and 2 s).
# Writes $OUT/sim-skip/<scene>-<on|off>.json and prints simulate's time.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/sim-skip"
mkdir -p "$d"
for scene in training-long hero; do
  for skip in false true; do
    name="$scene-$([ $skip = true ] && echo on || echo off)"
    bash experiments/device/run_full.sh render "experiments/scenes/$scene.json" --method unshadowed --device nvidia \
      --warmup 3 --warmup-s 2 --frames-timed 9 --set resolution=640,360 --set 'effects=["simulation"]' \
      --set "simulation.collision_skip=$skip" --out "/tmp/sim-skip/$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
    cp "/tmp/sim-skip/$name/unshadowed.json" "$d/$name.json" 2>/dev/null || echo "sim_skip.sh: $name produced no JSON" >&2
  done
done
for f in "$d"/*.json; do
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(sys.argv[1].split('/')[-1], [round(p['ms'],3) for p in j['passes'] if p['name']=='simulate'])" "$f"
done
