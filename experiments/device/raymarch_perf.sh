#!/usr/bin/env bash
# On the GPU machine (carry .gl/ and .device/ from pack_full.sh): issue 9 item 5, the
# volume ray-march's three speed changes side by side on hero at 1920x1080 (all of it, no
# LOD, as the H100 figure of 9.8 ms in results/device/ was taken):
#   default      density from the buffer, early stop, lights sharing rays march once
#   no-stop      early_stop=false
#   image        density_image=true (the 3D image, hardware trilinear)
#   dup / dup-noshare  hero with its key light split in two of one direction (a warm and a
#                cool part, as a lighter might), share_directions on and off
# Writes $OUT/raymarch/<name>.json.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/raymarch"
mkdir -p "$d"
dup='lights=[{"type":"directional","direction":[-0.4,-0.6,-0.7],"color":[1,0.97,0.92],"intensity":2.4,"shadows":true},'
dup+='{"type":"directional","direction":[-0.4,-0.6,-0.7],"color":[0.8,0.9,1],"intensity":0.6,"shadows":true},'
dup+='{"type":"point","position":[-0.6,1.7,0.9],"color":[1,1,1],"intensity":1.5,"shadows":false},'
dup+='{"type":"environment","color":[0.4,0.45,0.5],"intensity":1.0}]'
render() {  # name, then arguments
  local name=$1; shift
  bash experiments/device/run_full.sh render experiments/scenes/hero.json --method volume-raymarch --device nvidia \
    --warmup 3 --warmup-s 2 --frames-timed 9 "$@" --out "/tmp/raymarch/$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
  cp "/tmp/raymarch/$name/volume-raymarch.json" "$d/$name.json" 2>/dev/null || echo "raymarch_perf.sh: $name produced no JSON" >&2
}
render default
render no-stop --set early_stop=false
render image --set density_image=true
render dup --set "$dup"
render dup-noshare --set "$dup" --set share_directions=false
ls -la "$d"
