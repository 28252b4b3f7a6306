#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): the full-scale sweep of
# experiments/configs/accuracy-at-scale.json for the scenes in $SCENES (comma list; default
# all five), appended to results/accuracy-at-scale/<gpu>/ (a device name in the folder, so
# rows of different GPUs never mix), with the references and bakes made on this machine's
# cores. Packs what comes back into $OUT (the device tool's folder, at most 8 files):
# results.csv, manifest.json, log.txt, images.tar (the crops), refs-<scene>.tar (EXRs).
set -uo pipefail
cd "$(dirname "$0")/../.."
SCENES="${SCENES:-hero,sintel,backlit,curly,short-fur}"
OUT="${OUT:-/tmp/strandlab-out}"
mkdir -p "$OUT"
gpu=$(nvidia-smi --query-gpu=name --format=csv,noheader 2>/dev/null | head -1)
case "$gpu" in
  *H100*) slug=h100 ;;
  *H200*) slug=h200 ;;
  *) slug=$(echo "${gpu:-unknown}" | tr 'A-Z ' 'a-z-' | tr -cd 'a-z0-9-') ;;
esac
dest="results/accuracy-at-scale/$slug"
echo "GPU: $gpu -> $dest; $(nproc) CPU cores; scenes $SCENES"
start=$(date +%s)
set -o pipefail
# The references and bakes first, in a process of their own (--prepare): a process that baked
# for minutes ran its next frames at the GPU's idle clock (results/perf/h200-2026-12-20b/), so
# the rows are timed in a second process that finds every cache warm. (That alone did not keep
# the clock up: results/accuracy-at-scale/h100-2026-12-25/ traced the rest to 4.9 ms of CPU a
# hero frame, fixed since.)
# A limit below the device call's, so that what was measured still gets packed.
timeout "${SWEEP_TIMEOUT:-3000}" bash experiments/device/run_full.sh experiment experiments/configs/accuracy-at-scale.json --device nvidia \
  --prepare --scenes "$SCENES" 2>&1 | grep -v -E '[0-9]+% \(' | tee "$OUT/log.txt"
rc=${PIPESTATUS[0]}
echo "references and bakes: exit $rc after $(( $(date +%s) - start )) s" | tee -a "$OUT/log.txt"
if [ "$rc" = 0 ]; then
  timeout "${SWEEP_TIMEOUT:-3000}" bash experiments/device/run_full.sh experiment experiments/configs/accuracy-at-scale.json --device nvidia \
    --no-plots --append --out "$dest" --scenes "$SCENES" 2>&1 | grep -v -E '[0-9]+% \(' | tee -a "$OUT/log.txt"
  rc=${PIPESTATUS[0]}
fi
echo "sweep exit $rc after $(( $(date +%s) - start )) s" | tee -a "$OUT/log.txt"
cp "$dest/results.csv" "$dest/manifest.json" "$OUT/" 2>/dev/null
(cd "$dest" && tar cf "$OUT/images.tar" images)
for s in ${SCENES//,/ }; do
  files=$(ls results/references/full/"$s"-* 2>/dev/null)
  [ -n "$files" ] && tar cf "$OUT/refs-$s.tar" $files
done
ls -la "$OUT"
exit $rc
