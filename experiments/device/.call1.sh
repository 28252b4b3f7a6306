set -u
for f in .gl/*.deb; do dpkg -x $f /; done; ldconfig
O=$OUT/r; mkdir -p $O
S=.device/full/shaders; N=.device/sets/nearest
( time SCENES="training-long hero" OUT=$O bash experiments/device/march_ab.sh \
  volume-raymarch:base=$S \
  volume-raymarch:c05s16=$S,environment_cone=0.5 \
  volume-raymarch:c05s8=$S,environment_cone=0.5,environment_steps=8 \
  volume-raymarch:c035s6=$S,environment_cone=0.35,environment_steps=6 \
  volume-raymarch:near05s8=$N,environment_cone=0.5,environment_steps=8 \
  probes:base=$S \
  probes:c074=$S,cone=0.74 \
  probes:c074s12=$S,cone=0.74,steps=12 \
  probes:near074s12=$N,cone=0.74,steps=12 ) > $O/march-summary.txt 2>&1
tail -40 $O/march-summary.txt
source experiments/device/clocks.sh
mkdir -p $O/bench; clock_log_start $O/bench
for s in hero crowd; do
  clock_mark "bench-$s" start
  timeout 120 bash experiments/device/run_full.sh bench raster "experiments/scenes/$s.json" --device nvidia --repeat 15 \
    --only "rule32, naive 2D loop" > "$O/bench/bench-$s.txt" 2>&1
  clock_mark "bench-$s" end
  cat $O/bench/bench-$s.txt | tail -9
done
clock_log_stop
python3 experiments/device/clock_report.py $O/bench > $O/bench/clocks.txt 2>&1; tail -5 $O/bench/clocks.txt
OUT=$O GTEST_FILTER='ImageMips*:*Cone*:*MipLevels*:*DensityImage*:VolumeRaymarch.Environment*' timeout 150 bash experiments/device/gpu_tests.sh > /dev/null 2>&1
tail -5 $O/gpu-tests.txt
tar czf $OUT/call1.tgz -C $O .
