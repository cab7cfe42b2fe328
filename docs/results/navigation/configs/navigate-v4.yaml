# Issue 20's command-conditioned policy, fifth version: v3 (docs/results/navigation/configs/navigate-v3.yaml) with
# counterfactual commands. Found by the told-branch trials of v1-v3: across rooms the policies
# take the loop's branch whatever they are told (v3 in test rooms: left 3/10, right 5/5,
# straight 12/14), while in one room they learn the commands (36/36). A state near a junction
# is labelled only for the branch the env's route chose, so across rooms the policy can fit the
# labels from the frame alone (which branch a room's route happens to take) and the command
# explains little. Here every such state is also stored under each other command, labelled with
# the expert's action for that branch (dagger.counterfactual): the same hash, two commands, two
# labels, so only the command can tell them apart.
#   privnav train --config configs/navigate-v4.yaml --hash HASH --seed N --out runs/nav/NAME-v4-sN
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
