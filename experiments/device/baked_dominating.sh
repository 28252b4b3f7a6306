#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): issue 10 item 6. The
# training sweep of baked-sh's ray count and window (experiments/configs/baked-rays-training.json),
# the choice on it (experiments/training/choose_dominating.py: lowest training MAE at order 2,
# the shipped lookup cost), then hero at 1920x1080 with the shipped configuration and the
# chosen one side by side (same run, long warm-up after the bakes). Into $OUT/dominating/.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/dominating"
mkdir -p "$d"
run() { timeout "$1" bash experiments/device/run_full.sh "${@:2}" 2>&1 | grep -v -E '[0-9]+% \('; }
run "${TRAIN_LIMIT:-200}" experiment experiments/configs/baked-rays-training.json --device nvidia --no-plots \
  --out /tmp/dom-train > "$d/train-log.txt"
cp /tmp/dom-train/results.csv "$d/training.csv" || exit 1
python3 experiments/training/choose_dominating.py "$d/training.csv" experiments/configs/baked-dominating-hero.json \
  | tee "$d/choice.txt" || exit 1
cp experiments/configs/baked-dominating-hero.json "$d/"
run "${HERO_LIMIT:-330}" experiment experiments/configs/baked-dominating-hero.json --device nvidia --no-plots \
  --out /tmp/dom-hero > "$d/hero-log.txt"
cp /tmp/dom-hero/results.csv "$d/hero.csv"
cut -d, -f1-3,12,13,16,24,27 "$d/hero.csv"
