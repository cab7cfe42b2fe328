name: sac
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
  algo: sac
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 10000
runs:
- name: sac
  hash: hline
  steps: 0
  train: {}
followup: null
