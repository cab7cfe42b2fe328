# Issue 19's RL fine-tuning from DAgger: PPO (thesis settings) started from each lane DAgger run
# (configs/lane.yaml, runs/lane/*-s{seed}: 32 training rooms, 40,960 steps, CIFAR CNN), in the
# same 32 training rooms, for 16,384 more env steps; with and without a value warm-up (4,096 of
# those steps drive the DAgger policy unchanged and fit only its value head). Measured on the
# `validation` suite (16 validation rooms x 2 starts, never selected on); DAgger alone is the
# same suite on the lane runs' own models. 3 seeds; raw frames: configs/finetune-raw.yaml.
# Results: docs/results/finetune/.
name: finetune
steps: 16384
seeds: [0, 1, 2]
parallel: 2
n_starts: 2
eval_max_steps: 1500
suite: validation
train:
  algo: ppo
  rooms: 32
  n_envs: 2
  vec_env: dummy
  torch_threads: 1
  features: cifar
  checkpoint_every: 4096
runs:
  - {name: useful-ppo, hash: "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40", train: {init_from: "runs/lane/lane-useful-s{seed}"}}
  - {name: useful-warm, hash: "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40", train: {init_from: "runs/lane/lane-useful-s{seed}", ppo: {value_warmup_steps: 4096}}}
