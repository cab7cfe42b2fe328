# Today's recipe (the thesis experiment's settings, training room only), 3 seeds per input, each
# run then put through the held-out evaluation suite. Results: docs/results/remeasure/.
name: remeasure
steps: 75000
seeds: [0, 1, 2]
parallel: 1          # one run at a time: the suite of one run can share the other core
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
  - {name: raw}
  - {name: hline}
  - {name: hvline-4regions}
