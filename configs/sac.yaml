# The second RL algorithm: SB3's SAC (privnav's SACConfig defaults: batch 64, an update
# every 4 env steps, automatic entropy, one CNN shared by actor and critics) on the thesis's
# room and budget (hline, default room, 75,000 steps, NatureCNN), 3 seeds, beside the PPO
# ablation of docs/results/ppo_levers/ppo_levers.yaml. Chosen on nothing; results: docs/results/sac/.
name: sac
steps: 75000
seeds: [0, 1, 2]
parallel: 3
n_starts: 8
eval_max_steps: 1500
train:
  algo: sac
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 10000
runs:
  - {name: sac, hash: hline}
