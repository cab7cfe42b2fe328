# Issue 19: does the ablation's candidate trainer (sym-std-1: the symmetric action and
# log_std_init -1, chosen on configs/ppo_levers.yaml's table) hold at the thesis's 150k
# follow-up, where the thesis PPO collapsed to 0/8 laps? hline, default room, 2 seeds (the
# time left at that stop), final model from 8 starts. Results: docs/results/ppo_150k/.
name: ppo-150k
steps: 150000
seeds: [0, 1]
parallel: 2
n_starts: 8
eval_max_steps: 1500
train:
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 25000
runs:
  - {name: sym-std-1, hash: hline, train: {ppo: {action: symmetric, log_std_init: -1.0}}}
