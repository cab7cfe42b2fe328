# Issue 20: colour v17 (features: cells, 128 rooms) steers in validation rooms as in its
# training rooms (slope 1.002 against 1.031), and its DAgger loss (0.012-0.013) is about v16's
# with a quarter of the rooms: the network is not full. v18 is v17 with one change, 256
# training rooms instead of 128 (the same 81,920 steps). Chosen and reported by
# docs/results/navigation/v18/PLAN.md, written before any v18 run.
#   privnav train --config configs/navigate-v18.yaml --hash HASH --seed N --out runs/nav/NAME-v18-sN
task: network
command_head: branched
algo: dagger
total_steps: 81920
rooms: 256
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
