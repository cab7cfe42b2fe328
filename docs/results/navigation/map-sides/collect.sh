#!/bin/bash
# Collect map-sides/PLAN.md's routes (runs/nav2-{val,test}-sides0.6-K, by runs/evalsides.sh) into
# docs/results/navigation/map-sides/, and compare them, paired, with the branch prior (../mapsteer-branches),
# the first-branch prior (../mapsteer) and v18's recipe without a prior.
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; W=$V/map-sides; B=$V/mapsteer-branches; M=$V/mapsteer; E=$V/ensemble
P="python $E/paired.py"; F=$V/colour-v6/routefail.py
BT=$V/fresh-val/test48-colour-v18-gain1.15
source docs/results/navigation/gather.sh  # gather OUT PREFIX PARTS...
gather $W/val-sides0.6 runs/nav2-val-sides0.6 0 8 16 24
gather $W/test-sides0.6 runs/nav2-test-sides0.6 0 8 16 24 32 40
gather $W/conditions runs/nav2-cond-sides0.6 0 8 16  # test rooms 0-23: normal (copied), dim, bright, people
gather $W/val-sides-w0 runs/nav2-val-sides0 0 8 16 24  # the ablation: side passes, no map steering
[ -f runs/nav2-train-sides0.6/navigation.md ] && { mkdir -p $W/train-sides0.6; cp runs/nav2-train-sides0.6/{routes.jsonl,navigation.md} $W/train-sides0.6/; }  # training rooms 0-11
[ -d $W/conditions ] && python $V/arrival/window/v13-conditions/conditions.py $W/conditions/routes.jsonl > $W/conditions/conditions.md
{ echo "# maps with side passes at +-0.1 m (PLAN.md), w = 0.6 and the branch prior, on v18's recipe (3 seeds, mirror-averaged, gain 1.15, navigator 2)"; echo
  echo "## validation routes (rooms 0-31, 4 pairs a room): the choice, against the branch prior (the recipe after ../mapsteer-branches)"
  [ -d $W/val-sides0.6 ] && $P --split val --any $W/val-sides0.6 $B/val-branches0.6
  echo; echo "## the ablation: side passes without the map's steering (w = 0), validation rooms 0-31, against v18's recipe (w = 0, centreline maps), then against side passes with it"
  [ -d $W/val-sides-w0 ] && $P --split val --any $W/val-sides-w0 $V/v18-gain/val-gain1.15
  [ -d $W/val-sides-w0 ] && $P --split val --any $W/val-sides0.6 $W/val-sides-w0
  echo; echo "## test rooms 0-23 under dim and bright light and with two people walking (conditions/conditions.md)"
  [ -f $W/conditions/conditions.md ] && cat $W/conditions/conditions.md
  echo; echo "## test routes (rooms 0-47, the same 192 pairs): the report, against the first-branch prior, then v18's recipe without a prior"
  [ -d $W/test-sides0.6 ] && $P --any $W/test-sides0.6 $M/test-mapsteer0.6
  [ -d $W/test-sides0.6 ] && $P --any $W/test-sides0.6 $BT
  echo; echo "## training rooms 0-11 (every run trained in them), against v18's ensemble at gain 0.994 without the map levers (stop 45)"
  [ -d $W/train-sides0.6 ] && $P --split train --any $W/train-sides0.6 $V/v18/train-gain0.994
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $B/val-branches0.6 $W/val-sides0.6 $W/val-sides-w0 $BT $M/test-mapsteer0.6 $W/test-sides0.6
  echo; echo "## first failure reasons"
  for d in $B/val-branches0.6 $W/val-sides0.6 $W/val-sides-w0; do [ -d $d ] && python $F --split val $d/routes.jsonl; done
  for d in $BT $M/test-mapsteer0.6 $W/test-sides0.6; do [ -d $d ] && python $F $d/routes.jsonl; done
  echo; echo "## where the lane was lost (within 1.5 m of a tight arc or not)"
  for d in $W/val-sides0.6 $W/test-sides0.6; do [ -d $d ] && { echo "${d#$V/}:"; python $V/v19/lane_spots.py $d/routes.jsonl | sed -n '1p;$p'; }; done
  echo; echo "## pooled: success with its 95 % CI clustered by room, time to goal"
  python $V/navigator2/summary.py $B/val-branches0.6 $W/val-sides0.6 $W/val-sides-w0 $BT $M/test-mapsteer0.6 $W/test-sides0.6 $W/conditions $W/train-sides0.6 2>/dev/null
} > $W/routes.txt 2>&1
cat $W/routes.txt
