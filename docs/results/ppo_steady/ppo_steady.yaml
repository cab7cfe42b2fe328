# Issue 19: an update that does not jump, and a lane held within 0.2 m. The candidate trainer of
# docs/results/ppo_levers/ppo_levers.yaml (sym-std-1: the symmetric action, log_std_init -1) lapped at 75k but its
# updates grew (approx KL 0.02 -> 0.11) and its checkpoints swung 8/8 -> 0/8 -> 8/8 on the way to
# 150k (docs/results/ppo_150k_rerun), while every stable variant held the lane loosely (max |cte|
# 0.25-0.28 m against the 0.2 m criterion). Two variants on top of it, 3 seeds, 151,552 steps:
#   sym-std-1-lr: a third of the learning rate (1e-4), the update that should not jump;
#   sym-std-1-lr-cte: the same, and training episodes end at 0.25 m off the centreline instead
#                     of 0.4 m, so the reward stops paying for driving 0.2-0.4 m off the lane.
# checkpoint_every 25,259 puts a checkpoint at 75,777 steps, the first step after the 37th
# update: with a constant schedule it holds the final model of a 75,776-step run (checked:
# docs/results/ppo_steady/README.md). hline, the default room, measured there (the thesis's
# criterion, 8 starts); chosen on nothing. Results: docs/results/ppo_steady/.
name: ppo-steady
steps: 150000
seeds: [0, 1, 2]
parallel: 2
n_starts: 8
eval_max_steps: 1500
train:
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 25259
runs:
  - name: sym-std-1-lr
    hash: hline
    train: {ppo: {action: symmetric, log_std_init: -1.0, learning_rate: 1.0e-4}}
  - name: sym-std-1-lr-cte
    hash: hline
    train:
      ppo: {action: symmetric, log_std_init: -1.0, learning_rate: 1.0e-4}
      env: {max_cte_m: 0.25}
