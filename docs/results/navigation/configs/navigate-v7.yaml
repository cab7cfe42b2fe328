# Issue 20, after the colour hash's validation trials (docs/navigation.md, "A colour camera"):
# v4 (docs/results/navigation/configs/navigate-v4.yaml) on the colour hash held the faint-tape lanes (14/40 approaches
# lost against grey's 55/60) but took the told branch at chance (23/48 reached), and lost more
# approaches than grey where grey could see the tape (26/48 against 21/72). The 32 training rooms
# draw the tape from four edge and three centre colours, so with colour a tape's hue can name
# the room (and the branch its route took there). v7 is v4 with one change: the training rooms'
# tape is of any hue (room_distribution.tape_colours: any; saturation 0-0.9, value 0.7-1.0, each
# room's other draws unchanged). Validation and test rooms keep the palettes, as before.
#   privnav train --config configs/navigate-v7.yaml --hash HASH --seed N --out runs/nav/NAME-v7-sN
task: network
command_head: branched
algo: dagger
total_steps: 81920
rooms: 32
room_distribution:
  tape_colours: any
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
