# Issue 19's PPO ablation: the thesis PPO (hline, default room, 75,000 steps, SB3 defaults),
# then the symmetric action (its throttle starts at half, not at a standstill), then each lever
# the diagnosis pointed at, one at a time on top of the symmetric action; 3 seeds each. Every
# final model is validated in its training room from 8 starts (the thesis criterion) and every
# checkpoint through tools/ppo_diagnosis.py (deterministic and sampled laps, std, throttle,
# KL). Chosen on nothing; results: docs/results/ppo_levers/.
name: ppo-levers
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
  - {name: thesis, hash: hline}
  - {name: symmetric, hash: hline, train: {ppo: {action: symmetric}}}
  - {name: sym-std-1, hash: hline, train: {ppo: {action: symmetric, log_std_init: -1.0}}}
  - {name: sym-kl, hash: hline, train: {ppo: {action: symmetric, target_kl: 0.02}}}
  - {name: sym-linear, hash: hline, train: {ppo: {action: symmetric, schedule: linear}}}
  - {name: sym-gsde, hash: hline, train: {ppo: {action: symmetric, use_sde: true}}}
  - {name: sym-normrew, hash: hline, train: {ppo: {action: symmetric, normalize_reward: true}}}
