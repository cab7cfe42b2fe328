name: design
trials: 40
parallel: 2
seed: 0
train:
  algo: dagger
  total_steps: 16384
  rooms: 32
  val_rooms: 4
  val_every: 8192
  val_starts: 2
  n_envs: 2
  vec_env: dummy
  features: cifar
  checkpoint_every: 100000
  dagger:
    steps_per_round: 2048
    epochs: 10
    batch_size: 256
    probe_steps: 512
    probe_rooms: 4
space:
  kinds:
  - hline
  - vline
  - hvline
  - patch
  - random-lines
  grid_rows:
  - 1
  - 3
  grid_cols:
  - 1
  - 8
  band_top_pct:
  - 0
  - 25
  - 40
  - 50
  - 60
  segments:
  - 4
  - 8
  - 16
  bins:
  - 4
  - 8
  - 16
  agc:
  - 0
  - 1
  lines_per_cell: 64
privacy:
  rooms:
  - 12
  - 6
  - 1
  frames_per_room: 100
  seed: 7
  detector_epochs: 3
enqueue:
- hvline:segment=8,bin=8,grid_rows=2,grid_cols=6,band_top_pct=50,agc=1
references:
- none:height=64,width=64
- none:height=16,width=16
- hline:segment=16,bin=4
- hvline:segment=16,bin=4,regions=4
