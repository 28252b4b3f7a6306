#!/bin/bash
# Shadow maps against the path tracer on experiments/scenes/hair-shadows.json
# (results/shadow-maps/README.md): a path-traced reference from two seeded batches (merged;
# their relMSE against each other measures the noise), then three renders of the same frame,
# each compared with the merged reference:
#   off     no shadow maps (effects=[]): the meshes as before this effect
#   meshes  shadow maps, only the meshes casting (shadow_maps.hair = none)
#   hair    shadow maps with the hair casting through its generated proxy (the scene as written)
# The hair's own visibility method is `unshadowed` (METHOD): the hair pixels are then the
# same in all three renders and only the meshes' shadows differ.
# Environment: BIN (default build/bin/strandlab), OUT (results/shadow-maps/run), SPP (64 per batch).
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/bin/strandlab}
OUT=${OUT:-results/shadow-maps/run}
SPP=${SPP:-64}
METHOD=${METHOD:-unshadowed}
SCENE=experiments/scenes/hair-shadows.json
mkdir -p "$OUT"
"$BIN" reference "$SCENE" --spp "$SPP" --seed 1 --out "$OUT/reference"
"$BIN" reference "$SCENE" --spp "$SPP" --seed 2 --out "$OUT/reference-seed2"
"$BIN" merge "$OUT/reference/reference.exr" "$OUT/reference-seed2/reference.exr" --out "$OUT/reference-merged.exr"
"$BIN" compare "$OUT/reference/reference.exr" "$OUT/reference-seed2/reference.exr" --json "$OUT/reference-halves.json"
for variant in off meshes hair; do
  case $variant in
    off) set=(--set 'effects=[]') ;;
    meshes) set=(--set 'shadow_maps={"hair":"none"}') ;;
    hair) set=() ;;
  esac
  STRANDLAB_VALIDATION=1 "$BIN" render "$SCENE" --method "$METHOD" --warmup 0 --frames-timed 1 "${set[@]}" --out "$OUT/$variant"
  "$BIN" compare "$OUT/$variant/$METHOD.exr" "$OUT/reference-merged.exr" \
    --json "$OUT/$variant/compare.json" --heatmap "$OUT/$variant/flip.png"
done
