#!/bin/bash
# Collect colour v19's routes (runs/nav2-{val,test}-colour-v19-gainG-K, by runs/evalnav2.sh) and v18's on
# validation rooms 0-31 into docs/results/navigation/v19/, and compare them, paired (PLAN.md).
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; W=$V/v19; O=$V/v18; E=$V/ensemble
P="python $E/paired.py"; F=$V/colour-v6/routefail.py
source docs/results/navigation/gather.sh  # gather OUT PREFIX PARTS...
gather $W/v18-val32 runs/nav2-val-colour-v18-gain0.994 0 8 16 24
for R in runs/nav2-val-colour-v19-gain*-0; do g=${R#runs/nav2-val-colour-v19-gain}; g=${g%-0}; gather $W/val-gain$g runs/nav2-val-colour-v19-gain$g 0 8 16 24; done
for R in runs/nav2-test-colour-v19-gain*-0; do g=${R#runs/nav2-test-colour-v19-gain}; g=${g%-0}; gather $W/test-gain$g runs/nav2-test-colour-v19-gain$g 0 8 16; done
{ echo "# colour v19 (PLAN.md) against v18: ensembles of 3 seeds, mirror-averaged, each its own gain, navigator 2"; echo
  echo "## validation routes (rooms 0-31, 4 pairs a room): the choice"
  for d in $W/val-gain*; do [ -d $d ] && { echo "v19's driver against v18's:"; $P --split val --any $d $W/v18-val32; }; done
  echo; echo "## test routes (rooms 0-23, the same 96 pairs): the report"
  for d in $W/test-gain*; do [ -d $d ] && { echo "v19's driver against v18's:"; $P --any $d $O/test-gain0.994; }; done
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $W/v18-val32 $W/val-gain* $O/test-gain0.994 $W/test-gain*
  echo; echo "## first failure reasons"
  for d in $W/v18-val32 $W/val-gain*; do [ -d $d ] && python $F --split val $d/routes.jsonl; done
  for d in $O/test-gain0.994 $W/test-gain*; do [ -d $d ] && python $F $d/routes.jsonl; done
  echo; echo "## the diagnosis's check: routes whose driver lost the lane on the chord's last 1.5 m or 0.3 m past it"
  python $W/chord_end.py $W/v18-val32 $W/val-gain* $O/test-gain0.994 $W/test-gain*
  echo; echo "## pooled: success with its 95 % CI clustered by room"
  python $V/navigator2/summary.py $W/v18-val32 $W/val-gain* $W/test-gain* 2>/dev/null
} > $W/routes.txt 2>&1
cat $W/routes.txt
