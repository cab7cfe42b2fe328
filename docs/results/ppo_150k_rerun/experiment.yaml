name: ppo-150k
steps: 150000
seeds:
- 0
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
  checkpoint_every: 25000
runs:
- name: sym-std-1
  hash: hline
  steps: 0
  train:
    ppo:
      action: symmetric
      log_std_init: -1.0
followup: null
