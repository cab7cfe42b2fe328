# Issue 20, after v8 (docs/navigation.md): with the colour hash and 163,840 steps the lane holds
# into junctions (test rooms: lost before the branch in 7/40 approaches) but the told branch is
# taken on 0.56 of branches reached in validation rooms, while in the rooms it trained in seed 0
# took 5 of 5 decision junctions as told (3,000 steps of the student driving, random routes).
# Every navigation recipe so far trained in the same 32 rooms; v9 is v8 with one change: four
# times as many training rooms (128), the same steps, so each room is seen a quarter as often.
#   privnav train --config configs/navigate-v9.yaml --hash HASH --seed N --out runs/nav/NAME-v9-sN
task: network
command_head: branched
algo: dagger
total_steps: 163840
rooms: 128
n_envs: 2
vec_env: dummy
torch_threads: 1
features: cifar
checkpoint_every: 8192
env:
  junction_starts: 0.5
  max_steps: 300
dagger:
  steps_per_round: 2048
  command_weight: 4.0
  counterfactual: true
