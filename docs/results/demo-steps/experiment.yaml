# make demo's thesis run (configs/demo.yaml) at its checkpoints, three seeds: docs/benchmarks.md
name: demo-steps
steps: 40000
seeds: [0, 1, 2]
parallel: 2
n_starts: 8
eval_max_steps: 1500
eval_checkpoints: [16000, 24000, 32000]
train:
  n_envs: 2
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 8000
runs:
  - {name: hline, hash: "hline:segment=16,bin=4"}
