#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): why every pass of a baked-sh
# render ran 2-4.5x slower than the same pass of an unshadowed render of the same scene
# (results/perf/h200-2026-12-20/). The suspects are separated by the order of the renders:
#   1 unshadowed                      (the baseline)
#   2 strandlab bake (CPU, all cores) to a file, then at once
#   3 unshadowed                      (the GPU idled through the bake: low clocks?)
#   4 baked-sh reading the file       (no bake in the process)
#   5 baked-sh baking in the process  (as measured before)
#   6 unshadowed                      (the baseline again)
# The GPU's SM and memory clocks, power state and utilization are logged every 200 ms
# throughout (clocks.csv), each render's start and end are stamped in steps.txt.
# hero with the lod effect and occlusion culling at 1920x1080, baked-sh at 16 rays.
# Writes $OUT/anomaly/{1..6}-*.json, clocks.csv and steps.txt.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/anomaly"
mkdir -p "$d" /tmp/anomaly
nvidia-smi --query-gpu=timestamp,clocks.sm,clocks.mem,power.draw,pstate,utilization.gpu,temperature.gpu \
  --format=csv -lms 200 > "$d/clocks.csv" 2>&1 &
smi=$!
stamp() { echo "$(date +%Y/%m/%d\ %H:%M:%S.%3N) $*" >> "$d/steps.txt"; }
scene=experiments/scenes/hero.json
common=(--device nvidia --warmup 3 --warmup-s 2 --frames-timed 9 --set 'effects=["lod","occlusion-culling"]')
render() {  # name, method, extra arguments
  local name=$1 m=$2; shift 2
  stamp "start $name"
  bash experiments/device/run_full.sh render "$scene" --method "$m" "${common[@]}" "$@" \
    --out "/tmp/anomaly/$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
  stamp "end $name"
  cp "/tmp/anomaly/$name/$m.json" "$d/$name.json" 2>/dev/null || echo "baked_anomaly.sh: $name produced no JSON" >&2
}
render 1-unshadowed unshadowed
stamp "start 2-bake"
bash experiments/device/run_full.sh bake "$scene" --set rays=16 --out /tmp/anomaly/hero-16.bsh 2>&1 |
  grep -v -E '[0-9]+% \(' | tail -1
stamp "end 2-bake"
render 3-unshadowed-after-bake unshadowed
render 4-baked-sh-file baked-sh --set rays=16 --set file=/tmp/anomaly/hero-16.bsh
render 5-baked-sh-inline baked-sh --set rays=16
render 6-unshadowed unshadowed
kill "$smi" 2>/dev/null
ls -la "$d"
