#!/bin/bash
# Train raw-frame v18 seeds (docs/results/navigation/rgb-v18/PLAN.md), three at a time; resumes if re-run.
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate && export MUJOCO_GL=egl
for s in ${@:-0 1 2}; do
  privnav train --config configs/navigate-v18.yaml --hash none:height=64,width=64,colour=1 --set features=cifar --seed $s --out runs/nav/rgb-v18-s$s $([ -d runs/nav/rgb-v18-s$s ] && echo --resume) > runs/nav/rgb-v18-s$s.log 2>&1 &
done
wait
