# Issue 18's levers, each ablated against the design's recipe on validation rooms only: the
# front's most useful hash (docs/results/design/front.md) trained as configs/lane.yaml trains it,
# changing one thing at a time, 2 seeds; every run then through the `validation` suite (16
# validation rooms x 2 starts that no run selects on). Test rooms are not driven. Longer runs
# are read from configs/lane.yaml's validations at 8k-41k steps instead (3 seeds x 3 inputs).
# Results: docs/results/levers/.
name: levers
steps: 40960
seeds: [0, 1]
parallel: 2
n_starts: 4
eval_max_steps: 1500
suite: validation
train:
  algo: dagger
  rooms: 32
  val_rooms: 4
  val_every: 8192
  val_starts: 2
  n_envs: 2
  vec_env: dummy
  torch_threads: 1
  features: cifar
  checkpoint_every: 10000
  dagger: {steps_per_round: 2048, epochs: 10, batch_size: 256, probe_steps: 512, probe_rooms: 4}
runs:
  - {name: base, hash: "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40"}
  # many more rooms: 256 instead of 32 (nearly a fresh room per episode)
  - {name: rooms-256, hash: "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40", train: {rooms: 256}}
  # a short history: the last 3 hashes (200 ms at 15 fps)
  - {name: stack-3, hash: "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40", train: {env: {frame_stack: 3}}}
  # a feature extractor meant for histograms (3x3 kernels, adaptive max-pool) instead of the CIFAR CNN
  - {name: hist-cnn, hash: "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40", train: {features: hist}}
  # wider training rooms: floors from near black to near white (the tape palettes stay), light 0.3-1.0 ambient
  - {name: wide-rooms, hash: "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40", train: {room_distribution: {floor_rgb: [30, 240], ambient: [0.3, 1.0], diffuse: [0.05, 0.6], sun: [0.0, 0.5]}}}
