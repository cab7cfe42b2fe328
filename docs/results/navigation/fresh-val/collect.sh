#!/bin/bash
# Collect fresh-val/PLAN.md's routes (runs/nav2-{val,test}-NAME-gainG-K, K 32-56 val, 24-40 test, by
# runs/evalnav2.sh) into docs/results/navigation/fresh-val/, and compare them, paired, with v18 at 1.15.
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; W=$V/fresh-val; E=$V/ensemble
P="python $E/paired.py"; F=$V/colour-v6/routefail.py
source docs/results/navigation/gather.sh  # gather OUT PREFIX PARTS...
for d in colour-v18-gain1.15 colour-v19-gain1.016 colour-v20-gain1.187; do
  gather $W/val-$d runs/nav2-val-$d 32 40 48 56
  gather $W/test-$d runs/nav2-test-$d 24 32 40
done
mkdir -p $W/test48-colour-v18-gain1.15  # the chosen driver on all 48 test rooms: rooms 0-23 (v18-gain/) and 24-47
cat $V/v18-gain/test-gain1.15/routes.jsonl $W/test-colour-v18-gain1.15/routes.jsonl > $W/test48-colour-v18-gain1.15/routes.jsonl
{ echo "# three drivers on fresh validation rooms 32-63 (and fresh test rooms 24-47): ensembles of 3 seeds, mirror-averaged, navigator 2 (PLAN.md)"; echo
  echo "## fresh validation routes (rooms 32-63, 4 pairs a room): the choice, against v18 at 1.15"
  for d in $W/val-colour-v19-* $W/val-colour-v20-*; do [ -d $d ] && { echo "${d##*/}:"; $P --split val --any $d $W/val-colour-v18-gain1.15; }; done
  echo; echo "## fresh test routes (rooms 24-47, 4 pairs a room): the report"
  for d in $W/test-colour-v19-* $W/test-colour-v20-*; do [ -d $d ] && { echo "${d##*/} against v18 at 1.15:"; $P --any $d $W/test-colour-v18-gain1.15; }; done
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $W/val-* $W/test-*
  echo; echo "## first failure reasons"
  for d in $W/val-*; do [ -d $d ] && python $F --split val $d/routes.jsonl; done
  for d in $W/test-*; do [ -d $d ] && python $F $d/routes.jsonl; done
  echo; echo "## pooled: success with its 95 % CI clustered by room, time to goal"
  python $V/navigator2/summary.py $W/val-* $W/test-* 2>/dev/null
} > $W/routes.txt 2>&1
cat $W/routes.txt
