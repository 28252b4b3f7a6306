#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): issue 9 item 8, frame time
# against segments drawn and against resolution, for experiments/figures/plot_scaling.py.
#   segments:   hero at 1920x1080 with the lod effect's global cap at 0.25, 0.5, 1 and 2 M
#               segments (SCALING_CAPS), the render JSON's effects.report.lod gives what was drawn
#   resolution: hero (all 2,097,152 segments) at 1280x720, 1920x1080 and 3840x2160
#               (SCALING_RESOLUTIONS)
# Method SCALING_METHOD (default unshadowed). Writes $OUT/scaling/{cap,res}-<value>.json.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/scaling"
mkdir -p "$d"
m="${SCALING_METHOD:-unshadowed}"
render() {  # name, then --set arguments
  local name=$1; shift
  bash experiments/device/run_full.sh render experiments/scenes/hero.json --method "$m" --device nvidia \
    --warmup 3 --warmup-s 2 --frames-timed 9 "$@" --out "/tmp/scaling/$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
  cp "/tmp/scaling/$name/$m.json" "$d/$name.json" 2>/dev/null || echo "scaling.sh: $name produced no JSON" >&2
}
for cap in ${SCALING_CAPS:-250000 500000 1000000 2000000}; do
  # The screen budget out of the way (1e9 per tile), so the global cap alone decides.
  render "cap-$cap" --set 'effects=["lod"]' --set "lod={\"global_cap\":$cap,\"tile_budget\":1e9}"
done
for r in ${SCALING_RESOLUTIONS:-1280x720 1920x1080 3840x2160}; do
  render "res-$r" --set "resolution=${r/x/,}"
done
ls -la "$d"
