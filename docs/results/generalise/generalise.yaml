# Learn to drive any room: DAgger from the privileged expert in 32 train rooms (a room per
# episode), best_model.zip kept by validation on 4 validation rooms, every run then through the
# held-out suite (20 test rooms, mirrored loop, light, people). Results: docs/results/generalise/.
name: generalise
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
  features: nature
  checkpoint_every: 10000
  dagger: {steps_per_round: 2048, epochs: 10, batch_size: 256}
runs:
  - {name: raw}
  - {name: hline}
  - {name: hvline-2regions}
  - {name: hvline-4regions}
  - {name: random-lines, hash: random-lines}
