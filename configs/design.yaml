# `privnav design configs/design.yaml`: hashes for the lane, found by search.
# Every candidate: DAgger from the expert in 32 train rooms for a short, fixed budget, the best
# checkpoint on 4 validation rooms x 2 starts (utility), and fast attacks on the privacy
# dataset's validation rooms (privacy). Test rooms are not touched. Resumable: run it again.
name: design
trials: 40
parallel: 2
seed: 0
train:
  algo: dagger
  total_steps: 16384        # 8 DAgger rounds of 2048 steps
  rooms: 32
  val_rooms: 4
  val_every: 8192           # validations at 8,192 and 16,384 steps
  val_starts: 2
  n_envs: 2
  vec_env: dummy
  features: cifar           # one network for every candidate: the thesis's CIFAR-10 CNN (any side >= 4)
  checkpoint_every: 100000
  # the generalise recipe's 10 passes over each round's data: with 4, the student stalled and its
  # stalled states flooded the dataset (training loss 0.28, validation coverage 0.08, raw and
  # thumbnail alike); with 10 the thumbnail validated 0.25 at 8k steps and 0.50 at 16k
  dagger: {steps_per_round: 2048, epochs: 10, batch_size: 256, probe_steps: 512, probe_rooms: 4}
space:
  kinds: [hline, vline, hvline, patch, random-lines]
  grid_rows: [1, 3]
  grid_cols: [1, 8]
  band_top_pct: [0, 25, 40, 50, 60]
  segments: [4, 8, 16]
  bins: [4, 8, 16]
  agc: [0, 1]
privacy:
  rooms: [12, 6, 1]
  frames_per_room: 100
  detector_epochs: 3
# first trials: the issue's probe (2 x 6 cells over the lower half, h and v, bin 8, AGC)
enqueue:
  - "hvline:segment=8,bin=8,grid_rows=2,grid_cols=6,band_top_pct=50,agc=1"
references:
  - "none:height=64,width=64"
  - "none:height=16,width=16"
  - "hline:segment=16,bin=4"
  - "hvline:segment=16,bin=4,regions=4"
