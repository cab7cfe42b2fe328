# Issue 20, after v8 and v9 (docs/navigation.md): in validation rooms both take the told branch
# on about half the branches reached, and the misses lean to one side: told `right`, they take
# it on 6 of 42 (left 17/23, straight 32/39; 2 recipes x 2 seeds), while in the rooms they
# trained in they take right on 29 of 42 (in the test rooms it is `left` that fails, 2 of 12).
# v10 is the colour v4 recipe (81,920 steps, 32 rooms) with one change: every DAgger row is
# also learned mirrored left to right (`dagger.mirror`: the hash's cells swapped column for
# column, the steering negated, left and right swapped), so each junction is learned on both
# sides, as a left and as a right.
#   privnav train --config configs/navigate-v10.yaml --hash HASH --seed N --out runs/nav/NAME-v10-sN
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
  mirror: true
