# Issue 20's command-conditioned policy, seventh version: v4 (docs/results/navigation/configs/navigate-v4.yaml) with the
# command given 0.5 m before a junction instead of 1.5 m. Found by where v4 loses the lane
# (docs/results/navigation/v4/side.txt): in 44 of 55 trials that lost it before the branch was
# known, the car left the lane on the side of the branch it was told (told left at a junction,
# out to the left; told right at the same one, out to the right), most of them 0.5-1.2 m before
# the junction, where the route expert's labels for the two branches are still the same (they
# part 0.3 m before it, its lookahead). A command held for 1.2 m of identical labels is one the
# policy can act on early in a room it does not know; given at 0.5 m, every frame with a turn
# command is one where the command changes the label. One lever: env.announce_m 0.5.
#   privnav train --config configs/navigate-v6.yaml --hash HASH --seed N --out runs/nav/NAME-v6-sN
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
