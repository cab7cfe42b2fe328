# Issue 20's command-conditioned policy, third version (chosen after configs/navigate-v2.yaml's
# junction trials: seed 0 took the told branch on 2 of 6 "left" and 2 of 4 "right" junctions in
# test rooms, near chance): Codevilla et al.'s branched form (a head per command on the hash's
# features, the command choosing the output) instead of the command as an input; otherwise as
# navigate-v2.yaml (81,920 steps, junction states drawn 4x as often).
#   privnav train --config configs/navigate-branched.yaml --hash HASH --seed N --out runs/nav/NAME-br-sN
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
dagger:
  steps_per_round: 2048
  command_weight: 4.0
