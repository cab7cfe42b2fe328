# `make demo`'s thesis run: a short horizontal-line-hash training on the default room (PPO with
# the symmetric throttle and target_kl 0.02, SB3's other defaults: 8 of 8 laps on each of three
# seeds at 40,960 steps, where SB3's defaults lapped 3, 6 and 1), its validation from 8 starts
# and the report. About 2.5 min at 300 steps/s on the 2 cores' fast days, 7-10 min on their slow
# ones (docs/benchmarks.md). Results: runs/demo/report.md.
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
  ppo: {action: symmetric, target_kl: 0.02}
runs:
  - {name: hline, hash: "hline:segment=16,bin=4"}
