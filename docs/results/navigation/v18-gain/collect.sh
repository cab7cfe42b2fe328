#!/bin/bash
# Collect v18's driver at a larger steering gain (runs/nav2-{val,test}-colour-v18-gainG-K, by
# runs/evalnav2.sh) into docs/results/navigation/v18-gain/, and compare it, paired, with gain 0.994 (PLAN.md).
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; S=$V/v18-gain; E=$V/ensemble
P="python $E/paired.py"; F=$V/colour-v6/routefail.py
source docs/results/navigation/gather.sh  # gather OUT PREFIX PARTS...
for t in 1.15 1.3; do
  gather $S/val-gain$t runs/nav2-val-colour-v18-gain$t 0 8 16 24
  gather $S/test-gain$t runs/nav2-test-colour-v18-gain$t 0 8 16
done
{ echo "# v18's driver (3 seeds, mirror-averaged, full throttle, navigator 2) at a larger steering gain (PLAN.md)"; echo
  echo "## validation routes (rooms 0-31, 4 pairs a room): the choice, against gain 0.994"
  for d in $S/val-gain*; do [ -d $d ] && { echo "${d##*/}:"; $P --split val --any $d $V/v19/v18-val32; }; done
  echo; echo "## test routes (rooms 0-23, the same 96 pairs): the report, against gain 0.994"
  for d in $S/test-gain*; do [ -d $d ] && { echo "${d##*/}:"; $P --any $d $V/v18/test-gain0.994; }; done
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $V/v19/v18-val32 $S/val-gain* $V/v18/test-gain0.994 $S/test-gain*
  echo; echo "## first failure reasons"
  for d in $V/v19/v18-val32 $S/val-gain*; do [ -d $d ] && python $F --split val $d/routes.jsonl; done
  for d in $V/v18/test-gain0.994 $S/test-gain*; do [ -d $d ] && python $F $d/routes.jsonl; done
  echo; echo "## pooled: success with its 95 % CI clustered by room, time to goal"
  python $V/navigator2/summary.py $V/v19/v18-val32 $S/val-gain* $V/v18/test-gain0.994 $S/test-gain* 2>/dev/null
} > $S/routes.txt 2>&1
cat $S/routes.txt
