#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full, .device/debs and the bakes): the lookup's time of
# two baked-sh files of hero, rendered alternately A B A B (31 timed frames after 10 warm-up
# frames and 2 s), so that neither follows a bake (GPU clocks) and both see the same machine
# state. Usage: baked_timing.sh A.bsh B.bsh [LABEL_A LABEL_B]; into $OUT/baked-timing/.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/baked-timing"
mkdir -p "$d"
files=("$1" "$2")
labels=("${3:-a}" "${4:-b}")
for round in 1 2; do
  for i in 0 1; do
    bash experiments/device/run_full.sh render experiments/scenes/hero.json --method baked-sh \
      --set "file=${files[$i]}" --device nvidia --frames-timed 31 --warmup 10 --warmup-s 2 \
      --out "/tmp/bt-$i-$round" > "$d/${labels[$i]}-$round-log.txt" 2>&1
    cp "/tmp/bt-$i-$round/baked-sh.json" "$d/${labels[$i]}-$round.json"
  done
done
python3 - "$d" <<'PY'
import json, sys, glob, os
for f in sorted(glob.glob(os.path.join(sys.argv[1], "*.json"))):
    j = json.load(open(f))
    p = {q["name"]: q["ms"] for q in j["passes"]}
    print(f"{os.path.basename(f):24s} gpu_frame_ms {j['gpu_frame_ms']:.4f}  baked_sh_visibility {p.get('baked_sh_visibility', float('nan')):.4f}")
PY
