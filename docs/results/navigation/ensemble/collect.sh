#!/bin/bash
# Collect the ensembles' routes (runs/valroutes-ens*, runs/testroutes-ens*-{0,8,16}) into
# docs/results/navigation/ensemble/, and compare them, paired, with the committed routes.
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
REASONS=$(mktemp); trap 'rm -f "$REASONS"' EXIT
V=docs/results/navigation; E=$V/ensemble; P="python $E/paired.py"; F=$V/colour-v6/routefail.py
for R in runs/valroutes-ens*; do
  [ -f $R/navigation.md ] || continue
  d=$E/val${R#runs/valroutes-ens012}; d=${d%-}; mkdir -p $d; cp $R/routes.jsonl $R/navigation.md $d/
done
for R in runs/testroutes-ens*-16; do
  base=${R%-16}; tag=${base#runs/testroutes-ens}
  ls $base-{0,8,16}/navigation.md >/dev/null 2>&1 || continue
  d=$E/test-$tag; mkdir -p $d; : > $d/routes.jsonl
  for k in 0 8 16; do cat $base-$k/routes.jsonl >> $d/routes.jsonl; cp $base-$k/navigation.md $d/navigation-rooms$k.md; done
done
{ echo "# The ensemble driver (colour v15 seeds, mirror-averaged): PLAN.md"; echo
  echo "## validation routes (rooms 0-15, 4 pairs a room): the choice"
  $P --split val $E/val $V/colour-v15/val-sym
  for d in $E/val-gain*; do [ -d $d ] && { echo "with the gain ($d) against without:"; $P --split val $d $E/val; }; done
  if ls runs/valroutes-v15-sym-gain-s*/navigation.md >/dev/null 2>&1; then
    G=$E/val-single-gain; mkdir -p $G
    for k in 0 1 2; do cp runs/valroutes-v15-sym-gain-s$k/routes.jsonl $G/routes-s$k.jsonl; cp runs/valroutes-v15-sym-gain-s$k/navigation.md $G/navigation-s$k.md; done
    echo "the ablation: each seed mirror-averaged with its own gain, against itself without (paired seed for seed):"
    $P --split val $G $V/colour-v15/val-sym
  fi
  echo; echo "## test routes (rooms 0-23, the same 96 pairs): the report"
  $P $E/test-012 $V/colour-v15/test-sym
  $P --any $E/test-012 $V/arrival/window/rgb-v6
  for d in $E/test-012-gain*; do [ -d $d ] && { echo "with the gain ($d):"; $P $d $E/test-012; $P $d $V/colour-v15/test-sym; $P --any $d $V/arrival/window/rgb-v6; }; done
  for d in $E/test-rgb*; do [ -d $d ] && { echo "raw RGB ($d):"; $P --any $E/test-012-gain1.438 $d; $P --any $d $V/arrival/window/rgb-v6; }; done
  if ls runs/testroutes-rgb-v15-plain-s*/navigation.md >/dev/null 2>&1; then
    R=$E/test-rgb-v15-plain; mkdir -p $R
    for k in 0 1 2; do cp runs/testroutes-rgb-v15-plain-s$k/routes.jsonl $R/routes-s$k.jsonl; cp runs/testroutes-rgb-v15-plain-s$k/navigation.md $R/navigation-s$k.md; done
    echo "raw RGB v15 one policy a seed, plain (test rooms 0-7), and the raw ensemble against them (its routes in rooms 8-23 left out):"
    $P --any $R $V/arrival/window/rgb-v6; $P $E/test-rgb012-gain0.926 $R
  fi
  L=""; for m in 12 02 01; do [ -d $E/test-$m ] && L="$L+$E/test-$m"; done
  [ -n "$L" ] && { echo; echo "## the leave-one-out ensembles of two, against their members"; $P ${L#+} $V/colour-v15/test-sym; }
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $V/colour-v15/val-sym $E/val* $V/arrival/window/rgb-v6 $V/colour-v15/test-sym $E/test-*
  echo; echo "## first failure reasons"
  for d in $V/colour-v15/val-sym $E/val $E/val-gain* $E/val-single-gain; do
    [ -d $d ] && { cat $d/routes*.jsonl > "$REASONS"; python $F --split val "$REASONS" | sed "s|$REASONS|$d|"; }
  done
  for d in $V/colour-v15/test-sym $E/test-*; do [ -d $d ] && python $F $d/routes.jsonl; done
} > $E/routes.txt 2>&1
cat $E/routes.txt
