#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): issue 10 item 6 on hero at
# 1920x1080, the shipped baked-sh against the configuration chosen on the training scenes
# (experiments/configs/baked-dominating-hero.json, written by
# experiments/training/choose_dominating.py from the committed training sweep). Each is baked
# once with `strandlab bake` on all cores, then
#  1. the experiment renders both from their files (errors against exact visibility, whose
#     per-vertex table this run traces; times of the same run),
#  2. experiments/device/baked_timing.sh times each file again, alternating A B A B after a
#     warm-up, so that neither follows a bake (GPU clocks) and both see the same machine state.
# LOCAL=1 runs the bakes and 1 on this machine (lavapipe, its 2 cores: 15 and 29 min for the
# bakes of hero; set HERO_LIMIT, the experiment's timeout in seconds): the errors; 2 needs the GPU.
# Into $OUT/saturate/.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/saturate"
mkdir -p "$d"
cfg=experiments/configs/baked-dominating-hero.json
# LOCAL=1: this machine's build (build/bin/strandlab) on lavapipe instead of the carried binary
# on the NVIDIA device (the errors do not depend on the device; times then are lavapipe's).
if [ "${LOCAL:-0}" = 1 ]; then
  full() { build/bin/strandlab "$@" 2>&1 | grep -v -E '[0-9]+% \('; }
  dev=llvmpipe
else
  full() { bash experiments/device/run_full.sh "$@" 2>&1 | grep -v -E '[0-9]+% \('; }
  dev=nvidia
fi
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
  --device $dev --no-plots --out /tmp/sat-hero" > "$d/hero-log.txt"
rm -f experiments/configs/.hero-files.json
cp /tmp/sat-hero/results.csv "$d/hero.csv"
# Then the lookups timed again, alternately (experiments/device/baked_timing.sh), unless TIMING=0
# (short calls: the experiment's own times are side by side).
[ "${TIMING:-1}" = 0 ] && exit 0
[ "${LOCAL:-0}" = 1 ] && { echo "baked_saturate.sh: the timing runs on the GPU machine only" >&2; exit 0; }
OUT="$OUT" bash experiments/device/baked_timing.sh /tmp/bake-0.bsh /tmp/bake-1.bsh shipped chosen
