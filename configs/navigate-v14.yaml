# Issue 20, after the masking ablation (docs/navigation.md): with the other way's tape left off,
# colour v13 takes the told way on 99/107 of the branches it reaches in rooms it never saw
# (taped: 88/131), so where both ways are taped the choice, not the tape the car follows, is
# what fails; the dock's spur is taken on 12/44 of those reached. v14 is colour v6 (81,920
# steps) with one change: env.untaped_share 0.25, a quarter of the junction starts at a
# junction between the loop and a way off it (the chord, the dock's spur) driven with the loop's
# continuation untaped and the route off the loop, so that the branch's own tape is what leads
# off it. The share was set before any run, not tuned.
#   privnav train --config configs/navigate-v14.yaml --hash HASH --seed N --out runs/nav/NAME-v14-sN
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
  untaped_share: 0.25
dagger:
  steps_per_round: 2048
  command_weight: 4.0
  counterfactual: true
