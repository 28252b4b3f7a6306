#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): issue 10 item 6 on hero at
# 1920x1080, the shipped baked-sh against the configuration chosen on the training scenes
# (experiments/configs/baked-dominating-hero.json, written by
# experiments/training/choose_dominating.py from the committed training sweep). Each is baked
# once with `strandlab bake` on all cores, then
#  1. the experiment renders both from their files (errors against exact visibility, whose
#     per-vertex table this run traces; times of the same run),
#  2. `render` times each file again, alternating A B A B after a warm-up, so that neither
#     follows a bake (GPU clocks) and both see the same machine state.
# Into $OUT/saturate/.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/saturate"
mkdir -p "$d"
cfg=experiments/configs/baked-dominating-hero.json
full() { bash experiments/device/run_full.sh "$@" 2>&1 | grep -v -E '[0-9]+% \('; }
# The two sweeps' parameters as --set arguments (one value each).
sets() { python3 - "$cfg" "$1" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["methods"][int(sys.argv[2])]["sweep"]
print(" ".join(f"--set {k}={v[0]}" for k, v in m.items()))
PY
}
for i in 0 1; do
  # shellcheck disable=SC2046
  full bake experiments/scenes/hero.json --method baked-sh $(sets $i) --out "/tmp/bake-$i.bsh" > "$d/bake-$i-log.txt" || exit 1
  cp "/tmp/bake-$i.bsh.json" "$d/bake-$i.json" 2>/dev/null
done
python3 - "$cfg" "$d/hero-files.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
for i, m in enumerate(c["methods"]):
    m["sweep"]["file"] = [f"/tmp/bake-{i}.bsh"]
c["references"]["dir"] = "../../results/references/full"
json.dump(c, open(sys.argv[2], "w"), indent=2)
PY
cp "$d/hero-files.json" experiments/configs/.hero-files.json
timeout "${HERO_LIMIT:-300}" bash -c "$(declare -f full); full experiment experiments/configs/.hero-files.json \
  --device nvidia --no-plots --out /tmp/sat-hero" > "$d/hero-log.txt"
rm -f experiments/configs/.hero-files.json
cp /tmp/sat-hero/results.csv "$d/hero.csv"
for round in 1 2; do
  for i in 0 1; do
    full render experiments/scenes/hero.json --method baked-sh --set file=/tmp/bake-$i.bsh --device nvidia \
      --frames-timed 31 --warmup 10 --warmup-s 2 --out "/tmp/sat-time-$i-$round" > "$d/time-$i-$round-log.txt"
    cp "/tmp/sat-time-$i-$round/baked-sh.json" "$d/time-$i-$round.json"
  done
done
python3 - "$d" <<'PY'
import json, sys, glob, os
for f in sorted(glob.glob(os.path.join(sys.argv[1], "time-*.json"))):
    j = json.load(open(f))
    p = {q["name"]: q for q in j.get("passes", [])}
    print(os.path.basename(f), "frame", j.get("gpu_frame_ms", j.get("frame_ms")), "lookup",
          p.get("baked_sh_visibility", {}).get("ms"))
PY
