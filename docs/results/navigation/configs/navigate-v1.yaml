# Issue 20's command-conditioned policy: DAgger in 32 training rooms of road networks (each a
# chord, a dock spur or a figure-of-eight; privnav/RandomNetworks-v0), the env choosing a random
# way at every junction and announcing it (follow / left / right / straight); 40,960 steps as the
# lane runs (configs/lane.yaml). The hash is given on the command line: the lane's "useful" hash
# (issue 18, chosen there on validation rooms) and the raw 64x64 baseline, 3 seeds each:
#   privnav train --config configs/navigate.yaml --hash HASH --seed N --out runs/nav/NAME-sN
# Evaluated by benchmarks/navigation.py (routes between places, train and test rooms).
task: network
algo: dagger
total_steps: 40960
rooms: 32
n_envs: 2
vec_env: dummy
torch_threads: 1
features: cifar
checkpoint_every: 8192
dagger:
  steps_per_round: 2048
