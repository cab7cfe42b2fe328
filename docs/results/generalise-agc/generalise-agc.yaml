# The first "next try" after configs/generalise.yaml, where every plain hash failed the test
# rooms: the same recipe on hvline (4 regions) behind the automatic gain control (agc=1), which
# made waypoint recognition robust to light. Results: docs/results/generalise-agc/.
name: generalise-agc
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
  - {name: hvline-4regions-agc, hash: "hvline:regions=4,agc=1"}
