"""Training: the run's env, the run-folder contract, the trainers (PPO, SAC, DAgger), their
callbacks, policies and validation. ``train_config`` imports neither torch nor MuJoCo.
"""
