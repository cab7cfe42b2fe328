# Issue 20's command-conditioned policy, second version (chosen after configs/navigate.yaml's
# first three seeds failed in their own training rooms: lane departures, and junction commands
# the policy did not obey): twice the steps (81,920) and the states under a junction command
# drawn 4x as often in DAgger's minibatches. Otherwise as configs/navigate.yaml:
#   privnav train --config configs/navigate-v2.yaml --hash HASH --seed N --out runs/nav/NAME-v2-sN
task: network
algo: dagger
total_steps: 81920
rooms: 32
n_envs: 2
vec_env: dummy
torch_threads: 1
features: cifar
checkpoint_every: 8192
dagger:
  steps_per_round: 2048
  command_weight: 4.0
