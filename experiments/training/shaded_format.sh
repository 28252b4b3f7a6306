#!/usr/bin/env bash
# The `shaded` buffer's format on the training scenes: each scene rendered with
# pipeline.shaded_format=float and =rgb9e5 (unshadowed and baked-sh, the shipped method, with a
# 16-ray bake), and the rgb9e5 image compared with the float one (RMSE, relMSE, HDR-FLIP;
# `strandlab compare`) and its 8-bit PNG's largest channel difference. Writes
# results/training/shaded-format/{table.md,<scene>-<method>-<format>/}.
# Usage: bash experiments/training/shaded_format.sh [build/bin/strandlab]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin="${1:-build/bin/strandlab}"
out=results/training/shaded-format
mkdir -p "$out"
rows=()
for scene in small small-backlit training-long; do
  bsh="/tmp/shaded-format-$scene.bsh"
  "$bin" bake "experiments/scenes/$scene.json" --set rays=16 --out "$bsh" > /tmp/shaded-format.log 2>&1 ||
    { tail -3 /tmp/shaded-format.log >&2; echo "shaded_format.sh: the bake of $scene failed" >&2; exit 1; }
  for method in unshadowed baked-sh; do
    extra=()
    [ "$method" = baked-sh ] && extra=(--set rays=16 --set "file=$bsh")
    for fmt in float rgb9e5; do
      "$bin" render "experiments/scenes/$scene.json" --method "$method" "${extra[@]}" --set pipeline.shaded_format=$fmt \
        --frames-timed 3 --warmup 1 --out "/tmp/shaded-format/$scene-$method-$fmt" > /tmp/shaded-format.log 2>&1 ||
        { tail -3 /tmp/shaded-format.log >&2; echo "shaded_format.sh: $scene $method $fmt failed" >&2; exit 1; }
    done
    a="/tmp/shaded-format/$scene-$method-rgb9e5/$method" b="/tmp/shaded-format/$scene-$method-float/$method"
    ext=exr; [ -f "$a.exr" ] || ext=pfm
    "$bin" compare "$a.$ext" "$b.$ext" --json "$out/$scene-$method.json" > /dev/null
    png=$(/usr/bin/python3 - "$a.png" "$b.png" <<'PY'
import sys
import matplotlib.image as mpimg
import numpy as np
a = np.rint(mpimg.imread(sys.argv[1])[..., :3] * 255).astype(int)
b = np.rint(mpimg.imread(sys.argv[2])[..., :3] * 255).astype(int)
d = np.abs(a - b)
print(f"{d.max()} {100.0 * (d.max(axis=2) > 0).mean():.3f}")
PY
)
    rows+=("$scene $method $(python3 -c "import json,sys; j=json.load(open('$out/$scene-$method.json')); print(f\"{j['rmse']:.3g} {j['relmse']:.3g} {j['flip']:.3g}\")") $png")
  done
done
{
  echo "| scene | method | RMSE | relMSE | HDR-FLIP | largest 8-bit difference | pixels that differ in 8 bits (%) |"
  echo "| --- | --- | ---: | ---: | ---: | ---: | ---: |"
  for r in "${rows[@]}"; do set -- $r; echo "| $1 | $2 | $3 | $4 | $5 | $6 | $7 |"; done
} > "$out/table.md"
cat "$out/table.md"
