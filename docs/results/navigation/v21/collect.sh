#!/bin/bash
# Collect colour v21's routes (runs/nav2-{val,test}-colour-v21-gainG-K, by runs/evalnav2.sh) into
# docs/results/navigation/v21/, and compare them, paired, with v18's recipe at gain 1.15 (PLAN.md).
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; W=$V/v21; B=$V/v18-gain; E=$V/ensemble
P="python $E/paired.py"; F=$V/colour-v6/routefail.py
source docs/results/navigation/gather.sh  # gather OUT PREFIX PARTS...
for R in runs/nav2-val-colour-v21-gain*-0; do g=${R#runs/nav2-val-colour-v21-gain}; g=${g%-0}; gather $W/val-gain$g runs/nav2-val-colour-v21-gain$g 0 8 16 24; done
for R in runs/nav2-test-colour-v21-gain*-0; do g=${R#runs/nav2-test-colour-v21-gain}; g=${g%-0}; gather $W/test-gain$g runs/nav2-test-colour-v21-gain$g 0 8 16; done
{ echo "# colour v21 (PLAN.md) against v18 at gain 1.15: ensembles of 3 seeds, mirror-averaged, navigator 2"; echo
  echo "## validation routes (rooms 0-31, 4 pairs a room): the choice"
  for d in $W/val-gain*; do [ -d $d ] && { echo "v21 ${d##*/} against v18 gain 1.15:"; $P --split val --any $d $B/val-gain1.15; }; done
  echo; echo "## test routes (rooms 0-23, the same 96 pairs): the report"
  for d in $W/test-gain*; do [ -d $d ] && { echo "v21 ${d##*/} against v18 gain 1.15:"; $P --any $d $B/test-gain1.15; }; done
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $B/val-gain1.15 $W/val-gain* $B/test-gain1.15 $W/test-gain*
  echo; echo "## first failure reasons"
  for d in $B/val-gain1.15 $W/val-gain*; do [ -d $d ] && python $F --split val $d/routes.jsonl; done
  for d in $B/test-gain1.15 $W/test-gain*; do [ -d $d ] && python $F $d/routes.jsonl; done
  echo; echo "## the diagnosis's check: where validation routes lost the lane (within 1.5 m of a tight arc or not)"
  for d in $B/val-gain1.15 $W/val-gain*; do [ -d $d ] && { echo "${d#$V/}:"; python $V/v19/lane_spots.py $d/routes.jsonl | sed -n '1p;$p'; }; done
  echo; echo "## pooled: success with its 95 % CI clustered by room, time to goal"
  python $V/navigator2/summary.py $B/val-gain1.15 $W/val-gain* $B/test-gain1.15 $W/test-gain* 2>/dev/null
} > $W/routes.txt 2>&1
cat $W/routes.txt
