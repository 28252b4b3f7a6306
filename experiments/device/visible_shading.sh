#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): issue 9 item 2, shading
# only what is visible. hero (with the talk's lod and occlusion culling) and the crowd (its
# own lod and occlusion culling) at 1920x1080, each method rendered twice side by side on
# the warm GPU: shade and the method's per-vertex pass on the vertex list (the default) and
# on every vertex of the drawn prefix (pipeline.every_vertex=1, as before the list).
# Writes $OUT/visible/<scene>_<method>_<list|every>.json.
#   VIS_SCENES (default "hero crowd"), VIS_METHODS (default "unshadowed baked-sh volume-raymarch").
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
mkdir -p "$OUT/visible"
for s in ${VIS_SCENES:-hero crowd}; do
  extra=()
  [ "$s" = hero ] && extra=(--set 'effects=["lod","occlusion-culling"]')
  for m in ${VIS_METHODS:-unshadowed baked-sh volume-raymarch}; do
    mset=()
    if [ "$m" = baked-sh ]; then
      # Baked first, in its own process: a render that bakes in-process runs its frames at
      # the GPU's idle clock (results/perf/h200-2026-12-20b/).
      bash experiments/device/run_full.sh bake "experiments/scenes/$s.json" --set rays=16 \
        --out "/tmp/visible/$s-16.bsh" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
      mset=(--set rays=16 --set "file=/tmp/visible/$s-16.bsh")
    fi
    for mode in list every; do
      ev=0; [ "$mode" = every ] && ev=1
      bash experiments/device/run_full.sh render "experiments/scenes/$s.json" --method "$m" --device nvidia \
        --warmup 3 --warmup-s 2 --frames-timed 9 "${extra[@]}" "${mset[@]}" --set "pipeline.every_vertex=$ev" \
        --out "/tmp/visible/$s-$mode" 2>&1 | grep -v -E '[0-9]+% \(' | tail -2
      cp "/tmp/visible/$s-$mode/$m.json" "$OUT/visible/${s}_${m}_${mode}.json" 2>/dev/null
    done
  done
done
ls -la "$OUT/visible"
