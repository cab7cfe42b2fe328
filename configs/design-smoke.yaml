# A tiny design search that exercises the whole path (CI): 3 candidates, 1 reference.
name: design-smoke
trials: 3
parallel: 2
seed: 0
train:
  algo: dagger
  total_steps: 512
  rooms: 2
  val_rooms: 1
  val_every: 512
  val_starts: 1
  n_envs: 1
  vec_env: dummy
  features: hist
  checkpoint_every: 100000
  env: {scene: {camera: {height_px: 48, width_px: 64}}, max_steps: 200}
  dagger: {steps_per_round: 256, batch_size: 64, epochs: 2, probe_steps: 64, probe_rooms: 1}
space:
  kinds: [hline, hvline]
  grid_rows: [1, 2]
  grid_cols: [1, 3]
  band_top_pct: [0, 50]
  segments: [4, 8]
  bins: [16]
  agc: [0, 1]
privacy:
  rooms: [3, 2, 1]
  frames_per_room: 30
  detector_epochs: 1
enqueue:
  - "hvline:segment=4,bin=16,grid_rows=1,grid_cols=3,band_top_pct=50"
references:
  - "none:height=16,width=16"
