# Issue 20's command-conditioned policy, sixth version: v4 (docs/results/navigation/configs/navigate-v4.yaml) with the
# loop's DAgger passes. Found by reading the configs after v4's mouth analysis (the lane is lost
# in the last metre before a junction, in training rooms as well as unseen ones): every loop
# DAgger recipe (configs/lane.yaml, generalise.yaml, design.yaml) trains 10 passes a round,
# chosen in docs/design.md after 4 passes made the student stall, while navigate*.yaml kept
# DaggerConfig's default of 4. One lever: dagger.epochs 10 (2.5x the gradient steps).
#   privnav train --config configs/navigate-v5.yaml --hash HASH --seed N --out runs/nav/NAME-v5-sN
task: network
command_head: branched
algo: dagger
total_steps: 81920
rooms: 32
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
  epochs: 10
  command_weight: 4.0
  counterfactual: true
