#!/bin/bash
# Collect rgb-v18/PLAN.md's routes (runs/nav2-test-rgb18-sides0.6-K, by eval.sh here, run as runs/evalrgb18.sh; trained by train.sh) into
# docs/results/navigation/rgb-v18/ and compare them, paired, with the colour hash's (../map-sides).
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; W=$V/rgb-v18; E=$V/ensemble; H=$V/map-sides/test-sides0.6
source $V/gather.sh  # gather OUT PREFIX PARTS...
gather $W/test-rgb18-sides0.6 runs/nav2-test-rgb18-sides0.6 0 8 16
gather $W/more-rgb18-sides0.6 runs/nav2-test-rgb18-sides0.6 24 32 40 48 56 64 72 80 88  # the amendment
F=$V/fresh-test/fresh-sides0.6
for s in 0 1 2; do [ -f runs/nav/rgb-v18-s$s/training.json ] && { mkdir -p $W/s$s; cp runs/nav/rgb-v18-s$s/{config.yaml,dagger.csv,training.json} $W/s$s/; }; done
{ echo "# raw RGB frames by stop 49's recipe (PLAN.md), test rooms 0-23, against the colour hash on the same routes"; echo
  echo "## routes, paired (raw frames minus the colour hash; the hash's routes outside rooms 0-23 are left out)"
  [ -d $W/test-rgb18-sides0.6 ] && python $E/paired.py --any $W/test-rgb18-sides0.6 $H
  echo; echo "## the amendment: test rooms 24-95 (288 routes), then all 384 test routes (rooms 0-95), paired"
  [ -d $W/more-rgb18-sides0.6 ] && python $E/paired.py --any $W/more-rgb18-sides0.6 $H+$F
  [ -d $W/more-rgb18-sides0.6 ] && python $E/paired.py --any $W/test-rgb18-sides0.6+$W/more-rgb18-sides0.6 $H+$F
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $W/test-rgb18-sides0.6 $W/more-rgb18-sides0.6
  echo; echo "## first failure reasons"
  for d in $W/test-rgb18-sides0.6 $W/more-rgb18-sides0.6; do [ -d $d ] && python $V/colour-v6/routefail.py $d/routes.jsonl; done
  echo; echo "## pooled: success with its 95 % CI clustered by room, time to goal"
  python $V/navigator2/summary.py $W/test-rgb18-sides0.6 $W/more-rgb18-sides0.6 2>/dev/null
  echo; echo "## pooled over all 384 test routes (rooms 0-95): raw frames, then the colour hash"
  T=$(mktemp -d); mkdir $T/rgb $T/hash
  cat $W/{test,more}-rgb18-sides0.6/routes.jsonl > $T/rgb/routes.jsonl; cat $H/routes.jsonl $F/routes.jsonl > $T/hash/routes.jsonl
  python $V/navigator2/summary.py $T/rgb $T/hash 2>/dev/null | grep '^| [rc]'; rm -r $T
} > $W/routes.txt 2>&1
cat $W/routes.txt
