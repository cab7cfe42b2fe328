# The navigation recipe: the command-conditioned driver that reaches named places through taped
# junctions in rooms it never saw (docs/navigation.md). DAgger on the colour grid hash, one
# small network shared by the 21 cells (`features: cells`), 256 training rooms of road networks
# (privnav/RandomNetworks-v0), the env choosing a random way at every junction and announcing it.
# Three seeds of it, driven as one (`privnav driver`), are the shipped driver under models/.
#   privnav train --config configs/navigate.yaml --seed N --out runs/nav/colour-sN
hash: hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40,colour=1
task: network
command_head: branched
algo: dagger
total_steps: 81920
rooms: 256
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
