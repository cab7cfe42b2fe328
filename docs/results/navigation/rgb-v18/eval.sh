#!/bin/bash
# evalrgb18.sh K (docs/results/navigation/rgb-v18/PLAN.md): raw-frame v18 by stop 49's recipe on test
# rooms K..K+7 (K in 0 8 ... 88; 0-16 the plan, 24-88 its amendment) -> runs/nav2-test-rgb18-sides0.6-K (resumes).
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate && export MUJOCO_GL=egl OMP_NUM_THREADS=1
K=$1; R="runs/nav/rgb-v18-s0 runs/nav/rgb-v18-s1 runs/nav/rgb-v18-s2"; O=runs/nav2-test-rgb18-sides0.6-$K
python benchmarks/navigation.py $R --ensemble --symmetric --steer-gain 1.15 --map-steer 0.6 --map-side-m 0.1 --maps runs/nav-maps-sides --train-rooms 0 --test-rooms 8 --test-skip $K --out $O > $O.log 2>&1
