# The thesis comparison (§5.5): raw frames and six hashes, 75,000 PPO steps each, then the two
# best hashes again for 150,000 (§5.5.3). Thesis settings: 2048-step rollouts, SB3 defaults.
name: thesis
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
  # The raw baseline is area-resized to 64x64, the size of the hashes, so that both go through
  # the same NatureCNN at the same cost (the thesis used 256x256 frames).
  - {name: raw, hash: "none:height=64,width=64"}
  - {name: patch, hash: "patch:segment=16,bin=4"}
  - {name: hline, hash: "hline:segment=16,bin=4"}
  - {name: vline, hash: "vline:segment=16,bin=4"}
  - {name: hvline, hash: "hvline:segment=16,bin=4"}
  - {name: hvline-2regions, hash: "hvline:segment=16,bin=4,regions=2"}
  - {name: hvline-4regions, hash: "hvline:segment=16,bin=4,regions=4"}
followup:
  top: 2
  steps: 150000
