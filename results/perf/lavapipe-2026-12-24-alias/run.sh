cd /work/main
for fmt in float rgb9e5; do for al in true false; do
  build/bin/strandlab render experiments/scenes/hero.json --method unshadowed --set 'effects=["lod","occlusion-culling"]' \
    --set pipeline.shaded_format=$fmt --set pipeline.alias_transients=$al --frames-timed 1 --warmup 0 \
    --out /tmp/alias/hero-lod-$fmt-$al > /tmp/alias/log-$fmt-$al.txt 2>&1
done; done
echo done > /tmp/alias/done
