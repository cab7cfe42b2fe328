# Issue 19: docs/results/thesis_ppo/thesis_ppo.yaml's trainer with a training lane narrower than the criterion.
# Seed 4's hash runs fell at one bend, 0.200-0.218 m off the path, with the 0.2 m training lane
# equal to the thesis criterion: the speed-paid donkey reward drives the bend as close to the
# lane's edge as it can, and a deterministic policy 1-2 cm past it fails. Here the lane is
# 0.15 m (termination and the reward's centring), and the evaluation still ends an attempt only
# at the criterion's 0.2 m (privnav.evaluate.evaluation_config). Everything else is
# thesis_ppo.yaml's. Chosen on seed 4's failures (patch, hline, vline); seed 5 is the test.
name: thesis-ppo-margin
steps: 150000
seeds: [4, 5]
parallel: 3
n_starts: 8
eval_max_steps: 1500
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
  - {name: patch}
  - {name: hline}
  - {name: vline}
  - {name: raw}
  - {name: hvline}
  - {name: hvline-2regions}
  - {name: hvline-4regions}
