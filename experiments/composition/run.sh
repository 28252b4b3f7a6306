#!/bin/bash
# Composition with transparents and facial hair against the path tracer (results/composition/).
# For each scene a path-traced reference from two seeded batches (merged; their relMSE against
# each other measures the noise), then renders of the same frame with the talk's heuristics on
# and with each one off, every one compared with the merged reference:
#   hair-particles.json  talk (as written), no-hair-bias (composition.hair_bias = 0),
#                        hard-particles (smoke softness 0), no-glass-bias (back glass
#                        sort_bias 0), no-transparents (the frame without them)
#   facial-hair.json     talk (facial_first), plain-sort (facial_first off)
# The hair's visibility method is METHOD (deep-opacity) in every render, so renders of one scene
# differ only in what the composition does.
# Environment: BIN (build/bin/strandlab), OUT (results/composition/run), SPP (64 per batch),
# METHOD (deep-opacity), SCENES (default "hair-particles facial-hair").
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/bin/strandlab}
OUT=${OUT:-results/composition/run}
SPP=${SPP:-64}
METHOD=${METHOD:-deep-opacity}
for scene in ${SCENES:-hair-particles facial-hair}; do
  S=experiments/scenes/$scene.json
  O=$OUT/$scene
  mkdir -p "$O"
  if [ ! -f "$O/reference-merged.exr" ]; then
    "$BIN" reference "$S" --spp "$SPP" --seed 1 --out "$O/reference"
    "$BIN" reference "$S" --spp "$SPP" --seed 2 --out "$O/reference-seed2"
    "$BIN" merge "$O/reference/reference.exr" "$O/reference-seed2/reference.exr" --out "$O/reference-merged.exr"
    "$BIN" compare "$O/reference/reference.exr" "$O/reference-seed2/reference.exr" --json "$O/reference-halves.json"
  fi
  case $scene in
    hair-particles) variants="talk no-hair-bias hard-particles no-glass-bias no-transparents" ;;
    facial-hair) variants="talk plain-sort" ;;
    *) variants="talk" ;;
  esac
  for v in $variants; do
    case $v in
      talk) set=() ;;
      no-hair-bias) set=(--set 'composition={"hair_bias":0}') ;;
      hard-particles) set=(--set 'transparents[1].softness=0') ;;
      no-glass-bias) set=(--set 'transparents[0].sort_bias=0') ;;
      no-transparents) set=(--set 'transparents=[]') ;;
      plain-sort) set=(--set 'composition={"facial_first":false}') ;;
    esac
    STRANDLAB_VALIDATION=1 "$BIN" render "$S" --method "$METHOD" --warmup 0 --frames-timed 1 "${set[@]}" --out "$O/$v"
    "$BIN" compare "$O/$v/$METHOD.exr" "$O/reference-merged.exr" --json "$O/$v/compare.json" --heatmap "$O/$v/flip.png"
  done
done
