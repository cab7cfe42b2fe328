# The thesis comparison (§5.5) with privnav's PPO trainer, on 3 seeds: raw frames and the six
# thesis hashes (k=16, bin 4), each trained for 151,552 steps; the 75,777-step checkpoint
# stands for the thesis's 75k run (eval_75777.json) and the final model for its 150k
# follow-up (§5.5.3; eval.json). Every run is driven from 8 starts in the room it trained in
# (thesis criterion: every start laps, max |cte| <= 0.2 m, no collision) and through the
# `quick` suite.
# The trainer is docs/results/thesis_ppo_margin/thesis_ppo_margin.yaml's: a symmetric throttle, log_std_init -1,
# lr 1e-4, target_kl 0.05, scaled rewards, and a 0.15 m training lane (the criterion stays
# 0.2 m). Results and how they were chosen: docs/results/thesis_ppo_margin/, docs/training.md.
# The table of checkpoints over seeds:
#   python tools/rl_table.py runs/thesis-grid --at 75777
# privnav 0.1's one-seed comparison (SB3 defaults): docs/results/thesis/thesis_0.1.yaml.
name: thesis-grid
steps: 150000
seeds: [3, 4, 5]
parallel: 3
n_starts: 8
eval_max_steps: 1500
eval_checkpoints: [75777]
suite: quick
train:
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 25259
  ppo: {action: symmetric, log_std_init: -1.0, learning_rate: 1.0e-4, target_kl: 0.05,
        normalize_reward: true}
  env: {max_cte_m: 0.15}
runs:
  # No hash given: each name takes its spec from privnav.hashes.THESIS_HASHES, the one list of
  # them (the raw baseline area-resized to 64x64, the size of the hashes).
  - {name: raw}
  - {name: patch}
  - {name: hline}
  - {name: vline}
  - {name: hvline}
  - {name: hvline-2regions}
  - {name: hvline-4regions}
