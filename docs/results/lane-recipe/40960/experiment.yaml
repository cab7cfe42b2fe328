name: lane-recipe
steps: 40960
seeds:
- 0
- 1
- 2
parallel: 2
n_starts: 8
eval_max_steps: 1500
suite: heldout
eval_checkpoints: []
cpus_per_run: 0.0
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
  env:
    max_steps: 300
  dagger:
    steps_per_round: 2048
    mirror: true
runs:
- name: colour
  hash: hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40,colour=1
  steps: 0
  train:
    features: cells
- name: raw
  hash: none:height=64,width=64
  steps: 0
  train:
    features: cifar
followup: null
