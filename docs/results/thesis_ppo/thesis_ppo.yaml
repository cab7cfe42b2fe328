# Issue 19, item 4: the thesis grid again, with the trainer issue 19 produced
# (docs/results/ppo_value/ppo_value_cte.yaml's sym-std-1-lr-cte02-kl-normrew: the symmetric throttle,
# log_std_init -1, lr 1e-4, target_kl 0.05, rewards scaled, a 0.2 m training lane). It was chosen
# on hline, seeds 0-2, in the default room; this grid uses seeds 3-5, so no seed here chose it.
# Raw frames and the six thesis hashes (privnav.hashes.THESIS_HASHES), 151,552 steps each with a
# checkpoint at 75,777 (a 75,776-step run's final model: the thesis's 75k, and its 150k
# follow-up, from one run), measured in the default room (8 starts) and on the quick suite.
# Seed-major: every input gets seed 3 before any gets seed 4. Results: docs/results/thesis_ppo/.
name: thesis-ppo
steps: 150000
seeds: [3, 4, 5]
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
  env: {max_cte_m: 0.2}
runs:
  - {name: raw}
  - {name: patch}
  - {name: hline}
  - {name: vline}
  - {name: hvline}
  - {name: hvline-2regions}
  - {name: hvline-4regions}
