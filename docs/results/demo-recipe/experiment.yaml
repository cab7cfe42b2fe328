# Candidates for make demo's thesis run (configs/demo.yaml), three seeds each, laps of 8 starts at
# each checkpoint: the PPO levers that lapped every start on all three seeds at 75,776 steps
# (docs/results/ppo_levers/: the symmetric throttle with target_kl 0.02, whose early-stopped
# updates ran 1.7x the steps/s), at the demo's length. Results: docs/benchmarks.md (it lapped
# 8/8 on all three seeds here, but 0/8 as make demo runs it, on two threads: not adopted).
name: demo-recipe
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
  - {name: sym-kl, hash: "hline:segment=16,bin=4", train: {ppo: {action: symmetric, target_kl: 0.02}}}
  - {name: sym-kl-std, hash: "hline:segment=16,bin=4", train: {ppo: {action: symmetric, target_kl: 0.02, log_std_init: -1.0}}}
