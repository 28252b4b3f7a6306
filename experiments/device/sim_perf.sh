#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): issue 9 item 4, the
# simulation's cost per frame. head_turn and wind as they are, and hero (65,536 strands x
# 32 segments, the issue's size) with the simulation effect (substeps in workgroup memory,
# and in global memory for comparison), unshadowed at their own
# resolutions, each pass timed (median of 9 frames after warm-up) into
# $OUT/sim/<scene>.json.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
mkdir -p "$OUT/sim"
render() {
  local name=$1; shift
  bash experiments/device/run_full.sh render "$@" --method unshadowed --device nvidia --warmup 3 --warmup-s 2 \
    --frames-timed 9 --out "/tmp/sim/$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -2
  cp "/tmp/sim/$name/unshadowed.json" "$OUT/sim/$name.json" 2>/dev/null
}
render head_turn experiments/scenes/head_turn.json --set 'simulation.state=workgroup'
render wind experiments/scenes/wind.json --set 'simulation.state=workgroup'
render hero-simulation experiments/scenes/hero.json --set 'effects=["simulation"]' --set 'simulation.state=workgroup'
# The same solver in global memory (as before workgroup memory), side by side.
render hero-simulation-global experiments/scenes/hero.json --set 'effects=["simulation"]' \
  --set 'simulation={"state":"global"}'
render head_turn-global experiments/scenes/head_turn.json --set 'simulation.state=global'
ls -la "$OUT/sim"
