# `make demo`'s thesis run: the start of the thesis's smallest experiment, a horizontal-line-hash
# PPO training in the default room (SB3's PPO defaults), its validation from 8 starts and the
# report. 8,192 steps take 1.5-2.5 min on the 2 cores, beside the demo's drives, so that the demo
# stays within 5 min; at this length PPO drives a tenth of the loop, not a lap. SB3's defaults
# lapped every start at a checkpoint between 24,000 and 32,000 steps on two of three seeds, and at
# none up to 40,960 on the third (docs/benchmarks.md); configs/thesis.yaml trains the thesis's
# runs to the lap. Results: runs/demo/report.md.
name: thesis
steps: 8192
seeds: [0]
parallel: 1
n_starts: 8
# 60 s of driving from each start: the slowest recorded lap of the default room took 35 s
eval_max_steps: 900
train:
  n_envs: 2
  vec_env: dummy
  torch_threads: 2
  features: nature
  checkpoint_every: 4096
runs:
  - {name: hline, hash: "hline:segment=16,bin=4"}
