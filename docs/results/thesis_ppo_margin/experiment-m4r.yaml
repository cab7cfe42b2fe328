name: thesis-ppo-margin
steps: 150000
seeds:
- 3
- 4
parallel: 2
n_starts: 8
eval_max_steps: 1500
suite: quick
eval_checkpoints:
- 75777
cpus_per_run: 0.0
train:
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 25259
  ppo:
    action: symmetric
    log_std_init: -1.0
    learning_rate: 0.0001
    target_kl: 0.05
    normalize_reward: true
  env:
    max_cte_m: 0.15
runs:
- name: hvline-4regions
  hash: null
  steps: 0
  train: {}
followup: null
