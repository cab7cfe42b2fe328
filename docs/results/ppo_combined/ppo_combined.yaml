# Issue 19's PPO ablation, second part: the levers that each fixed one thing in
# configs/ppo_levers.yaml, combined (chosen on that table, measured in the training room as it
# is): the symmetric action (no standstill), log_std_init -1 (sampled laps near deterministic)
# and the linear schedule (no checkpoint falling back). "combined-fast" adds the cheaper update
# (batch 256 x 4 epochs: 32 minibatch steps per rollout instead of 320), the throughput lever
# benchmarks/train.py measured. Same room, hash, budget and seeds as ppo_levers.
# Results: docs/results/ppo_combined/.
name: ppo-combined
steps: 75000
seeds: [0, 1, 2]
parallel: 2
n_starts: 8
eval_max_steps: 1500
train:
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 10000
runs:
  - {name: combined, hash: hline, train: {ppo: {action: symmetric, log_std_init: -1.0, schedule: linear}}}
  - {name: combined-fast, hash: hline, train: {ppo: {action: symmetric, log_std_init: -1.0, schedule: linear, batch_size: 256, n_epochs: 4}}}
