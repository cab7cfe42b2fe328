# Issue 20's command-conditioned policy, fourth version. Found by telling each branch at every
# decision junction of training rooms 0-9: the first policies took the told branch on 16 of 20
# (v1 seed 1) and 16 of 23 (branched seed 0) there, not only in unseen rooms; a run of 40,960
# steps passes a decision junction only ~60 times (one per ~450-step lap, in 2 of 3 rooms). So:
# half the random starts 1.5-5 m before a decision junction and 300-step episodes (many more
# branch choices per step), with navigate-branched.yaml's branched heads and 4x junction draws.
#   privnav train --config configs/navigate-v3.yaml --hash HASH --seed N --out runs/nav/NAME-v3-sN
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
  command_weight: 4.0
