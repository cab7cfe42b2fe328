#!/bin/bash
# runs/collectarrival.sh (kept here): collect the test routes with the arrival window into docs/results/navigation/arrival/window/RECIPE, and compare with the committed routes
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; A=$V/arrival; W=$A/window
declare -A committed=([v6]=colour-v6 [v13]=colour-v13 [wide-v6]=wide-v6 [rgb-v6]=rgb-v6 [expert]=arrival/expert-colour)
for r in v6 v13 wide-v6 rgb-v6 expert; do
  for s in 0 1 2; do
    R=runs/testroutes-$r-window-s$s; [ -f $R/navigation.md ] || continue
    mkdir -p $W/$r; cp $R/routes.jsonl $W/$r/routes-s$s.jsonl; cp $R/navigation.md $W/$r/navigation-s$s.md
  done
done
{ echo "# test routes, rooms 0-23 (the same 288 pairs; the expert 96, seed 0's colour-hash maps): arrival only within 0.5 m past the goal (ARRIVE_PAST_M, chosen on v6's validation routes, val-routes.txt) against the committed routes (the rule before)"; echo
  echo "## arrival.py: the window, then the committed routes"
  python $A/arrival.py $(for r in v6 v13 wide-v6 rgb-v6 expert; do [ -d $W/$r ] && echo $W/$r; done) 2>/dev/null | grep '^|' 
  python $A/arrival.py colour-v6 colour-v13 wide-v6 rgb-v6 arrival/expert-colour 2>/dev/null | grep '^| [a-z]' | grep -v '^| recipe'; echo
  for r in v6 v13 wide-v6 rgb-v6 expert; do
    [ -d $W/$r ] || continue
    c=${committed[$r]}; [ $r = expert ] && old=$V/$c/routes24 || old=$V/$c/routes24
    echo "## $r: the window against the committed routes (colour-v13/fresh.py, paired)"
    python $V/colour-v13/fresh.py window=$W/$r before=$old | tail -5; echo
  done
  echo "## the window: v13 against v6, and raw RGB against v6 (paired)"
  python $V/colour-v13/fresh.py v13=$W/v13 v6=$W/v6 | tail -1
  python $V/colour-v13/fresh.py rgb=$W/rgb-v6 v6=$W/v6 | tail -1
  python $V/colour-v13/fresh.py B=$W/wide-v6 v6=$W/v6 | tail -1
} > $A/test-window.txt 2>&1
cat $A/test-window.txt
