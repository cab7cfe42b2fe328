name: levers
steps: 40960
seeds:
- 0
- 1
parallel: 2
n_starts: 4
eval_max_steps: 1500
suite: validation
cpus_per_run: 0.0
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
  dagger:
    steps_per_round: 2048
    epochs: 10
    batch_size: 256
    probe_steps: 512
    probe_rooms: 4
runs:
- name: base
  hash: hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40
  steps: 0
  train: {}
- name: rooms-256
  hash: hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40
  steps: 0
  train:
    rooms: 256
- name: stack-3
  hash: hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40
  steps: 0
  train:
    env:
      frame_stack: 3
- name: hist-cnn
  hash: hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40
  steps: 0
  train:
    features: hist
- name: wide-rooms
  hash: hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40
  steps: 0
  train:
    room_distribution:
      floor_rgb:
      - 30
      - 240
      ambient:
      - 0.3
      - 1.0
      diffuse:
      - 0.05
      - 0.6
      sun:
      - 0.0
      - 0.5
followup: null
