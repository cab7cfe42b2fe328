name: ppo-combined
steps: 75000
seeds:
- 0
- 1
- 2
parallel: 2
n_starts: 8
eval_max_steps: 1500
suite: null
cpus_per_run: 0.0
train:
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 10000
runs:
- name: combined
  hash: hline
  steps: 0
  train:
    ppo:
      action: symmetric
      log_std_init: -1.0
      schedule: linear
- name: combined-fast
  hash: hline
  steps: 0
  train:
    ppo:
      action: symmetric
      log_std_init: -1.0
      schedule: linear
      batch_size: 256
      n_epochs: 4
followup: null
