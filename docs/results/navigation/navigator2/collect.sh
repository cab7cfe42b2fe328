#!/bin/bash
# Collect navigator 2's routes (runs/nav2-{val,test}-NAME-gainG-K, by runs/evalnav2.sh: the ensemble of
# runs/nav/NAME-s0..2, mirror-averaged, gain G) into docs/results/navigation/navigator2/ (v18's into
# ../v18/), and compare them, paired, with the drivers under navigator 1 and with each other (PLAN.md,
# ../v18/PLAN.md).
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; N=$V/navigator2; W=$V/v18; C=$V/cells; E=$V/ensemble
P="python $E/paired.py"; F=$V/colour-v6/routefail.py
source docs/results/navigation/gather.sh  # gather OUT PREFIX PARTS...
REASONS=$(mktemp); trap 'rm -f "$REASONS"' EXIT
gather $N/v17-val runs/nav2-val-colour-v17-gain0.998 0 8
gather $N/v17-test runs/nav2-test-colour-v17-gain0.998 0 8 16
gather $N/rgb-test runs/nav2-test-rgb-v15-gain0.926 0 8 16
gather $N/expert-test runs/nav2-test-expert 0 8 16  # runs/expertnav2.sh K: --expert-only
for R in runs/nav2-val-colour-v18-gain*-0; do g=${R#runs/nav2-val-colour-v18-gain}; g=${g%-0}; gather $W/val-gain$g runs/nav2-val-colour-v18-gain$g 0 8; done
for R in runs/nav2-test-colour-v18-gain*-0; do g=${R#runs/nav2-test-colour-v18-gain}; g=${g%-0}; gather $W/test-gain$g runs/nav2-test-colour-v18-gain$g 0 8 16; done
{ echo "# navigator 2 (PLAN.md) and colour v18 (../v18/PLAN.md): ensembles of 3 seeds, mirror-averaged, each its own gain"; echo
  echo "## validation routes (rooms 0-15, 4 pairs a room)"
  [ -d $N/v17-val ] && { echo "v17's driver, navigator 2 against navigator 1 (the choice):"; $P --split val --any $N/v17-val $C/v17-val-gain0.998; }
  for d in $W/val-gain*; do [ -d $d ] && { echo "v18's driver against v17's, both navigator 2 (the choice):"; $P --split val --any $d $N/v17-val; }; done
  echo; echo "## test routes (rooms 0-23, the same 96 pairs): the report"
  [ -d $N/v17-test ] && { echo "v17's driver, navigator 2 against navigator 1:"; $P --any $N/v17-test $C/v17-test-gain0.998; }
  [ -d $N/rgb-test ] && { echo "raw RGB v15's driver, navigator 2 against navigator 1:"; $P --any $N/rgb-test $E/test-rgb012-gain0.926; }
  [ -d $N/expert-test ] && { echo "the command-obeying expert, navigator 2 against navigator 1:"; $P --any $N/expert-test $V/arrival/window/expert; }
  [ -d $N/v17-test ] && [ -d $N/rgb-test ] && { echo "v17's driver against raw RGB v15's, both navigator 2:"; $P --any $N/v17-test $N/rgb-test; }
  for d in $W/test-gain*; do
    [ -d $d ] || continue
    echo "v18's driver against v17's, both navigator 2:"; $P --any $d $N/v17-test
    [ -d $N/rgb-test ] && { echo "v18's driver against raw RGB v15's, both navigator 2:"; $P --any $d $N/rgb-test; }
  done
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $C/v17-val-gain0.998 $N/v17-val $W/val-gain* $C/v17-test-gain0.998 $E/test-rgb012-gain0.926 $N/v17-test $N/rgb-test $W/test-gain*
  echo; echo "## first failure reasons"
  for d in $C/v17-val-gain0.998 $N/v17-val $W/val-gain*; do
    [ -d $d ] && { cat $d/routes*.jsonl > "$REASONS"; python $F --split val "$REASONS" | sed "s|$REASONS|$d|"; }
  done
  for d in $C/v17-test-gain0.998 $E/test-rgb012-gain0.926 $N/v17-test $N/rgb-test $W/test-gain*; do [ -d $d ] && python $F $d/routes.jsonl; done
} > $N/routes.txt 2>&1
cat $N/routes.txt
{ echo; echo "## pooled: success with its 95 % CI clustered by room"
  python $N/summary.py $N/v17-val $N/v17-test $N/rgb-test $N/expert-test $W/val-gain* $W/test-gain* 2>/dev/null
} >> $N/routes.txt
tail -n +$(grep -n "^## pooled" $N/routes.txt | cut -d: -f1) $N/routes.txt
