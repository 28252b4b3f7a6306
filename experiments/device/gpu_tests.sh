#!/usr/bin/env bash
# On the GPU machine (after pack_full.sh; carry .gl/ and .device/): runs the GPU test
# executables on the NVIDIA driver with the Vulkan validation layer on (a test fails on any
# validation message), the GPU-vs-CPU raster comparisons among them. Writes the GoogleTest
# output to $OUT/gpu-tests.txt. The tests name their data by the build's absolute source
# path, so that path is linked to this checkout when it does not exist here.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
mkdir -p "$OUT"
# The loader and GLVND (libGLX_nvidia, the NVIDIA Vulkan driver, needs libGLdispatch), once:
# rewriting them under a running process would break that process.
if ! ldconfig -p | grep -q libvulkan.so.1 || ! ldconfig -p | grep -q libGLdispatch.so.0; then
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
fi
root=/tmp/strandlab-root
source experiments/device/unpack.sh
# DEBS=.device/debs-rt: the runtime's few packages, all the test executables link.
unpack_debs "${DEBS:-.device/debs}"/*.deb .device/tests/*.deb
export LD_LIBRARY_PATH="$root/usr/lib/x86_64-linux-gnu:$root/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}"
export VK_LAYER_PATH="$root/usr/share/vulkan/explicit_layer.d"
export STRANDLAB_SHADERS="$PWD/.device/full/shaders" STRANDLAB_VALIDATION=1
src=$(cat .device/tests/source_dir.txt)  # STRANDLAB_SOURCE_DIR of the build (pack_full.sh)
if [ -n "$src" ] && [ ! -e "$src" ]; then mkdir -p "$(dirname "$src")"; ln -s "$PWD" "$src"; fi
if ! vulkaninfo >/dev/null 2>&1 && [ -f /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json ]; then
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
fi
# Two earlier runs on an H100 lost the driver after ~44 test cases ("no Vulkan driver
# found": vkCreateInstance -> VK_ERROR_INCOMPATIBLE_DRIVER) while each Context made and
# destroyed its own VkInstance; Contexts now share one instance per process
# (pipeline/gpu/context.cpp). The open-file limit and each executable's peak count of open
# files are still logged (ruled out as the cause: peak 35, limit 20,000).
soft=$(ulimit -Sn); hard=$(ulimit -Hn)
ulimit -n "$hard" 2>/dev/null || true
rc=0
{
  echo "GPU: $(nvidia-smi --query-gpu=name,driver_version --format=csv,noheader 2>/dev/null)"
  echo "open-file limit: soft $soft, hard $hard, tests run with $(ulimit -Sn)"
  for t in test_stages test_methods; do
    [ -x ".device/tests/$t" ] || continue
    echo "== $t"
    ".device/tests/$t" --gtest_brief=1 > "/tmp/$t.log" 2>&1 &
    pid=$!
    peak=0
    while kill -0 "$pid" 2>/dev/null; do
      n=$(ls "/proc/$pid/fd" 2>/dev/null | wc -l)
      [ "$n" -gt "$peak" ] && peak=$n
      sleep 0.2
    done
    wait "$pid" || rc=1
    grep -v -E '^\[[0-9-]+ [0-9:.]+\] \[info\]' "/tmp/$t.log"
    echo "$t: peak open files $peak"
  done
} | tee "$OUT/gpu-tests.txt"
exit $rc
