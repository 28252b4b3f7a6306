#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): baked-sh's dynamic re-bake
# (issue 10, item 3; results/dynamic-rebake/) at full scale: `strandlab baked-motion` on wind and
# strong-wind with their own 8,192 strands (204,800 vertices), frames 0-11 as on lavapipe, the
# world and strand rest bakes
# and the GPU re-bake at 1/64, 1/16, 1/4 and all of the vertices per frame, each frame against
# the exact visibility of its pose traced on this machine's cores, GPU times of the re-bake and
# the lookup per frame. Writes into $OUT: summary.json, SCENE.csv, log.txt and the figure.
# Knobs: SCENES (default "wind strong-wind"), STRANDS (8192), FRAMES (12), RAYS (32),
# CPU_REBAKE=1 adds the CPU bake of every frame's pose (the lower bound; slow at this size),
# LIMIT (seconds, default 540: below the device call's 600, so what was measured is packed;
# the CSVs are written frame by frame, summary.json only at the end). The exact trace is most
# of the time (on lavapipe's machine, 6-8 s per frame on 2 threads at 2,048 strands); for all
# 24 frames run one scene per call: SCENES=wind FRAMES=24 OUT=... then SCENES=strong-wind.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
SCENES="${SCENES:-wind strong-wind}"
STRANDS="${STRANDS:-8192}"
FRAMES="${FRAMES:-12}"
RAYS="${RAYS:-32}"
mkdir -p "$OUT"
gpu=$(nvidia-smi --query-gpu=name --format=csv,noheader 2>/dev/null | head -1)
# wind.json and strong-wind.json: 24 segments, 25 vertices per strand.
vertices=$(( STRANDS * 25 ))
budgets=""
for div in 64 16 4 1; do budgets="$budgets --rebake-budget $(( vertices / div ))"; done
files=""
for s in $SCENES; do files="$files experiments/scenes/$s.json"; done
extra="--no-rebake"
[ "${CPU_REBAKE:-0}" = 1 ] && extra=""
echo "GPU: ${gpu:-?}; $(nproc) CPU cores; $STRANDS strands ($vertices vertices), $FRAMES frames, $RAYS rays;$budgets" | tee "$OUT/log.txt"
start=$(date +%s)
timeout "${LIMIT:-540}" bash experiments/device/run_full.sh baked-motion $files --out "$OUT" --device nvidia \
  --set "grooms[0].procedural.strands=$STRANDS" --set resolution=640,360 --frames "$FRAMES" --rays "$RAYS" --order 2 \
  $budgets $extra 2>&1 | grep -v -E '[0-9]+% \(' | tee -a "$OUT/log.txt"
rc=${PIPESTATUS[0]}
echo "baked-motion exit $rc after $(( $(date +%s) - start )) s" | tee -a "$OUT/log.txt"
if [ -f "$OUT/summary.json" ] && python3 -c "import matplotlib" 2>/dev/null; then
  python3 experiments/figures/plot_dynamic_rebake.py "$OUT" | tee "$OUT/table.md"
fi
ls -la "$OUT"
exit $rc
