#!/bin/bash
# evalfresh.sh PART (docs/results/navigation/fresh-test/PLAN.md): test rooms 2000048-95, 8 a job.
# rK: stop 49's recipe (side passes, w = 0.6) -> runs/nav2-fresh-sides0.6-K; bK: v18's recipe without
# the map levers (w = 0, centreline maps) -> runs/nav2-fresh-v18-K; sK: each seed alone by the recipe ->
# runs/nav2-fresh-seeds-K. K in 48 56 ... 88 (resumes).
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate && export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=$1; R="runs/nav/colour-v18-s0 runs/nav/colour-v18-s1 runs/nav/colour-v18-s2"
E=--ensemble; K=${P:1}; A="--train-rooms 0 --test-rooms 8 --test-skip $K"
LEVERS="--map-steer 0.6 --map-side-m 0.1 --maps runs/nav-maps-sides"  # stop 49's map levers
case $P in
  r*) O=runs/nav2-fresh-sides0.6-$K; L=$LEVERS;;
  b*) O=runs/nav2-fresh-v18-$K; L="";;
  s*) O=runs/nav2-fresh-seeds-$K; L=$LEVERS; E="";;
  *) echo "PART: rK|bK|sK, got $P"; exit 2;;
esac
python benchmarks/navigation.py $R $E --symmetric --steer-gain 1.15 $L $A --out $O > $O.log 2>&1
