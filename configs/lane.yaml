# The lane recipe: follow the tape round a loop in rooms no training used, with no map. The
# navigation recipe (configs/navigate.yaml) applied to the loops (privnav/RandomRooms-v0): DAgger
# from the expert in 256 training rooms for 81,920 steps, the colour grid hash read cell by cell
# (`features: cells`), mirrored samples, 4 passes a round and 300-step training episodes. Raw
# 64x64 frames go beside it by the same recipe (their network is the CIFAR CNN: raw frames have
# no cells). 3 seeds, each the best checkpoint on 4 validation rooms x 2 starts, each driven
# through 16 other validation rooms (the `validation` suite: what the recipe was chosen on). The
# seeds then drive as one (`privnav driver`: their actions averaged, each with its mirror image),
# and the held-out suite measures that driver (20 test rooms x 4 starts; plain, mirrored, dim,
# bright, people); the test rooms are first driven by it. Results: docs/results/lane-recipe/.
#   privnav experiment configs/lane.yaml
#   privnav driver runs/lane-recipe/colour-s0 runs/lane-recipe/colour-s1 runs/lane-recipe/colour-s2 --out runs/lane-driver
#   privnav evaluate runs/lane-driver --suite heldout
name: lane-recipe
steps: 81920
seeds: [0, 1, 2]
parallel: 3
n_starts: 8
eval_max_steps: 1500
suite: validation
train:
  algo: dagger
  rooms: 256
  val_rooms: 4
  val_every: 8192
  val_starts: 2
  n_envs: 2
  vec_env: dummy
  torch_threads: 1
  checkpoint_every: 8192
  env: {max_steps: 300}
  dagger: {steps_per_round: 2048, mirror: true}
runs:
  - {name: colour, hash: "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40,colour=1", train: {features: cells}}
  - {name: raw, hash: "none:height=64,width=64", train: {features: cifar}}
