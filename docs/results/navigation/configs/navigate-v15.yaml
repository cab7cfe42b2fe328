# Issue 20, after the arrival window (docs/navigation.md, 2026-12-20 09:56): with the navigator no longer
# stopping cars early, what ends the colour hash's routes is the lane: on v6's 192 validation
# routes, 101 of the 135 failures are lane losses (56 away from any junction, 45 before one).
# One lever has measured evidence for the lane: dagger.mirror (colour v10, on v4's recipe)
# halved the lane lost mid-edge in validation rooms (7/84 against 13/84; test rooms 0/40) and
# left the commands where they were. v15 is colour v6 (81,920 steps, the command 0.5 m before a
# junction) with that one change: every DAgger row also learned mirrored left to right.
# Chosen and reported by docs/results/navigation/colour-v15/PLAN.md, written before any run.
#   privnav train --config configs/navigate-v15.yaml --hash HASH --seed N --out runs/nav/NAME-v15-sN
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
  announce_m: 0.5
dagger:
  steps_per_round: 2048
  command_weight: 4.0
  counterfactual: true
  mirror: true
