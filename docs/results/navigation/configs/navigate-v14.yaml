# Issue 20, after the masking ablation (docs/navigation.md): with the other way's tape left off,
# colour v13 takes the told way on 124/135 of the branches it reaches in rooms it never saw
# (taped: 88/131), and the dock's spur on 28/31 (taped: 9/32), so where both ways are taped it
# is the choice that fails, not the driving. v14 is colour v6 (81,920 steps) with one change:
# env.untaped_share 0.25, a quarter of the junction starts at a junction between the loop and a
# way off it (the chord, the dock's spur) driven with the loop's continuation untaped and the
# route off the loop: more frames where the command off the loop is given and the branch's own
# tape is what leads there. (Set up on the first run of the ablation, which had untaped the
# dock's approach too and read as "the spur cannot be driven"; the share, 0.25, was set before
# any run, not tuned.)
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
