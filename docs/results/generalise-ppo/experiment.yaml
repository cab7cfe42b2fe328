name: generalise-ppo
steps: 75000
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
  algo: ppo
  rooms: 32
  val_rooms: 4
  val_every: 15000
  val_starts: 2
  n_envs: 2
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 10000
runs:
- name: raw
  hash: null
  steps: 0
  train: {}
followup: null
