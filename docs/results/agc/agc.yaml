# Does an automatic gain control ahead of the hash (agc=1) let a policy drive through light
# changes? The remeasure recipe (training room only), hline with and without AGC, 1 seed here;
# each run then through the held-out suite (dim and bright are two of its conditions).
name: agc
steps: 75000
seeds: [0]
parallel: 2
n_starts: 8
eval_max_steps: 1500
suite: heldout
train:
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 10000
runs:
  - {name: hline-agc, hash: "hline:agc=1"}
