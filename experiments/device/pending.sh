#!/usr/bin/env bash
# On the GPU machine, one call for what the 2026-12-24 sessions left unmeasured there. Here:
# `TESTS=test_methods bash experiments/device/pack_full.sh`, results/ moved aside for the call;
# carry .gl/ (libvulkan1 and the GLVND packages), .device/full/, .device/debs/, .device/debs-rt/
# and .device/tests/ (about 60 MiB with the tree):
# 1. the marching methods' and the density's GPU tests under the validation layer on the NVIDIA
#    driver (the batched march, probes' lanes and the merged splat ran there untested);
# 2. the splat with and without merge_splat (volume-raymarch on training-long and all of hero);
# 3. probes' trace_lanes 1 / 4 / 8 on training-long with LOD and culling, which should settle
#    its default (on hero with LOD 8 is 1.25x the trace before trace_lanes: docs/methods.md).
# Writes $OUT/gpu-tests.txt and $OUT/march.tar.gz (pass_times.py's summary printed; a call brings back
# a handful of files only). Run on an H100 on 2026-12-24: results/perf/h100-2026-12-24c/pending/.
set -uo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-/tmp/strandlab-out}"
GTEST_FILTER='Probes*:VolumeRaymarch*:DensityVolume*' timeout 200 bash experiments/device/gpu_tests.sh |
  grep -E "GPU:|FAILED|PASSED|tests ran" || echo "pending.sh: the GPU tests did not finish" >&2
SCENES="training-long hero" timeout 180 bash experiments/device/march_ab.sh \
  volume-raymarch:nomerge=.device/full/shaders,merge_splat=false volume-raymarch:merge=.device/full/shaders,merge_splat=true
SCENES=training-long-lod timeout 150 bash experiments/device/march_ab.sh probes:lanes8=.device/full/shaders,trace_lanes=8 \
  probes:lanes4=.device/full/shaders,trace_lanes=4 probes:lanes1=.device/full/shaders,trace_lanes=1
tar -czf "$OUT/march.tar.gz" -C "$OUT" march && rm -rf "$OUT/march"
