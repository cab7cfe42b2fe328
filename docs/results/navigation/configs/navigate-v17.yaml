# Issue 20: colour v16 (features: cells) fits the rooms it trained in far better than it
# carries to others (slope on the expert's steering 0.968 in training rooms, 0.771 in
# validation rooms). v17 is v16 with one change, 128 training rooms instead of 32 (the same
# 81,920 steps). Chosen and reported by docs/results/navigation/cells/PLAN.md (its amendment),
# written before any v17 run.
#   privnav train --config configs/navigate-v17.yaml --hash HASH --seed N --out runs/nav/NAME-v17-sN
task: network
command_head: branched
algo: dagger
total_steps: 81920
rooms: 128
n_envs: 2
vec_env: dummy
torch_threads: 1
features: cells
checkpoint_every: 8192
env:
  junction_starts: 0.5
  max_steps: 300
  announce_m: 0.5
dagger:
  steps_per_round: 2048
  command_weight: 4.0
  counterfactual: true
  mirror: true
