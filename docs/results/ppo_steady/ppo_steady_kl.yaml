# Issue 19, after docs/results/ppo_steady/ppo_steady.yaml: its lr 1e-4 did not stop the updates that jump (approx
# KL up to 4.96 in one update, then 0/8 laps), so this adds SB3's brake to its better variant:
# target_kl 0.05 ends an update's epochs once approx KL passes 0.075. Otherwise sym-std-1-lr-cte
# exactly (the symmetric action, log_std_init -1, lr 1e-4, training episodes end at 0.25 m),
# 3 seeds, 151,552 steps, a checkpoint at 75,777 that holds a 75,776-step run's final model.
# hline, the default room, measured there (8 starts); chosen on docs/results/ppo_steady/ppo_steady.yaml's runs
# in the same room. Results: docs/results/ppo_steady/.
name: ppo-steady-kl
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
  - name: sym-std-1-lr-cte-kl
    hash: hline
    train:
      ppo: {action: symmetric, log_std_init: -1.0, learning_rate: 1.0e-4, target_kl: 0.05}
      env: {max_cte_m: 0.25}
