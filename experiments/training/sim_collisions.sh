#!/usr/bin/env bash
# The simulation's collision settings on the training scenes (small, training-long): each
# scene simulated for 12 frames (0.5 s; the hair falls onto the head) with the simulation
# effect alone, unshadowed, and frame 11 compared (HDR-FLIP, `strandlab compare`) with the
# converged collisions (collision_steps=8, no tolerance) and with 3 steps and no tolerance
# (the default before collision_tolerance). A setting is as accurate as that where its FLIP
# against the converged run is no larger. "default": this build's defaults (3 steps, 0.05). Writes results/training/sim-collisions/table.md.
# Usage: bash experiments/training/sim_collisions.sh [build/bin/strandlab]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin="${1:-build/bin/strandlab}"
out=results/training/sim-collisions
mkdir -p "$out"
variants=(
  "steps-8 collision_steps=8 collision_tolerance=0"
  "no-tolerance collision_tolerance=0"
  "default"
  "steps-1 collision_steps=1 collision_tolerance=0"
  "steps-2 collision_steps=2 collision_tolerance=0"
  "tolerance-0.2 collision_tolerance=0.2"
  "gradient-half sdf_gradient=true sdf_half=true collision_tolerance=0"
  "gradient-half-tolerance-0.05 sdf_gradient=true sdf_half=true"
  "margin+0.05% collision_margin=0.002001 collision_tolerance=0"
)
flip() {  # test ref -> FLIP
  "$bin" compare "$1" "$2" --json /tmp/sim-collisions/cmp.json > /dev/null
  python3 -c "import json; print(f\"{json.load(open('/tmp/sim-collisions/cmp.json'))['flip']:.4f}\")"
}
{
  echo "# Collision settings on the training scenes: frame 11 of 12 simulated frames, HDR-FLIP"
  echo
  echo "\`bash experiments/training/sim_collisions.sh\` (lavapipe, exact trilinear filter). \"margin+0.05%\" perturbs"
  echo "the margin by 1 um: the spread a negligible change grows to in 12 frames of contact. Settings not named"
  echo "are the defaults (collision_steps 3, collision_tolerance 0.05)."
  echo
  echo "| scene | setting | FLIP vs converged (collision_steps=8) | FLIP vs 3 steps, no tolerance |"
  echo "| --- | --- | ---: | ---: |"
} > "$out/table.md"
for scene in small training-long; do
  for v in "${variants[@]}"; do
    read -r name sets <<< "$v"
    args=()
    for s in $sets; do args+=(--set "simulation.$s"); done
    d="/tmp/sim-collisions/$scene-$name"
    "$bin" render "experiments/scenes/$scene.json" --method unshadowed --frames 12 --set 'effects=["simulation"]' \
      "${args[@]}" --out "$d" > /tmp/sim-collisions.log 2>&1 ||
      { tail -3 /tmp/sim-collisions.log >&2; echo "sim_collisions.sh: $scene $name failed" >&2; exit 1; }
  done
  for v in "${variants[@]}"; do
    read -r name _ <<< "$v"
    img="/tmp/sim-collisions/$scene-$name/unshadowed_f0011.exr"
    echo "| $scene | $name | $(flip "$img" "/tmp/sim-collisions/$scene-steps-8/unshadowed_f0011.exr") |" \
         "$(flip "$img" "/tmp/sim-collisions/$scene-no-tolerance/unshadowed_f0011.exr") |" >> "$out/table.md"
  done
done
cat "$out/table.md"
