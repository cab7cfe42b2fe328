# A tiny experiment that exercises the whole path (train, evaluate, follow-up, report) in CI.
name: smoke
steps: 256
seeds: [0]
parallel: 2
n_starts: 2
eval_max_steps: 40
suite: quick          # the held-out suite, 2 starts per condition
eval_checkpoints: [128]  # each run's checkpoint at 128 steps too: eval_128.json
train:
  n_envs: 1
  vec_env: dummy
  checkpoint_every: 128
  features: cifar         # 16x16 hashes (bin 16): NatureCNN needs >= 36x36
  ppo: {n_steps: 128, batch_size: 64, n_epochs: 1}
  env:
    scene: {camera: {height_px: 48, width_px: 64}}
runs:
  - {name: raw, hash: "none:height=36,width=48"}
  - {name: hline, hash: "hline:segment=8,bin=16"}
  - {name: hvline-2regions, hash: "hvline:segment=8,bin=16,regions=2"}
followup:
  top: 1
  steps: 384
