#!/usr/bin/env bash
set -u
o=$OUT/r; mkdir -p $o/order
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv,noheader > $o/gpu.txt 2>&1
r() { # name scene order process [args]
  local n=$1 sc=$2 f=$3 p=$4; shift 4
  bash experiments/device/run_full.sh render experiments/scenes/$sc.json --method volume-raymarch --device nvidia \
    --warmup 3 --frames-timed 9 --set march_order=$f "$@" --out /tmp/mo/$n-$f-$p > /dev/null 2>&1
  cp /tmp/mo/$n-$f-$p/volume-raymarch.json $o/order/$n-$f-$p.json 2>/dev/null || echo "no json $n $f $p"
}
r warm training-long list 0
for p in 1 2; do for f in list across_strands; do
  r hero hero $f $p
  r hero-culled hero $f $p --set 'effects=["occlusion-culling"]'
  r training-long training-long $f $p
done; done
GTEST_FILTER='VolumeRaymarch.*' bash experiments/device/gpu_tests.sh > $o/gpu-tests.txt 2>&1
tail -3 $o/gpu-tests.txt
for f in $o/order/*.json; do python3 -c "
import json,sys; j=json.load(open('$f')); print('$f'.split('/')[-1], [round(p['ms'],3) for p in j['passes'] if p['name']=='volume_raymarch'])"; done
cd $OUT && tar czf all.tgz r && rm -rf r
