#!/usr/bin/env bash
# On the GPU machine (carry .gl/, .device/full/, .device/debs-rt/ from pack_full.sh, and the
# runtime binary of the commit before in .device/base/: strandlab-rt and shaders/): the
# simulation's variants of this commit against the commit before, side by side on one warm
# GPU: simulation.state = private, workgroup (vertex-major slots) or wavefront (lanes a
# strand, one substep each); simulation.sdf_gradient = false or true (one SDF sample per
# collision step); collision_skip with the wavefront and the gradient. On the training scene training-long
# (where the defaults are chosen) and on hero (judged), the simulation effect alone,
# unshadowed at 640x360, each pass a median of 9 frames after 3 warm-up frames (no warm-up
# seconds: they slowed training-long's light frames 2.5x, results/perf/h200-2026-12-24d/); the
# base binary first and last (drift); BASE_STATE=wavefront runs the base's wavefront instead of
# its private arrays. Writes $OUT/sim-ab/<scene>-<variant>.json and prints
# simulate's time.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
d="$OUT/sim-ab"
mkdir -p "$d"
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > "$d/gpu.txt" 2>&1
export RT=1
RT=1 bash experiments/device/run_full.sh info > /dev/null 2>&1  # unpacks the libraries, finds the driver
export LD_LIBRARY_PATH="/tmp/strandlab-root/usr/lib/x86_64-linux-gnu:/tmp/strandlab-root/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}"
.device/full/strandlab-rt info 2>/dev/null | grep -qi nvidia ||
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
one() {  # name exe settings...
  local name=$1 exe=$2; shift 2
  local sets=()
  for s in "$@"; do sets+=(--set "$s"); done
  "$exe" render "experiments/scenes/$scene.json" --method unshadowed --device nvidia --warmup 3 --warmup-s 0 \
    --frames-timed 9 --set resolution=640,360 --set 'effects=["simulation"]' "${sets[@]}" \
    --out "/tmp/sim-ab/$scene-$name" 2>&1 | grep -v -E '[0-9]+% \(' | tail -1
  cp "/tmp/sim-ab/$scene-$name/unshadowed.json" "$d/$scene-$name.json" 2>/dev/null ||
    echo "sim_ab.sh: $scene-$name produced no JSON" >&2
}
new=.device/full/strandlab-rt base=.device/base/strandlab-rt
# BASE_STATE: the state the base binary runs (private, or wavefront to time a change to it).
bs="${BASE_STATE:-private}"
# QUICK=1: the base (first and last), the gradient, the wavefront with and without it, with
# collision_skip, and with the SDF image in half floats (sdf_half) only.
for scene in training-long hero; do
  one base-$bs-1 $base simulation.state=$bs
  [ "${QUICK:-0}" = 1 ] || one private-differences $new simulation.state=private
  one private-gradient $new simulation.state=private simulation.sdf_gradient=true
  [ "${QUICK:-0}" = 1 ] || one workgroup-differences $new simulation.state=workgroup
  one wavefront-differences $new simulation.state=wavefront
  one wavefront-skip $new simulation.state=wavefront simulation.collision_skip=true
  one wavefront-gradient $new simulation.state=wavefront simulation.sdf_gradient=true
  one wavefront-half $new simulation.state=wavefront simulation.sdf_half=true
  one wavefront-gradient-half $new simulation.state=wavefront simulation.sdf_gradient=true simulation.sdf_half=true
  [ "${QUICK:-0}" = 1 ] || one wavefront-gradient-skip $new simulation.state=wavefront simulation.sdf_gradient=true \
    simulation.collision_skip=true
  one base-$bs-2 $base simulation.state=$bs
done
python3 experiments/device/pass_times.py "$d" simulate
