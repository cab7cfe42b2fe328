"""PPO training from hashes (or raw frames) on ``privnav/RoomLoop-v0``, with resumable runs.

The run folder's contents are :mod:`privnav.runs`'s contract. A run folder is never overwritten:
``resume=True`` continues it from its last checkpoint, losing at most one checkpoint interval
even after ``kill -9``.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from privnav.config import to_mapping
from privnav.envs import ROOM_LOOP_ID, RoomLoopConfig
from privnav.hashes import ImageHash, make_hash
from privnav.runs import (
    EPISODE_FIELDS,
    POSITION_FIELDS,
    RunExistsError,
    create_run,
    holds_run,
    is_finished,
    latest_checkpoint,
    load_run_config,
    read_json,
    save_model,
    truncate_rows,
    write_json,
)
from privnav.train_config import PPOConfig, TrainConfig

if TYPE_CHECKING:
    from stable_baselines3 import PPO

logger = logging.getLogger(__name__)


def make_room_env(
    hash: str | ImageHash | None, env_config: RoomLoopConfig, monitor_file: Path | None = None
) -> gym.Env[Any, Any]:
    """The training env: ``privnav/RoomLoop-v0`` with this hash and task, in an SB3 ``Monitor``."""
    from stable_baselines3.common.monitor import Monitor

    env = gym.make(ROOM_LOOP_ID, hash=hash, **to_mapping(env_config))
    return Monitor(
        env,
        filename=str(monitor_file) if monitor_file else None,
        info_keywords=("laps", "progress"),
        override_existing=False,
    )


def make_env(config: TrainConfig, monitor_file: Path | None = None) -> gym.Env[Any, Any]:
    """The run's env: privnav's room, or ``config.env_id`` behind ``HashObservation``."""
    if config.is_room_loop:
        return make_room_env(config.hash, config.env, monitor_file)
    from stable_baselines3.common.monitor import Monitor

    from privnav.wrappers import HashObservation

    try:
        env = gym.make(config.env_id, **config.env_kwargs)
    except gym.error.Error as error:
        raise ValueError(f"TrainConfig: cannot make env_id={config.env_id!r}: {error}") from None
    return Monitor(
        HashObservation(env, make_hash(config.hash)),
        filename=str(monitor_file) if monitor_file else None,
        override_existing=False,
    )


def _env_factory(config: TrainConfig, monitor_file: Path) -> Callable[[], gym.Env[Any, Any]]:
    def factory() -> gym.Env[Any, Any]:
        return make_env(config, monitor_file)

    return factory


def policy_kwargs_for(config: TrainConfig) -> dict[str, Any]:
    """SB3 ``policy_kwargs`` for the run's feature extractor, checked against its observation.

    Raises:
        ValueError: NatureCNN on an observation under 36×36 (the message names ``cifar``).
    """
    from gymnasium import spaces

    from privnav.policies import policy_kwargs

    space = spaces.Box(0, 255, config.observation_shape, dtype=np.uint8)
    try:
        return policy_kwargs(config.features, space)
    except ValueError as error:
        raise ValueError(f"TrainConfig: {error}") from None


def _new_model(config: TrainConfig, venv: Any, run_dir: Path) -> PPO:
    from stable_baselines3 import PPO

    ppo: PPOConfig = config.ppo
    return PPO(
        "CnnPolicy",
        venv,
        n_steps=ppo.n_steps // config.n_envs,
        batch_size=ppo.batch_size,
        n_epochs=ppo.n_epochs,
        learning_rate=ppo.learning_rate,
        gamma=ppo.gamma,
        gae_lambda=ppo.gae_lambda,
        clip_range=ppo.clip_range,
        ent_coef=ppo.ent_coef,
        vf_coef=ppo.vf_coef,
        max_grad_norm=ppo.max_grad_norm,
        policy_kwargs=policy_kwargs_for(config),
        tensorboard_log=str(run_dir / "tb"),
        seed=config.seed,
        device="cpu",
        verbose=0,
    )


def train(
    config: TrainConfig,
    out: str | Path,
    resume: bool = False,
    progress_bar: bool = False,
    command: str | None = None,
) -> Path:
    """Train PPO on the room loop; returns the run folder.

    Args:
        config: the run's settings.
        out: the run folder; must not hold a run unless ``resume``.
        resume: continue the run in ``out`` from its last checkpoint (its stored config wins).
        progress_bar: show SB3's progress bar.
        command: the command line to record (default: ``sys.argv``).

    Raises:
        RunExistsError: ``out`` holds a run and ``resume`` is False.
        FileNotFoundError: ``resume`` on a folder that holds no run.
        ValueError: the feature extractor does not fit the observation.

    >>> train(TrainConfig(total_steps=64, ppo=PPOConfig(n_steps=64)), "runs/doc")  # doctest: +SKIP
    """
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv

    from privnav.callbacks import RunLogCallback

    run_dir = Path(out)
    if resume:
        if not holds_run(run_dir):
            raise FileNotFoundError(f"cannot resume {run_dir}: it holds no run (no config.yaml)")
        stored = load_run_config(run_dir)
        if stored != config:
            logger.warning("resuming %s with its stored config (the config given differs)", run_dir)
        config = stored
        if is_finished(run_dir):
            logger.info("%s is already finished", run_dir)
            return run_dir
    else:
        policy_kwargs_for(config)  # fail before the folder is made
        create_run(run_dir, config, command)  # RunExistsError if it holds anything
    for sub in ("checkpoints", "monitor", "tb"):
        (run_dir / sub).mkdir(exist_ok=True)

    torch.set_num_threads(config.torch_threads)
    factories = [
        _env_factory(config, run_dir / "monitor" / f"env{i}") for i in range(config.n_envs)
    ]
    venv: VecEnv = (
        SubprocVecEnv(factories)
        if config.vec_env == "subproc" and config.n_envs > 1
        else DummyVecEnv(factories)
    )
    checkpoint = latest_checkpoint(run_dir) if resume else None
    if checkpoint is None:
        for name in ("episodes.csv", "positions.csv"):
            (run_dir / name).unlink(missing_ok=True)
        model = _new_model(config, venv, run_dir)
        done_before = 0
    else:
        path, done_before = checkpoint
        logger.info("resuming %s from %s", run_dir, path.name)
        truncate_rows(run_dir / "episodes.csv", EPISODE_FIELDS, done_before)
        truncate_rows(run_dir / "positions.csv", POSITION_FIELDS, done_before)
        model = PPO.load(path, env=venv, device="cpu", tensorboard_log=str(run_dir / "tb"))
        model.set_random_seed(config.seed + done_before)
    previous = read_json(run_dir, "training.json")
    start = time.time()
    callback = RunLogCallback(
        run_dir,
        n_envs=config.n_envs,
        total_steps=config.total_steps,
        checkpoint_every=config.checkpoint_every,
        position_log_every=config.position_log_every,
        wall_offset_s=previous.get("wall_time_s", 0.0),
    )
    remaining = config.total_steps - model.num_timesteps
    logger.info(
        "training %s (seed %d) for %d more steps in %s",
        config.hash,
        config.seed,
        max(remaining, 0),
        run_dir,
    )
    try:
        if remaining > 0:
            model.learn(
                total_timesteps=remaining,
                callback=callback,
                reset_num_timesteps=False,
                tb_log_name="PPO",
                progress_bar=progress_bar,
            )
        wall = previous.get("wall_time_s", 0.0) + time.time() - start
        save_model(model, run_dir / "model.zip")
        logger.info("%s: %d steps done in %.1f min", run_dir, model.num_timesteps, wall / 60)
        write_json(
            run_dir / "training.json",
            {
                "total_steps": int(model.num_timesteps),
                "wall_time_s": round(wall, 2),
                "steps_per_s": round(
                    (model.num_timesteps - done_before) / max(time.time() - start, 1e-9), 1
                ),
                "resumed_from": done_before or None,
                "hash": config.hash,
            },
        )
    finally:
        venv.close()
    return run_dir


__all__ = [
    "PPOConfig",
    "RunExistsError",
    "TrainConfig",
    "make_env",
    "make_room_env",
    "policy_kwargs_for",
    "train",
]
