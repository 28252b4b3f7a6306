#!/usr/bin/env bash
# Packs the runtime-only binary, its shaders and the shared libraries it needs beyond the
# Vulkan loader into .device/ (git-ignored), to carry to a GPU machine.
set -euo pipefail
cd "$(dirname "$0")/../.."
rm -rf .device/bin .device/lib && mkdir -p .device/bin .device/lib  # .device/bake/ (baked files) is kept
cp build/bin/strandlab-rt .device/bin/
cp -r build/bin/shaders .device/bin/
for lib in libtinyobjloader.so.2rc10 libspdlog.so.1.10 libfmt.so.9; do
  cp -L "/lib/x86_64-linux-gnu/$lib" .device/lib/
done
du -sh .device
