name: ppo-levers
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
- name: thesis
  hash: hline
  steps: 0
  train: {}
- name: symmetric
  hash: hline
  steps: 0
  train:
    ppo:
      action: symmetric
- name: sym-std-1
  hash: hline
  steps: 0
  train:
    ppo:
      action: symmetric
      log_std_init: -1.0
- name: sym-kl
  hash: hline
  steps: 0
  train:
    ppo:
      action: symmetric
      target_kl: 0.02
- name: sym-linear
  hash: hline
  steps: 0
  train:
    ppo:
      action: symmetric
      schedule: linear
- name: sym-gsde
  hash: hline
  steps: 0
  train:
    ppo:
      action: symmetric
      use_sde: true
- name: sym-normrew
  hash: hline
  steps: 0
  train:
    ppo:
      action: symmetric
      normalize_reward: true
followup: null
