#!/bin/bash
# Shadow maps against the path tracer on experiments/scenes/hair-shadows.json
# (results/shadow-maps/README.md): the path-traced reference, then three renders of the
# same frame (no shadow maps; shadow maps with only the meshes casting; shadow maps with the
# hair casting through its proxy), each compared with the reference.
# Environment: BIN (default build/bin/strandlab), OUT (results/shadow-maps/run), SPP (64),
# METHOD (the hair's visibility method, default exact-visibility, so that the hair pixels are
# the same in all three and only the meshes' shadows differ).
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/bin/strandlab}
OUT=${OUT:-results/shadow-maps/run}
SPP=${SPP:-64}
METHOD=${METHOD:-exact-visibility}
SCENE=experiments/scenes/hair-shadows.json
mkdir -p "$OUT"
"$BIN" reference "$SCENE" --spp "$SPP" --seed 1 --out "$OUT/reference"
for variant in off meshes hair; do
  case $variant in
    off) set=(--set 'effects=[]') ;;
    meshes) set=(--set 'shadow_maps={"hair":"none"}') ;;
    hair) set=() ;;
  esac
  "$BIN" render "$SCENE" --method "$METHOD" "${set[@]}" --out "$OUT/$variant"
  "$BIN" compare "$OUT/$variant/$METHOD.exr" "$OUT/reference/reference.exr" \
    --json "$OUT/$variant/compare.json" --heatmap "$OUT/$variant/flip.png"
done
