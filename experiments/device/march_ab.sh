#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full/ and .device/debs-rt/ from pack_full.sh, and each
# shader folder named): the density marches' methods with several shader sets and parameters,
# side by side on one warm GPU with the one runtime binary of .device/full/, each render a median
# of 9 frames after 3 warm-up frames at 1920x1080, unshadowed otherwise: hero on every segment,
# hero with the talk's LOD (as experiments/device/targets.sh), and training-long (training).
# Each method's first set runs again last (drift).
# SCENES, RESOLUTION and DEVICE override the scenes (a -lod suffix: with LOD and occlusion
# culling), 1920,1080 and nvidia.
# Writes $OUT/march/<scene>-<method>-<name>.json and prints pass_times.py's summary.
# Usage: bash experiments/device/march_ab.sh METHOD:NAME=SHADER_DIR[,PARAM=VALUE...] ...
#   e.g. probes:lanes4=.device/full/shaders,trace_lanes=4
set -uo pipefail
cd "$(dirname "$0")/../.."
[ $# -ge 1 ] || { echo "usage: $0 METHOD:NAME=SHADER_DIR[,PARAM=VALUE...] ..." >&2; exit 2; }
for a in "$@"; do
  spec=${a#*=}
  [[ $a == *:*=* ]] && [ -f "${spec%%,*}/simulate.spv" ] ||
    { echo "march_ab.sh: $a: not METHOD:NAME=SHADER_DIR[,PARAM=VALUE...] with a shader folder" >&2; exit 1; }
done
OUT="${OUT:-/tmp/strandlab-out}"
R="$OUT/march"
mkdir -p "$R"
source experiments/device/rt_env.sh .device/full/strandlab-rt "$R"
bin=.device/full/strandlab-rt
# Each method's first set, repeated at the end.
runs=("$@")
declare -A seen
for a in "$@"; do
  m=${a%%:*}
  [ -n "${seen[$m]:-}" ] && continue
  seen[$m]=1
  runs+=("$m:$(n=${a#*:}; echo "${n%%=*}")-again=${a#*=}")
done
lod=(--set 'effects=["lod","occlusion-culling"]')
for sc in ${SCENES:-training-long hero hero-lod}; do
  scene=${sc%-lod}
  extra=()
  [[ $sc == *-lod ]] && extra=("${lod[@]}")
  for a in "${runs[@]}"; do
    m=${a%%:*} rest=${a#*:}
    name=${rest%%=*} spec=${rest#*=}
    dir=$(cd "${spec%%,*}" && pwd)
    sets=()
    IFS=, read -ra kv <<< "${spec#"${spec%%,*}"}"
    for p in "${kv[@]}"; do [ -n "$p" ] && sets+=(--set "$p"); done
    STRANDLAB_SHADERS="$dir" $bin render "experiments/scenes/$scene.json" --method "$m" --device "${DEVICE:-nvidia}" \
      --warmup 3 --warmup-s 0 --frames-timed 9 --set "resolution=${RESOLUTION:-1920,1080}" "${extra[@]}" "${sets[@]}" \
      --out "/tmp/march-$sc-$m-$name" > "/tmp/march-$sc-$m-$name.log" 2>&1 ||
      { echo "march_ab.sh: $sc $m $name failed:" >&2; tail -3 "/tmp/march-$sc-$m-$name.log" >&2; continue; }
    cp "/tmp/march-$sc-$m-$name/$m.json" "$R/$sc-$m-$name.json"
  done
done
python3 experiments/device/pass_times.py "$R" density volume_raymarch probes_trace
