#!/bin/bash
# Collect colour v15's routes (runs/valroutes-v15*, runs/testroutes-v15*-{0,8,16}, by runs/evalv15.sh)
# into docs/results/navigation/colour-v15/, and compare them, paired, with the committed routes.
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
REASONS=$(mktemp); trap 'rm -f "$REASONS"' EXIT
V=docs/results/navigation; C=$V/colour-v15; F="python $V/colour-v13/fresh.py"; W=$V/arrival/window
for tag in "" -sym; do
  R=runs/valroutes-v15$tag; [ -f $R/navigation.md ] || continue
  mkdir -p $C/val$tag; cp $R/routes.jsonl $R/navigation.md $C/val$tag/
done
if [ -f runs/lanes-v15/navigation.md ]; then
  mkdir -p $C/lanes; cp runs/lanes-v15/{junctions.jsonl,lane.jsonl,navigation.md} $C/lanes/
fi
for tag in "" -sym; do
  ls runs/testroutes-v15$tag-16/navigation.md >/dev/null 2>&1 || continue
  mkdir -p $C/test$tag; : > $C/test$tag/routes.jsonl
  for k in 0 8 16; do
    cat runs/testroutes-v15$tag-$k/routes.jsonl >> $C/test$tag/routes.jsonl
    cp runs/testroutes-v15$tag-$k/navigation.md $C/test$tag/navigation-rooms$k.md
  done
done
{ echo "# colour v15 (v6 with dagger.mirror), 3 seeds: validation routes (rooms 0-15, 4 pairs a room) to choose on, test routes (rooms 0-23, the same 288 pairs) to report; PLAN.md"; echo
  echo "## validation routes: v15 against v6 (the arrival window, committed), paired"
  $F v15=$C/val v6=$V/arrival/v6-val-window | tail -6; echo
  [ -d $C/val-sym ] && { echo "## validation routes: v15 symmetric against v15, paired"; $F v15-symmetric=$C/val-sym v15=$C/val | tail -6; echo; }
  [ -d $C/lanes ] && { echo "## junction trials and lane control, validation rooms 0-15: v15 against v6 (committed), paired"; $F v15=$C/lanes v6=$V/colour-v6/val | tail -8; echo; }
  echo "## first failure reasons, validation routes"
  for d in $V/arrival/v6-val-window $C/val $C/val-sym; do
    [ -d $d ] && { cat $d/routes*.jsonl > "$REASONS"; python $V/colour-v6/routefail.py --split val "$REASONS" | sed "s|$REASONS|$d|"; }
  done; echo
  if [ -d $C/test ]; then
    echo "## test routes: v15 against v6, v13 and raw RGB (all with the arrival window), paired"
    $F v15=$C/test v6=$W/v6 | tail -6
    $F v15=$C/test v13=$W/v13 | tail -1
    $F v15=$C/test rgb=$W/rgb-v6 | tail -1; echo
    [ -d $C/test-sym ] && { echo "## test routes: v15 symmetric against v15 and v6, paired"; $F v15-symmetric=$C/test-sym v15=$C/test | tail -6; $F v15-symmetric=$C/test-sym v6=$W/v6 | tail -1; $F v15-symmetric=$C/test-sym v13=$W/v13 | tail -1; $F v15-symmetric=$C/test-sym rgb=$W/rgb-v6 | tail -1; echo; }
    echo "## first failure reasons, test routes"
    for d in $W/v6 $W/v13 $W/rgb-v6 $C/test $C/test-sym; do
      [ -d $d ] && { cat $d/routes*.jsonl > "$REASONS"; python $V/colour-v6/routefail.py "$REASONS" | sed "s|$REASONS|$d|"; }
    done
  fi
  echo; echo "## decisions on the routes (correct / reached) and localisation within 0.5 m near junctions (mean over routes)"
  for d in $V/arrival/v6-val-window $C/val $C/val-sym $W/v6 $W/v13 $W/rgb-v6 $C/test $C/test-sym; do
    [ -d $d ] && python -c "
import json, sys, glob
rows = [json.loads(l) for f in sorted(glob.glob('$d/routes*.jsonl')) for l in open(f)]
js = [j for r in rows for j in r['junctions'] if j['taken'] is not None]
loc = [r['localisation_near_junctions_within_0.5m'] for r in rows if r['localisation_near_junctions_within_0.5m'] is not None]
print(f'$d: {len(rows)} routes, decisions {sum(j[\"taken\"] == j[\"intended\"] for j in js)}/{len(js)}, localised near junctions {sum(loc) / len(loc):.3f}')
"
  done
} > $C/routes.txt 2>&1
cat $C/routes.txt
