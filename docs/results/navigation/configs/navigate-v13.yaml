# Issue 20, after colour v6 (docs/navigation.md): on the colour hash at 81,920 steps, the command
# given 0.5 m before a junction (env.announce_m 0.5) took the told branch on 42/61 reached in
# validation rooms (colour v4, the command at 1.5 m: 23/48) and lost the lane before it on 27/88
# approaches (v4 40/88), 18/30 of the branches off the loop told (v4 8/26), while its test
# routes stayed where v8's are (14/64, v8 18/64). v8 is the colour recipe (v4 with twice the
# steps). v13 is v8 with one change, v6's: env.announce_m 0.5 (chosen on the validation rooms'
# junction trials above; the 12th name, v12, was a stopped run).
#   privnav train --config configs/navigate-v13.yaml --hash HASH --seed N --out runs/nav/NAME-v13-sN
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
  announce_m: 0.5
dagger:
  steps_per_round: 2048
  command_weight: 4.0
  counterfactual: true
