#!/bin/bash
# Collect mapsteer/PLAN.md's routes (runs/nav2-{val,test}-mapsteerW-K, by runs/evalmapsteer.sh) into
# docs/results/navigation/mapsteer/, and compare them, paired, with v18's recipe (gain 1.15, no map steering).
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; W=$V/mapsteer; E=$V/ensemble
P="python $E/paired.py"; F=$V/colour-v6/routefail.py
BV=$V/v18-gain/val-gain1.15+$V/fresh-val/val-colour-v18-gain1.15; BT=$V/fresh-val/test48-colour-v18-gain1.15
source docs/results/navigation/gather.sh  # gather OUT PREFIX PARTS...
for w in 0.3 0.6; do gather $W/val-mapsteer$w runs/nav2-val-mapsteer$w 0 8 16 24 32 40 48 56; done
gather $W/v2-val-mapsteer0.6fo runs/nav2-val-mapsteer0.6fo 0 8 16 24  # the amendment: rooms 0-31
for R in runs/nav2-test-mapsteer*-0; do w=${R#runs/nav2-test-mapsteer}; w=${w%-0}; gather $W/test-mapsteer$w runs/nav2-test-mapsteer$w 0 8 16 24 32 40; done
{ echo "# the map's steering as a prior (PLAN.md), on v18's recipe (3 seeds, mirror-averaged, gain 1.15, navigator 2), against it without"; echo
  echo "## validation routes (rooms 0-63, 4 pairs a room): the choice"
  for d in $W/val-mapsteer*; do [ -d $d ] && { echo "${d##*/val-}"; $P --split val --any $d $BV; }; done
  echo; echo "## the amendment (v2: the prior only while the command is follow), validation rooms 0-31: against w = 0.6"
  [ -d $W/v2-val-mapsteer0.6fo ] && $P --split val --any $W/v2-val-mapsteer0.6fo $W/val-mapsteer0.6
  echo; echo "## test routes (rooms 0-47, the same 192 pairs): the report"
  for d in $W/test-mapsteer*; do [ -d $d ] && { echo "${d##*/test-}"; $P --any $d $BT; }; done
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $V/v18-gain/val-gain1.15 $V/fresh-val/val-colour-v18-gain1.15 $W/val-mapsteer* $W/v2-val-* $BT $W/test-mapsteer*
  echo; echo "## first failure reasons"
  for d in $V/v18-gain/val-gain1.15 $V/fresh-val/val-colour-v18-gain1.15 $W/val-mapsteer* $W/v2-val-*; do [ -d $d ] && python $F --split val $d/routes.jsonl; done
  for d in $BT $W/test-mapsteer*; do [ -d $d ] && python $F $d/routes.jsonl; done
  echo; echo "## where the lane was lost (within 1.5 m of a tight arc or not)"
  for d in $W/val-mapsteer* $W/v2-val-* $W/test-mapsteer*; do [ -d $d ] && { echo "${d#$V/}:"; python $V/v19/lane_spots.py $d/routes.jsonl | sed -n '1p;$p'; }; done
  echo; echo "## pooled: success with its 95 % CI clustered by room, time to goal"
  python $V/navigator2/summary.py $V/v18-gain/val-gain1.15 $V/fresh-val/val-colour-v18-gain1.15 $W/val-mapsteer* $W/v2-val-* $BT $W/test-mapsteer* 2>/dev/null
} > $W/routes.txt 2>&1
cat $W/routes.txt
