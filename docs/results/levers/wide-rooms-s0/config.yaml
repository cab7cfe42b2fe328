hash: hvline:bin=8,regions=1,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40,segment=4
total_steps: 40960
seed: 0
n_envs: 2
vec_env: dummy
features: cifar
torch_threads: 1
checkpoint_every: 10000
position_log_every: 5
env:
  preset: default
  scene: null
  max_cte_m: 0.4
  reward: donkey
  max_steps: 1000
  start_heading_noise_deg: 5.0
  start_lateral_noise_m: 0.05
  trail_length: 450
  frame_stack: 1
env_id: privnav/RoomLoop-v0
env_kwargs: {}
ppo:
  n_steps: 2048
  batch_size: 64
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: null
  log_std_init: 0.0
algo: dagger
dagger:
  steps_per_round: 2048
  beta: 0.5
  epochs: 10.0
  batch_size: 256
  learning_rate: 0.001
  log_std: -1.0
  expert_lookahead_m: 0.35
  expert_throttle: 0.6
  probe_steps: 512
  probe_rooms: 4
rooms: 32
room_distribution:
  floor_rgb:
  - 30
  - 240
  ambient:
  - 0.3
  - 1.0
  diffuse:
  - 0.05
  - 0.6
  sun:
  - 0.0
  - 0.5
val_rooms: 4
val_every: 8192
val_starts: 2
init_from: null
