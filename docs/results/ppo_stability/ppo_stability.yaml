# Why PPO collapses here, tested: the thesis PPO against PPO with bounded updates (target_kl)
# and a smaller initial std, in the default room (the remeasure recipe), 2 seeds each; every
# checkpoint then driven by tools/ppo_diagnosis.py. Results: docs/results/ppo_stability/.
name: ppo-stability
steps: 75000
seeds: [0, 1]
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
  - {name: hline-thesis, hash: hline}
  - {name: hline-stable, hash: hline, train: {ppo: {target_kl: 0.02, log_std_init: -1.0}}}
