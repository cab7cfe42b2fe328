name: finetune
steps: 16384
seeds:
- 0
- 1
- 2
parallel: 2
n_starts: 2
eval_max_steps: 1500
suite: validation
cpus_per_run: 0.0
train:
  algo: ppo
  rooms: 32
  n_envs: 2
  vec_env: dummy
  torch_threads: 1
  features: cifar
  checkpoint_every: 4096
runs:
- name: useful-ppo
  hash: hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40
  steps: 0
  train:
    init_from: runs/lane/lane-useful-s{seed}
- name: useful-warm
  hash: hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40
  steps: 0
  train:
    init_from: runs/lane/lane-useful-s{seed}
    ppo:
      value_warmup_steps: 4096
followup: null
