#!/usr/bin/env bash
# Compiles every shader of COMMIT into OUT_DIR (a shader folder for STRANDLAB_SHADERS, as
# experiments/device/shader_sets_ab.sh compares), with optional glslang defines (-DNAME=VALUE).
# Run in the repository after a build (it includes build/generated/).
# Usage: bash experiments/device/shader_set.sh COMMIT OUT_DIR [-DNAME=VALUE ...]
set -euo pipefail
cd "$(dirname "$0")/../.."
[ $# -ge 2 ] || { echo "usage: $0 COMMIT OUT_DIR [-DNAME=VALUE ...]" >&2; exit 2; }
commit=$1 out=$2; shift 2
[ -d build/generated ] || { echo "shader_set.sh: build/generated/ not found: build first" >&2; exit 1; }
git rev-parse --verify -q "$commit^{commit}" > /dev/null || { echo "shader_set.sh: $commit: no such commit" >&2; exit 1; }
src=$(mktemp -d)
trap 'rm -rf "$src"' EXIT
git archive "$commit" shaders | tar -x -C "$src"
mkdir -p "$out"
find "$src/shaders" -name '*.comp.glsl' | while read -r f; do
  glslangValidator -V --target-env vulkan1.2 -S comp "$@" -I"$src/shaders" -Ibuild/generated \
    -o "$out/$(basename "$f" .comp.glsl).spv" "$f" > /dev/null || { echo "shader_set.sh: $f failed to compile" >&2; exit 1; }
done
echo "$out: $(ls "$out" | wc -l) shaders of $commit $*"
