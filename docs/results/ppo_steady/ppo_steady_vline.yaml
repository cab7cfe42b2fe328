# Issue 19: does docs/results/ppo_steady/ppo_steady.yaml's trainer that succeeded on 3/3 seeds of hline at 75k
# (sym-std-1-lr-cte: the symmetric action, log_std_init -1, lr 1e-4, training episodes end at
# 0.25 m) carry to another thesis config? vline (in the one-seed thesis table: 8/8 laps at
# 0.198 m, the loosest success), 75,776 steps, seeds 0, 1, 2, the default room, measured there
# (8 starts). Chosen on nothing. Results: docs/results/ppo_steady/.
name: ppo-steady-vline
steps: 75000
seeds: [0, 1, 2]
parallel: 3
n_starts: 8
eval_max_steps: 1500
train:
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 25259
runs:
  - name: vline-sym-std-1-lr-cte
    hash: vline
    train:
      ppo: {action: symmetric, log_std_init: -1.0, learning_rate: 1.0e-4}
      env: {max_cte_m: 0.25}
