# `make demo`'s thesis run: a short horizontal-line-hash training on the default room (SB3's PPO
# defaults), its validation from 8 starts and the report. 2.4 min at 300-340 steps/s on the 2
# cores' fast days, 8-10 min on their slow ones; fewer steps lap fewer starts (docs/benchmarks.md).
# Results: runs/demo/report.md.
name: thesis
steps: 40000
seeds: [0]
parallel: 1
n_starts: 8
eval_max_steps: 1500
train:
  n_envs: 2
  vec_env: dummy
  torch_threads: 2
  features: nature
  checkpoint_every: 10000
runs:
  - {name: hline, hash: "hline:segment=16,bin=4"}
