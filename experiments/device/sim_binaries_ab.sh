#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/debs-rt/ from pack_full.sh, and each binary folder
# named, each with strandlab-rt and shaders/): the simulation of several runtime binaries side by
# side on one warm GPU, each with its own defaults, on training-long (where defaults are chosen)
# and hero (judged), the simulation effect alone, unshadowed at RESOLUTION (default 640,360),
# each pass a median of 9 frames after 3 warm-up frames; the first binary again last (drift).
# Writes $OUT/sim-binaries/<scene>-<name>.json and prints simulate's time.
# Usage: bash experiments/device/sim_binaries_ab.sh NAME=DIR [NAME=DIR ...]
set -uo pipefail
cd "$(dirname "$0")/../.."
[ $# -ge 1 ] || { echo "usage: $0 NAME=DIR [NAME=DIR ...]" >&2; exit 2; }
for a in "$@"; do
  [ -x "${a#*=}/strandlab-rt" ] || { echo "sim_binaries_ab.sh: ${a#*=}/strandlab-rt: no such binary" >&2; exit 1; }
done
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/sim-binaries"
source experiments/device/rt_env.sh "${1#*=}/strandlab-rt" "$d"
one() {  # name dir
  local name=$1 dir=$2
  STRANDLAB_SHADERS="$PWD/$dir/shaders" "$dir/strandlab-rt" render "experiments/scenes/$scene.json" --method unshadowed \
    --device nvidia --warmup 3 --warmup-s 0 --frames-timed 9 --set "resolution=${RESOLUTION:-640,360}" \
    --set 'effects=["simulation"]' --out "/tmp/sim-binaries/$scene-$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
  cp "/tmp/sim-binaries/$scene-$name/unshadowed.json" "$d/$scene-$name.json" 2>/dev/null ||
    echo "sim_binaries_ab.sh: $scene-$name produced no JSON" >&2
}
for scene in training-long hero; do
  for a in "$@"; do one "${a%%=*}" "${a#*=}"; done
  one "${1%%=*}-again" "${1#*=}"
done
python3 experiments/device/pass_times.py "$d" simulate
