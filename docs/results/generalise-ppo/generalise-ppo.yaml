# The PPO side of configs/generalise.yaml: the same 32 train rooms, validation rooms and suite,
# trained by PPO (thesis settings) instead of DAgger, for raw frames (the input DAgger got
# furthest with). Results: docs/results/generalise-ppo/.
name: generalise-ppo
steps: 75000
seeds: [0, 1, 2]
parallel: 2
n_starts: 8
eval_max_steps: 1500
suite: heldout
train:
  algo: ppo
  rooms: 32
  val_rooms: 4
  val_every: 15000
  val_starts: 2
  n_envs: 2
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 10000
runs:
  - {name: raw}
