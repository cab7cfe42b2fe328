#!/bin/bash
# Collect mapsteer-branches/PLAN.md's routes (runs/nav2-{val,test}-branches0.6-K, by runs/evalbranches.sh) into
# docs/results/navigation/mapsteer-branches/, and compare them, paired, with the current recipe (the map prior
# toward the mapping drive's branch, w = 0.6) and with v18's recipe without a prior.
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; W=$V/mapsteer-branches; M=$V/mapsteer; E=$V/ensemble
P="python $E/paired.py"; F=$V/colour-v6/routefail.py
BV=$V/v18-gain/val-gain1.15+$V/fresh-val/val-colour-v18-gain1.15; BT=$V/fresh-val/test48-colour-v18-gain1.15
source docs/results/navigation/gather.sh  # gather OUT PREFIX PARTS...
gather $W/val-branches0.6 runs/nav2-val-branches0.6 0 8 16 24 32 40 48 56
gather $W/test-branches0.6 runs/nav2-test-branches0.6 0 8 16 24 32 40
{ echo "# the map's steering toward the commanded branch (PLAN.md), w = 0.6 on v18's recipe (3 seeds, mirror-averaged, gain 1.15, navigator 2)"; echo
  echo "## validation routes (rooms 0-63, 4 pairs a room): the choice, against the current recipe (w = 0.6, first-branch prior)"
  [ -d $W/val-branches0.6 ] && $P --split val --any $W/val-branches0.6 $M/val-mapsteer0.6
  echo "## ... and against v18's recipe without a prior"
  [ -d $W/val-branches0.6 ] && $P --split val --any $W/val-branches0.6 $BV
  echo; echo "## test routes (rooms 0-47, the same 192 pairs): the report, against the current recipe"
  [ -d $W/test-branches0.6 ] && $P --any $W/test-branches0.6 $M/test-mapsteer0.6
  echo "## ... and against v18's recipe without a prior"
  [ -d $W/test-branches0.6 ] && $P --any $W/test-branches0.6 $BT
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $M/val-mapsteer0.6 $W/val-branches0.6 $BT $M/test-mapsteer0.6 $W/test-branches0.6
  echo; echo "## first failure reasons"
  for d in $M/val-mapsteer0.6 $W/val-branches0.6; do [ -d $d ] && python $F --split val $d/routes.jsonl; done
  for d in $BT $M/test-mapsteer0.6 $W/test-branches0.6; do [ -d $d ] && python $F $d/routes.jsonl; done
  echo; echo "## where the lane was lost (within 1.5 m of a tight arc or not)"
  for d in $W/val-branches0.6 $W/test-branches0.6; do [ -d $d ] && { echo "${d#$V/}:"; python $V/v19/lane_spots.py $d/routes.jsonl | sed -n '1p;$p'; }; done
  echo; echo "## pooled: success with its 95 % CI clustered by room, time to goal"
  python $V/navigator2/summary.py $M/val-mapsteer0.6 $W/val-branches0.6 $BT $M/test-mapsteer0.6 $W/test-branches0.6 2>/dev/null
} > $W/routes.txt 2>&1
cat $W/routes.txt
