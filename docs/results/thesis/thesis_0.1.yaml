# privnav 0.1's thesis comparison (§5.5), kept for history (its table: docs/training.md, "The
# thesis experiment (0.1, one room, one seed)"): raw frames and six hashes, 75,000 PPO steps
# each, then the two best hashes again for 150,000 (§5.5.3). Thesis settings: 2048-step
# rollouts, SB3 defaults; one seed. Both 150k follow-ups collapsed to 0/8 laps. The grid now
# is configs/thesis.yaml (issue 19's trainer, 3 seeds).
name: thesis-0.1
steps: 75000
seeds: [0]
parallel: 0          # runs at once; 0 = one per CPU core
n_starts: 8
eval_max_steps: 1500
train:
  n_envs: 1
  vec_env: dummy
  torch_threads: 1
  features: nature
  checkpoint_every: 10000
runs:
  # No hash given: each name takes its spec from privnav.hashes.THESIS_HASHES, the one list of
  # them (k=16, bin 4; the raw baseline area-resized to 64x64, the size of the hashes).
  - {name: raw}
  - {name: patch}
  - {name: hline}
  - {name: vline}
  - {name: hvline}
  - {name: hvline-2regions}
  - {name: hvline-4regions}
followup:
  top: 2
  steps: 150000
