# Issue 20: colour v18 loses the lane at the tightest arcs (radius 0.8-1.05 m: 10 of its 14
# validation lane losses), where the route expert holds full lock and the policy steers 0.5-0.86
# at most; more starts there (v19) and a slower car did not help, a uniform gain of 1.15 a
# little. v20 is v18 with one change: minibatches draw a state with odds 1 + 3 |expert
# steering| (dagger.steer_weight: 3.0), full-lock states four times as often as straight ones.
# Chosen and reported by docs/results/navigation/v20/PLAN.md, written before any v20 run.
#   privnav train --config configs/navigate-v20.yaml --hash HASH --seed N --out runs/nav/NAME-v20-sN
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
  steer_weight: 3.0
  counterfactual: true
  mirror: true
