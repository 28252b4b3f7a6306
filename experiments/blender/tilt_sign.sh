#!/usr/bin/env bash
# Which sign of Cycles' Offset matches our cuticle tilt alpha? Renders the cross-check scene
# with an exaggerated tilt (alpha 10 deg, beta_m 0.2: the lobes move by several lobe widths)
# with strandlab and with Cycles at Offset = +alpha and -alpha, and prints the per-channel
# mean ratios (Cycles / ours) over the top and bottom halves and relMSE/FLIP.
# Needs Blender 3.4 (apt-get install -y blender). Run from the repository root.
set -euo pipefail
STRANDLAB=${STRANDLAB:-build/bin/strandlab}
WORK=${WORK:-/tmp/strandlab-crosscheck/tilt}
SPP=${SPP:-128}
THREADS=${THREADS:-2}
SCENE=experiments/scenes/crosscheck.json
HERE=experiments/blender
SET=(--set grooms[0].material.alpha_deg=10 --set grooms[0].material.beta_m=0.2)

command -v blender >/dev/null || { echo "tilt_sign.sh: needs Blender 3.4 (apt-get install -y blender)" >&2; exit 1; }
mkdir -p "$WORK"
"$STRANDLAB" export-blender "$SCENE" "${SET[@]}" --out "$WORK/export"
"$STRANDLAB" reference "$SCENE" "${SET[@]}" --spp "$SPP" --seed 7 --threads "$THREADS" --out "$WORK/ours" >/dev/null 2>&1
for sign in 1 -1; do
    blender -b --factory-startup -t "$THREADS" --python "$HERE/render_cycles.py" -- "$WORK/export" \
        "$WORK/cycles_$sign.exr" "$SPP" --seed 7 --threads "$THREADS" --offset-sign "$sign" >/dev/null 2>&1
    echo "Offset = $sign * alpha:"
    "$STRANDLAB" compare "$WORK/cycles_$sign.exr" "$WORK/ours/reference.exr" --json "$WORK/compare_$sign.json" |
        grep -E "relMSE|FLIP"
done
blender -b --factory-startup --python "$HERE/exr_stats.py" -- "$WORK/tilt_stats.json" "$WORK" \
    "ours=$WORK/ours/reference.exr" "offset_plus=$WORK/cycles_1.exr" "offset_minus=$WORK/cycles_-1.exr" >/dev/null 2>&1
python3 - "$WORK/tilt_stats.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
for name in ("offset_plus", "offset_minus"):
    for region in ("top", "bottom"):
        r = s[name][region]["ratio_to_ours"]
        print(f"{name:12s} {region:6s} Cycles/ours mean R G B: {r[0]:.4f} {r[1]:.4f} {r[2]:.4f}")
EOF
