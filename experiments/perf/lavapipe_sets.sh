#!/usr/bin/env bash
# Shader sets side by side on lavapipe with this checkout's binary (ratios of CPU work only:
# lavapipe does not hide memory latency as a GPU does): the simulation effect alone on
# training-long and hero (unshadowed, 320x180, 9 timed frames after 2 warm-up frames) and
# `bench raster` on crowd (960x540, the 32-bit rule's naive loop, 5 runs), each set twice in
# turn (A B A B) so drift shows. Shader folders from experiments/device/shader_set.sh.
# Writes OUT_DIR/sim/<scene>-<name>-<turn>.json and OUT_DIR/bench/crowd-<name>-<turn>.txt.
# Usage: bash experiments/perf/lavapipe_sets.sh OUT_DIR NAME=SHADER_DIR [NAME=SHADER_DIR ...]
set -uo pipefail
cd "$(dirname "$0")/../.."
[ $# -ge 2 ] || { echo "usage: $0 OUT_DIR NAME=SHADER_DIR [NAME=SHADER_DIR ...]" >&2; exit 2; }
out=$1; shift
bin=build/bin/strandlab
[ -x "$bin" ] || { echo "lavapipe_sets.sh: $bin: build first (bash .ci/setup.sh)" >&2; exit 1; }
for a in "$@"; do [ -f "${a#*=}/simulate.spv" ] || { echo "lavapipe_sets.sh: ${a#*=}: no shader folder" >&2; exit 1; }; done
mkdir -p "$out/sim" "$out/bench"
for turn in 1 2; do
  for a in "$@"; do
    name=${a%%=*} dir=$(cd "${a#*=}" && pwd)
    for sc in training-long hero; do
      STRANDLAB_SHADERS="$dir" $bin render "experiments/scenes/$sc.json" --method unshadowed --warmup 2 --warmup-s 0 \
        --frames-timed 9 --set resolution=320,180 --set 'effects=["simulation"]' --out "/tmp/lvp-sets-$sc" > /dev/null 2>&1
      cp "/tmp/lvp-sets-$sc/unshadowed.json" "$out/sim/$sc-$name-$turn.json" || echo "lavapipe_sets.sh: $sc $name produced no JSON" >&2
    done
    STRANDLAB_SHADERS="$dir" $bin bench raster experiments/scenes/crowd.json --set resolution=960,540 --repeat 5 \
      --only 'rule32, naive' > "$out/bench/crowd-$name-$turn.txt" 2>&1
  done
done
/usr/bin/python3 experiments/device/pass_times.py "$out/sim" simulate
grep -H "rule32, naive 2D loop, sorted" "$out"/bench/*.txt
