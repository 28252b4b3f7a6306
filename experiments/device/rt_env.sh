# Sourced by the device scripts that run the runtime binary (strandlab-rt) directly: makes the
# output folder DIR with the GPU's name, driver and clock in DIR/gpu.txt, unpacks the carried
# libraries (experiments/device/run_full.sh with RT=1), puts them on the library path, and
# points the loader at the NVIDIA driver where BINARY does not see it.
# Usage: source experiments/device/rt_env.sh BINARY DIR
mkdir -p "$2"
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv > "$2/gpu.txt" 2>&1
RT=1 bash experiments/device/run_full.sh info > /dev/null 2>&1
export LD_LIBRARY_PATH="/tmp/strandlab-root/usr/lib/x86_64-linux-gnu:/tmp/strandlab-root/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}"
icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
[ -f "$icd" ] && ! "$1" info 2>/dev/null | grep -qi nvidia && export VK_DRIVER_FILES=$icd
