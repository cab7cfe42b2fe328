# Issue 19, after configs/ppo_steady_kl.yaml: with target_kl 0.05 no update runs away, yet the
# checkpoints still swing (4/4 -> 0/4 -> 4/4) while the value loss grows (4.4-6.0 at 25k, 14-150
# from 100k on) and its explained variance falls (0.75-0.81 -> 0.25-0.63). SB3's CnnPolicy trains
# one CNN for the policy and the value head, so a growing value loss (vf_coef 0.5) moves the
# features the policy steers from. Two ways out, one at a time, on sym-std-1-lr-cte-kl:
#   -vf:      the value head gets a CNN of its own (ppo.share_features false);
#   -normrew: rewards scaled by the running std of the discounted return (VecNormalize), so the
#             value targets, and the value loss, stay near 1 however long the laps get.
# 3 seeds (0-2, the seeds of ppo_steady_kl, so each run pairs with one there), 151,552 steps, a
# checkpoint at 75,777 that holds a 75,776-step run's final model. hline, the default room,
# measured there (8 starts); chosen on configs/ppo_steady_kl.yaml's runs in the same room.
# Results: docs/results/ppo_value/.
name: ppo-value
steps: 150000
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
  - name: sym-std-1-lr-cte-kl-vf
    hash: hline
    train:
      ppo: {action: symmetric, log_std_init: -1.0, learning_rate: 1.0e-4, target_kl: 0.05,
            share_features: false}
      env: {max_cte_m: 0.25}
  - name: sym-std-1-lr-cte-kl-normrew
    hash: hline
    train:
      ppo: {action: symmetric, log_std_init: -1.0, learning_rate: 1.0e-4, target_kl: 0.05,
            normalize_reward: true}
      env: {max_cte_m: 0.25}
