#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full/ and .device/debs-rt/ from pack_full.sh, and each
# shader folder named): several shader sets with the one runtime binary of .device/full/, side
# by side on one warm GPU, the first set again last (drift):
#   the simulation (the effect alone, unshadowed, a median of 9 frames after 3 warm-up frames)
#   on training-long (training) and hero (judged) at 640x360 and 1920x1080;
#   volume-raymarch and probes (unshadowed otherwise, every segment, 1920x1080, the same frames)
#   on training-long and hero;
#   `bench raster` (the 32-bit rule's variants, 9 runs) on crowd and hero, after one untimed bench.
# SIM_SETS / METHOD_SETS / BENCH_SETS (names, space-separated; "none": none) limit which sets
# each part runs.
# Writes $OUT/sets/sim/<scene>-<resolution>-<name>.json, $OUT/sets/method/<scene>-<method>-<name>.json
# and $OUT/sets/bench/<scene>-<name>.txt.
# Usage: bash experiments/device/shader_sets_ab.sh NAME=SHADER_DIR [NAME=SHADER_DIR ...]
set -uo pipefail
cd "$(dirname "$0")/../.."
[ $# -ge 1 ] || { echo "usage: $0 NAME=SHADER_DIR [NAME=SHADER_DIR ...]" >&2; exit 2; }
declare -A dir
names=()
for a in "$@"; do
  [ -f "${a#*=}/simulate.spv" ] || { echo "shader_sets_ab.sh: ${a#*=}: no shader folder" >&2; exit 1; }
  dir[${a%%=*}]=$(cd "${a#*=}" && pwd); names+=("${a%%=*}")
done
OUT="${OUT:-/tmp/strandlab-out}"
R="$OUT/sets"
mkdir -p "$R/sim" "$R/method" "$R/bench"
source experiments/device/rt_env.sh .device/full/strandlab-rt "$R"
bin=.device/full/strandlab-rt
first=${names[0]}
in_list() { [ -z "$2" ] || [[ " $2 " == *" $1 "* ]]; }
for res in 640,360 1920,1080; do
  for sc in training-long hero; do
    for n in "${names[@]}" "$first-again"; do
      in_list "${n%-again}" "${SIM_SETS:-}" || continue
      STRANDLAB_SHADERS="${dir[${n%-again}]}" $bin render "experiments/scenes/$sc.json" --method unshadowed --device nvidia \
        --warmup 3 --warmup-s 0 --frames-timed 9 --set "resolution=$res" --set 'effects=["simulation"]' \
        --out "/tmp/sets-$sc-$n" > /dev/null 2>&1
      cp "/tmp/sets-$sc-$n/unshadowed.json" "$R/sim/$sc-$res-$n.json" || echo "shader_sets_ab.sh: $sc $res $n produced no JSON" >&2
    done
  done
done
python3 experiments/device/pass_times.py "$R/sim" simulate
for sc in training-long hero; do
  for meth in volume-raymarch probes; do
    for n in "${names[@]}" "$first-again"; do
      in_list "${n%-again}" "${METHOD_SETS:-}" || continue
      STRANDLAB_SHADERS="${dir[${n%-again}]}" $bin render "experiments/scenes/$sc.json" --method $meth --device nvidia \
        --warmup 3 --warmup-s 0 --frames-timed 9 --set resolution=1920,1080 --out "/tmp/sets-$sc-$meth-$n" > /dev/null 2>&1
      cp "/tmp/sets-$sc-$meth-$n/$meth.json" "$R/method/$sc-$meth-$n.json" || echo "shader_sets_ab.sh: $sc $meth $n produced no JSON" >&2
    done
  done
done
python3 experiments/device/pass_times.py "$R/method" density volume_raymarch probes_trace
$bin bench raster experiments/scenes/crowd.json --device nvidia --repeat 5 --only 'rule32, naive' > /dev/null 2>&1
for sc in crowd hero; do
  for n in "${names[@]}" "$first-again"; do
    in_list "${n%-again}" "${BENCH_SETS:-}" || continue
    STRANDLAB_SHADERS="${dir[${n%-again}]}" timeout 120 $bin bench raster "experiments/scenes/$sc.json" --device nvidia \
      --repeat 9 --only rule32 > "$R/bench/$sc-$n.txt" 2>&1
    echo "== $sc $n"; grep -E "rule32, naive|subgroup stack, sorted|speed of light \(sorted" "$R/bench/$sc-$n.txt"
  done
done
