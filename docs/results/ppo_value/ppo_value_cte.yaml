# Issue 19, after docs/results/ppo_value/ppo_value.yaml: scaled rewards (ppo.normalize_reward) on
# sym-std-1-lr-cte-kl stopped the checkpoints' swing on 3/3 seeds (worst drop 0.125 once lapping)
# but held the lane loosely: five of its six models failed the 0.2 m criterion at 0.20-0.26 m,
# the edge of the 0.25 m training lane. One change on it: training episodes end at the
# criterion's 0.2 m (env.max_cte_m), so the reward's centring term, (1 - |cte| / max_cte), pays
# nothing for driving 0.2 m off the lane. 3 seeds (0-2, paired with ppo_value's), 151,552 steps,
# a checkpoint at 75,777 (a 75,776-step run's final model). hline, the default room, measured
# there (8 starts); chosen on docs/results/ppo_value/ppo_value.yaml's runs in the same room.
# Results: docs/results/ppo_value/.
name: ppo-value-cte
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
  - name: sym-std-1-lr-cte02-kl-normrew
    hash: hline
    train:
      ppo: {action: symmetric, log_std_init: -1.0, learning_rate: 1.0e-4, target_kl: 0.05,
            normalize_reward: true}
      env: {max_cte_m: 0.2}
