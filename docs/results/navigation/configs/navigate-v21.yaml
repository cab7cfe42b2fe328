# Issue 20: colour v18 loses the lane at the tightest arcs (radius 0.8-1.05 m), where it turns
# late and short of full lock; one hash shows where the lane is, not how fast it is moving across
# the view. v21 is v18 with one change: the policy sees the last two hashes (env.frame_stack: 2;
# the navigator still localises the newest). Chosen and reported by
# docs/results/navigation/v21/PLAN.md, written before any v21 run.
#   privnav train --config configs/navigate-v21.yaml --hash HASH --seed N --out runs/nav/NAME-v21-sN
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
  frame_stack: 2
dagger:
  steps_per_round: 2048
  command_weight: 4.0
  counterfactual: true
  mirror: true
