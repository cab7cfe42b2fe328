# Issue 20, after v8-v10 (docs/navigation.md): every recipe keeps to the loop. Told the loop's
# own continuation, the colour policies take it on 0.80 of branches reached in validation rooms;
# told the chord or the dock's spur that leaves it, on 0.24 (26/107; grey hash 0.62, raw frames
# 0.58). Random routes take each way at a junction half the time, so the rows where the student
# drives toward a branch off the loop (and errs there) are as few as those on the loop's
# continuation, which it already drives. v11 is v8 with one change: random routes leave the loop
# at 3 of 4 decision junctions (env.off_loop_share 0.75; chosen on nothing).
#   privnav train --config configs/navigate-v11.yaml --hash HASH --seed N --out runs/nav/NAME-v11-sN
task: network
command_head: branched
algo: dagger
total_steps: 163840
rooms: 32
n_envs: 2
vec_env: dummy
torch_threads: 1
features: cifar
checkpoint_every: 8192
env:
  junction_starts: 0.5
  max_steps: 300
  off_loop_share: 0.75
dagger:
  steps_per_round: 2048
  command_weight: 4.0
  counterfactual: true
