name: agc
steps: 75000
seeds:
- 0
parallel: 2
n_starts: 8
eval_max_steps: 1500
suite: heldout
cpus_per_run: 0.0
train:
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 10000
runs:
- name: hline-agc
  hash: hline:agc=1
  steps: 0
  train: {}
followup: null
