# The lane test: the hashes the design search chose (docs/results/design/front.md) beside
# raw frames, every one by the same recipe -- the design's (DAgger from the expert in 32 train
# rooms, the CIFAR CNN, 10 passes a round) at the generalise budget of 40,960 steps -- 3 seeds,
# the best checkpoint on 4 validation rooms x 2 starts, then the held-out suite (20 test rooms x 4
# starts, plain, mirrored, dim, bright, people). Chosen on validation rooms only; the test rooms
# are first driven here. Results: docs/results/lane/.
name: lane
steps: 40960
seeds: [0, 1, 2]
parallel: 2
n_starts: 8
eval_max_steps: 1500
suite: heldout
train:
  algo: dagger
  rooms: 32
  val_rooms: 4
  val_every: 8192
  val_starts: 2
  n_envs: 2
  vec_env: dummy
  torch_threads: 1
  features: cifar
  checkpoint_every: 10000
  dagger: {steps_per_round: 2048, epochs: 10, batch_size: 256, probe_steps: 512, probe_rooms: 4}
runs:
  # the front's most useful hash: validation success 0.50, room re-id 0.32, ridge +1.25 dB, person AUC 0.55
  - {name: lane-useful, hash: "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40"}
  # the front's most private hash that still drove validation rooms: 0.25, 0.27, +0.57 dB, 0.50
  - {name: lane-private, hash: "hvline:segment=4,bin=8,grid_rows=2,grid_cols=7,band_top_pct=50"}
  - {name: raw, hash: "none:height=64,width=64"}
