name: lane
steps: 40960
seeds:
- 0
- 1
- 2
parallel: 2
n_starts: 8
eval_max_steps: 1500
suite: heldout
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
- name: lane-useful
  hash: hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40
  steps: 0
  train: {}
- name: lane-private
  hash: hvline:segment=4,bin=8,grid_rows=2,grid_cols=7,band_top_pct=50
  steps: 0
  train: {}
- name: raw
  hash: none:height=64,width=64
  steps: 0
  train: {}
followup: null
