#!/usr/bin/env bash
cd /work/main
dup='lights=[{"type":"directional","direction":[-0.4,-0.6,-0.7],"color":[1,0.97,0.92],"intensity":2.4,"shadows":true},'
dup+='{"type":"directional","direction":[-0.4,-0.6,-0.7],"color":[0.8,0.9,1],"intensity":0.6,"shadows":true},'
dup+='{"type":"point","position":[-0.6,1.7,0.9],"color":[1,1,1],"intensity":1.5,"shadows":false},'
dup+='{"type":"environment","color":[0.4,0.45,0.5],"intensity":1.0}]'
r() { local n=$1; shift; ./build/bin/strandlab render experiments/scenes/hero.json --method volume-raymarch --set resolution=384,216 --warmup 1 --frames-timed 3 "$@" --out /tmp/lprm/$n > /tmp/lprm/$n.log 2>&1; cp /tmp/lprm/$n/volume-raymarch.json /tmp/lprm/$n.json; }
r default; r no-stop --set early_stop=false; r image --set density_image=true; r dup --set "$dup"; r dup-noshare --set "$dup" --set share_directions=false
echo finished > /tmp/lprm/done
