name: ppo-steady-raw
steps: 75000
seeds:
- 0
- 1
- 2
parallel: 3
n_starts: 8
eval_max_steps: 1500
suite: null
cpus_per_run: 0.0
train:
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 25259
runs:
- name: raw-sym-std-1-lr-cte
  hash: none:height=64,width=64
  steps: 0
  train:
    ppo:
      action: symmetric
      log_std_init: -1.0
      learning_rate: 0.0001
    env:
      max_cte_m: 0.25
followup: null
