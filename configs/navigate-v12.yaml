# Issue 20, after v11 (docs/navigation.md): random routes leaving the loop at 3 of 4 junctions
# took every told branch in the rooms it trained in (67/67; v8 62/69) and fewer in rooms it never
# saw (validation 25/36 reached, the branch off the loop 3/14), losing the lane more there. The
# policies fit their 32 rooms and carry little of it to others. v12 is colour v4
# (configs/navigate-v4.yaml, 81,920 steps) with one change against that fit: half the gradient
# passes a round (dagger.epochs 2, not 4; v5's 10 did worse than 4 on the grey hash).
#   privnav train --config configs/navigate-v12.yaml --hash HASH --seed N --out runs/nav/NAME-v12-sN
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
  counterfactual: true
  epochs: 2.0
