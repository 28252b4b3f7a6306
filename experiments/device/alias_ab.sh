#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full, .device/debs): transient aliasing side by side on
# hero with the talk's LOD (lod + occlusion culling), unshadowed: pipeline.alias_transients
# false / true alternately, twice, float `shaded`, then rgb9e5 with aliasing; 31 timed frames
# after 10 warm-up frames and 2 s. Frame times and memory; into $OUT/alias-ab/.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/alias-ab"
mkdir -p "$d"
render() {  # NAME ARGS...
  local name=$1; shift
  bash experiments/device/run_full.sh render experiments/scenes/hero.json --method unshadowed \
    --set 'effects=["lod","occlusion-culling"]' --device nvidia --frames-timed 31 --warmup 10 --warmup-s 2 \
    "$@" --out "/tmp/ab-$name" > "$d/$name-log.txt" 2>&1
  cp "/tmp/ab-$name/unshadowed.json" "$d/$name.json"
}
for round in 1 2; do
  render "float-off-$round" --set pipeline.alias_transients=false
  render "float-on-$round" --set pipeline.alias_transients=true
done
render rgb9e5-on --set pipeline.shaded_format=rgb9e5
python3 - "$d" <<'PY'
import json, sys, glob, os
sys.path.insert(0, "experiments/figures")
import targets_table as t
for f in sorted(glob.glob(os.path.join(sys.argv[1], "*.json"))):
    j = json.load(open(f))
    print(f"{os.path.basename(f):18s} gpu_frame_ms {j['gpu_frame_ms']:.4f}  render data {t.render_data(j) / 1e6:.1f} MB  "
          f"all buffers {j['memory_total_bytes'] / 2**20:.1f} MiB  {j['device']}")
PY
