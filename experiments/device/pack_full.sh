#!/usr/bin/env bash
# Packs the FULL offline binary (`strandlab`: references, bakes, experiments) for a GPU
# machine that has no Embree, OpenVDB, OpenEXR, TBB or assimp: the binary and its SPIR-V
# into .device/full/, and the Debian packages of every shared library that `ldd` names
# (except the C runtime and the Vulkan loader, which the machine or .gl/ provides) into
# .device/debs/. On the GPU machine experiments/device/run_full.sh unpacks them into a
# private root (never into /) and runs the binary against it.
set -euo pipefail
cd "$(dirname "$0")/../.."
rm -rf .device/full .device/debs && mkdir -p .device/full .device/debs
cp build/bin/strandlab .device/full/
cp -r build/bin/shaders .device/full/
# Library -> owning package (dpkg -S), skipping what every Debian/Ubuntu base system has.
pkgs=$(ldd build/bin/strandlab | awk '/=>/ {print $3}' | xargs -r readlink -f | sort -u |
       xargs -r dpkg -S 2>/dev/null | cut -d: -f1 | sort -u |
       grep -v -x -E 'libc6|libgcc-s1|libstdc\+\+6|libvulkan1|zlib1g' || true)
[ -n "$pkgs" ] || { echo "pack_full.sh: ldd found no libraries to carry (is build/bin/strandlab built?)" >&2; exit 1; }
(cd .device/debs && apt-get download $pkgs >/dev/null 2>&1) ||
  { echo "pack_full.sh: apt-get download failed for: $pkgs (run apt-get update first)" >&2; exit 1; }
# The runtime binary (renders from baked files) and the packages of its few libraries, for
# calls whose carry has no room for all of .device/debs (run_full.sh with RT=1).
cp build/bin/strandlab-rt .device/full/
rm -rf .device/debs-rt && mkdir -p .device/debs-rt
for p in $(ldd build/bin/strandlab-rt | awk '/=>/ {print $3}' | xargs -r readlink -f | sort -u |
           xargs -r dpkg -S 2>/dev/null | cut -d: -f1 | sort -u |
           grep -v -x -E 'libc6|libgcc-s1|libstdc\+\+6|libvulkan1|zlib1g' || true); do
  cp .device/debs/"${p}"_*.deb .device/debs-rt/
done
# The GPU test executables (TESTS, default both; TESTS=test_methods leaves 4 MB out of the
# carry) and the Vulkan validation layer, for experiments/device/gpu_tests.sh.
rm -rf .device/tests && mkdir -p .device/tests
for t in ${TESTS:-test_stages test_methods}; do
  [ -x "build/tests/$t" ] || { echo "pack_full.sh: build/tests/$t is not built" >&2; exit 1; }
  cp "build/tests/$t" .device/tests/
done
pwd > .device/tests/source_dir.txt  # the tests find their data under this path
(cd .device/tests && apt-get download vulkan-validationlayers >/dev/null 2>&1) ||
  { echo "pack_full.sh: apt-get download vulkan-validationlayers failed" >&2; exit 1; }
echo "carried packages: $(echo $pkgs | wc -w)"
du -sh .device/full .device/debs .device/debs-rt .device/tests
