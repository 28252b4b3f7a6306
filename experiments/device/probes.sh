#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full/ and .device/debs-rt/ from pack_full.sh, and the
# probes of experiments/device/make_probes.py in PROBES, default .device/probes): times each
# leave-one-out probe against the unchanged shaders of .device/full/, side by side on one warm
# GPU: hero's simulation (the effect alone, unshadowed, 640x360, a median of 9 frames after 3
# warm-up frames) with p0 (unchanged) first and last, then `bench raster` on crowd (the 32-bit
# rule's naive loop) with p0, r1, r3, p0 after one untimed bench. Writes $OUT/probes/.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
R="$OUT/probes"
probes="${PROBES:-.device/probes}"
[ -d "$probes" ] || { echo "probes.sh: $probes: no probes (experiments/device/make_probes.py)" >&2; exit 1; }
mkdir -p "$R/sim" "$R/bench"
source experiments/device/rt_env.sh .device/full/strandlab-rt "$R"
bin=.device/full/strandlab-rt
rm -rf /tmp/sh-p0 && cp -r .device/full/shaders /tmp/sh-p0
for p in "$probes"/*; do
  n=$(basename "$p"); rm -rf "/tmp/sh-$n"; cp -r .device/full/shaders "/tmp/sh-$n"; cp "$p"/*.spv "/tmp/sh-$n/"
done
sim() {  # shader set, output name
  STRANDLAB_SHADERS="/tmp/sh-$1" $bin render experiments/scenes/hero.json --method unshadowed --device nvidia \
    --warmup 3 --warmup-s 0 --frames-timed 9 --set resolution=640,360 --set 'effects=["simulation"]' \
    --out "/tmp/probe-$2" > /dev/null 2>&1
  cp "/tmp/probe-$2/unshadowed.json" "$R/sim/hero-$2.json" || echo "probes.sh: $2 produced no JSON" >&2
}
sim p0 p0
for n in p1 p2 p4 p8 p7 p15; do [ -d "/tmp/sh-$n" ] && sim "$n" "$n"; done
sim p0 p0b
python3 experiments/device/pass_times.py "$R/sim" simulate
STRANDLAB_SHADERS=/tmp/sh-p0 $bin bench raster experiments/scenes/crowd.json --device nvidia --repeat 5 --only 'rule32, naive' > /dev/null 2>&1
i=0
for n in p0 r1 r3 p0; do
  i=$((i + 1))
  STRANDLAB_SHADERS="/tmp/sh-$n" $bin bench raster experiments/scenes/crowd.json --device nvidia --repeat 9 \
    --only 'rule32, naive' > "$R/bench/crowd-$i-$n.txt" 2>&1
  echo "== $n"; grep -E "rule32|speed" "$R/bench/crowd-$i-$n.txt"
done
