#!/usr/bin/env bash
# On the GPU machine: unpacks the Vulkan loader (.gl/) into / as the device notes say, the
# carried library packages (.device/debs/, from pack_full.sh) into a private root, checks
# that the binary resolves every library and sees the NVIDIA device, then runs
# `strandlab "$@"` from .device/full/ with the NVIDIA device available.
set -euo pipefail
# The loader and GLVND (the NVIDIA Vulkan driver, libGLX_nvidia, needs libGLdispatch), once:
# rewriting them under a running process would break that process.
if ! ldconfig -p | grep -q libvulkan.so.1 || ! ldconfig -p | grep -q libGLdispatch.so.0; then
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
fi
root=/tmp/strandlab-root
source "$(dirname "$0")/unpack.sh"
# RT=1: the runtime binary (no Embree, OpenVDB, OpenEXR: renders from baked files), whose few
# libraries pack_full.sh puts in .device/debs-rt, for calls whose carry has no room for all.
bin=.device/full/strandlab
debs=.device/debs
if [ "${RT:-0}" = 1 ]; then bin=.device/full/strandlab-rt; debs=.device/debs-rt; fi
unpack_debs "$debs"/*.deb
export LD_LIBRARY_PATH="$root/usr/lib/x86_64-linux-gnu:$root/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}"
if ldd "$bin" | grep -q "not found"; then
  echo "run_full.sh: unresolved libraries:" >&2; ldd "$bin" | grep "not found" >&2; exit 1
fi
if ! "$bin" info 2>/dev/null | grep -qi nvidia; then
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
fi
exec "$bin" "$@"
