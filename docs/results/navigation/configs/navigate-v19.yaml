# Issue 20: colour v18's failed routes in training and validation rooms are mostly the chord's
# last arc, where it turns (80-120 deg, radius 0.8 m) onto the loop: the route expert steers at
# full lock there for ~1 s and the policy turns late (traced frame by frame, train rooms 3 and 4,
# validation room 1000015). Training starts rarely reach it (junction_starts puts half of them
# before a decision; the chord's end is 4-6 m on). v19 is v18 with one change: a quarter of the
# starts 1.5-4 m before a merge (merge_starts: 0.25), the chord's end among them. Chosen and
# reported by docs/results/navigation/v19/PLAN.md, written before any v19 run.
#   privnav train --config configs/navigate-v19.yaml --hash HASH --seed N --out runs/nav/NAME-v19-sN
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
  merge_starts: 0.25
  max_steps: 300
  announce_m: 0.5
dagger:
  steps_per_round: 2048
  command_weight: 4.0
  counterfactual: true
  mirror: true
