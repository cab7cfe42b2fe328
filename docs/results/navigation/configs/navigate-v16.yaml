# Issue 20, after the ensemble and the steering gain (docs/navigation.md, 2026-12-21 07:04): in rooms it
# never saw, the colour hash's policy steers about a third too little into a curve (slope 0.70
# on the expert's steering in validation rooms, 0.88 in training rooms), and raw RGB frames by
# the same recipe do not (1.08). One difference is the network, not the hash: a CNN on a frame
# shares its weights across pixels, and `cifar` on a grid hash fuses all 21 cells' channels in
# its first layer, so each cell's reading of the tape is learned on its own. v16 is v15 with one
# change, `features: cells` (privnav.policies.CellGridCNN): one network shared by every cell,
# then convolutions across the 3 x 7 grid. The hash, the data and the steps are v15's.
# Chosen and reported by docs/results/navigation/cells/PLAN.md, written before any run.
#   privnav train --config configs/navigate-v16.yaml --hash HASH --seed N --out runs/nav/NAME-v16-sN
task: network
command_head: branched
algo: dagger
total_steps: 81920
rooms: 32
n_envs: 2
vec_env: dummy
torch_threads: 1
features: cells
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
