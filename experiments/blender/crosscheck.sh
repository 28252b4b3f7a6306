#!/usr/bin/env bash
# Cross-check of strandlab's path-traced reference against Blender Cycles on the same
# scene and machine (results/cycles-crosscheck/README.md). Renders each renderer at
# 4..256 spp and once long, compares everything with `strandlab compare`, and
# summarizes with analyze.py.
#
# Needs Blender 3.4 with Cycles (Debian 12: `apt-get install -y blender`); it is not a
# build or CI dependency. Run from the repository root:
#   experiments/blender/crosscheck.sh                  # everything (about 30 min on 2 cores)
#   LONG=1024 SPPS="4 16 64" experiments/blender/crosscheck.sh   # a quicker pass
# Environment: STRANDLAB (binary, default build/bin/strandlab), WORK (scratch folder,
# default /tmp/strandlab-crosscheck), THREADS (2), SPPS, LONG (4096), RESULTS (where the
# summary goes, default results/cycles-crosscheck).
set -euo pipefail

STRANDLAB=${STRANDLAB:-build/bin/strandlab}
WORK=${WORK:-/tmp/strandlab-crosscheck}
RESULTS=${RESULTS:-results/cycles-crosscheck}
THREADS=${THREADS:-2}
SPPS=${SPPS:-"4 8 16 32 64 128 256"}
LONG=${LONG:-4096}
SCENE=experiments/scenes/crosscheck.json
HERE=experiments/blender
SERIES_SEED=1     # the spp series
LONG_SEED=1000    # the long renders: independent of the series
# Our cuticle tilt follows pbrt-v3 (theta_o tilted by -2a, +a, +4a for R, TT, TRT);
# Cycles' Offset shifts the lobes the other way, so Offset = -alpha (README, "Cuticle tilt").
OFFSET_SIGN=${OFFSET_SIGN:--1}

command -v blender >/dev/null || { echo "crosscheck.sh: needs Blender 3.4 (apt-get install -y blender)" >&2; exit 1; }
[ -x "$STRANDLAB" ] || { echo "crosscheck.sh: $STRANDLAB not built" >&2; exit 1; }
mkdir -p "$WORK" "$RESULTS"

"$STRANDLAB" export-blender "$SCENE" --out "$WORK/export"

# ours SPP SEED DIR: process CPU time (user+sys) goes to DIR/cpu.txt; the machine is shared,
# and CPU seconds are what other jobs disturb least.
ours() {
    mkdir -p "$3"
    local TIMEFORMAT='%U %S %R'
    { time "$STRANDLAB" reference "$SCENE" --spp "$1" --seed "$2" --threads "$THREADS" --out "$3" >"$3/log.txt" 2>&1; } 2>"$3/cpu.txt"
}
# cycles SPP SEED DIR [OFFSET_SIGN]
cycles() {
    mkdir -p "$3"
    blender -b --factory-startup -t "$THREADS" --python "$HERE/render_cycles.py" -- "$WORK/export" "$3/render.exr" \
        "$1" --seed "$2" --threads "$THREADS" --offset-sign "${4:-$OFFSET_SIGN}" --stats "$3/stats.json" >"$3/log.txt" 2>&1
}

echo "long renders ($LONG spp each) ..."
ours "$LONG" "$LONG_SEED" "$WORK/ours/long"
cycles "$LONG" "$LONG_SEED" "$WORK/cycles/long"
# The mapping in the brief (Offset = +alpha), to show what the tilt sign does.
cycles $((LONG / 4)) "$LONG_SEED" "$WORK/cycles/long_plus_alpha" 1

# Interleave the renderers so that a change in the machine's load hits both alike.
for spp in $SPPS; do
    echo "series: $spp spp"
    ours "$spp" "$SERIES_SEED" "$WORK/ours/$spp"
    cycles "$spp" "$SERIES_SEED" "$WORK/cycles/$spp"
    "$STRANDLAB" compare "$WORK/ours/$spp/reference.exr" "$WORK/ours/long/reference.exr" --json "$WORK/ours/$spp/vs_own.json" >/dev/null
    "$STRANDLAB" compare "$WORK/cycles/$spp/render.exr" "$WORK/cycles/long/render.exr" --json "$WORK/cycles/$spp/vs_own.json" >/dev/null
    "$STRANDLAB" compare "$WORK/cycles/$spp/render.exr" "$WORK/ours/long/reference.exr" --json "$WORK/cycles/$spp/vs_ours.json" >/dev/null
done

"$STRANDLAB" compare "$WORK/cycles/long/render.exr" "$WORK/ours/long/reference.exr" --json "$WORK/long_cycles_vs_ours.json" \
    --heatmap "$RESULTS/heatmap_cycles_vs_ours.png"
"$STRANDLAB" compare "$WORK/cycles/long_plus_alpha/render.exr" "$WORK/ours/long/reference.exr" \
    --json "$WORK/long_plus_alpha_vs_ours.json"
# Per-channel means and the previews (Blender's Python has numpy and reads EXR).
blender -b --factory-startup --python "$HERE/exr_stats.py" -- "$WORK/image_stats.json" "$RESULTS" \
    "ours=$WORK/ours/long/reference.exr" "cycles=$WORK/cycles/long/render.exr" \
    "cycles_plus_alpha=$WORK/cycles/long_plus_alpha/render.exr" >"$WORK/exr_stats.log" 2>&1
python3 "$HERE/analyze.py" "$WORK" "$RESULTS/crosscheck.json" --spp $SPPS --long "$LONG"
