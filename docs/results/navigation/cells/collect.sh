#!/bin/bash
# Collect colour v16's and v17's routes (runs/valroutes-v1Nens-gainG-{0,8}, runs/testroutes-v1Nens-gainG-{0,8,16},
# by runs/evalv16.sh and evalv17.sh) into docs/results/navigation/cells/ (v17's as v17-*), and compare them,
# paired, with the committed drivers (PLAN.md and its amendment).
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; C=$V/cells; E=$V/ensemble; P="python $E/paired.py"; F=$V/colour-v6/routefail.py
source docs/results/navigation/gather.sh  # gather OUT PREFIX PARTS...
REASONS=$(mktemp); trap 'rm -f "$REASONS"' EXIT
for R in runs/valroutes-v16ens-gain*-0; do g=${R#runs/valroutes-v16ens-gain}; g=${g%-0}; gather $C/val-gain$g runs/valroutes-v16ens-gain$g 0 8; done
for R in runs/testroutes-v16ens-gain*-0; do g=${R#runs/testroutes-v16ens-gain}; g=${g%-0}; gather $C/test-gain$g runs/testroutes-v16ens-gain$g 0 8 16; done
for R in runs/valroutes-v17ens-gain*-0; do g=${R#runs/valroutes-v17ens-gain}; g=${g%-0}; gather $C/v17-val-gain$g runs/valroutes-v17ens-gain$g 0 8; done
for R in runs/testroutes-v17ens-gain*-0; do g=${R#runs/testroutes-v17ens-gain}; g=${g%-0}; gather $C/v17-test-gain$g runs/testroutes-v17ens-gain$g 0 8 16; done
{ echo "# colour v16 (v15 with features: cells), its 3 seeds as one driver, mirror-averaged, with its own gain: PLAN.md"; echo
  echo "## slopes of the driver's steering on the expert's, mid-edge"
  for f in $C/calibrate-*.txt $C/v17-calibrate-*.txt; do [ -f $f ] || continue; echo "$f:"; cat $f; done; echo
  echo "## validation routes (rooms 0-15, 4 pairs a room): the choice, against v15's driver (ensemble, mirror-averaged, gain 1.438)"
  for d in $C/val-gain*; do [ -d $d ] && $P --split val --any $d $E/val-gain1.438; done
  for d in $C/v17-val-gain*; do [ -d $d ] && { echo "v17 (the amendment), against v15's driver (v16 was not chosen):"; $P --split val --any $d $E/val-gain1.438; echo "v17 against v16's driver:"; $P --split val --any $d $C/val-gain1.296; }; done
  echo; echo "## test routes (rooms 0-23, the same 96 pairs): the report"
  for d in $C/test-gain*; do
    [ -d $d ] || continue
    echo "against v15's driver:"; $P --any $d $E/test-012-gain1.438
    echo "against raw RGB v15's driver (ensemble, mirror-averaged, gain 0.926):"; $P --any $d $E/test-rgb012-gain0.926
  done
  for d in $C/v17-test-gain*; do
    [ -d $d ] || continue
    echo "v17 against v15's driver:"; $P --any $d $E/test-012-gain1.438
    echo "v17 against v16's driver:"; $P --any $d $C/test-gain1.296
    echo "v17 against raw RGB v15's driver:"; $P --any $d $E/test-rgb012-gain0.926
  done
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $E/val-gain1.438 $C/val-gain* $C/v17-val-gain* $E/test-012-gain1.438 $E/test-rgb012-gain0.926 $C/test-gain* $C/v17-test-gain*
  echo; echo "## first failure reasons"
  for d in $E/val-gain1.438 $C/val-gain* $C/v17-val-gain*; do
    [ -d $d ] && { cat $d/routes*.jsonl > "$REASONS"; python $F --split val "$REASONS" | sed "s|$REASONS|$d|"; }
  done
  for d in $E/test-012-gain1.438 $E/test-rgb012-gain0.926 $C/test-gain* $C/v17-test-gain*; do [ -d $d ] && python $F $d/routes.jsonl; done
} > $C/routes.txt 2>&1
cat $C/routes.txt
