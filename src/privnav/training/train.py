"""Training from hashes (or raw frames) on privnav's room, with resumable runs.

Three trainers share one run folder: PPO on the gym-donkeycar reward (``algo: ppo``) and DAgger
from the privileged expert (``algo: dagger``, :mod:`privnav.training.dagger`), which train the same
policy network (SB3's ``CnnPolicy`` or :class:`~privnav.training.policies.SymmetricActionPolicy`), and
SB3's SAC on the reward (``algo: sac``). A run trains in one room (``privnav/RoomLoop-v0``)
or in ``rooms`` rooms of the train split (``privnav/RandomRooms-v0``), may keep
``best_model.zip`` by validation on the validation split (:mod:`privnav.training.validation`), and may start from another run's weights
(``init_from``; PPO can first fit its value head alone, ``ppo.value_warmup_steps``).

The run folder's contents are :mod:`privnav.training.runs`'s contract. A run folder is never overwritten:
``resume=True`` continues it from its last checkpoint, losing at most one checkpoint interval
(PPO, SAC with its replay buffer) or one round (DAgger) even after ``kill -9``.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym

from privnav.training.model import (
    channels_first,
    check_init_from,
    load_init_weights,
    new_model,
    policy_kwargs_for,
    warm_up_value,
)
from privnav.training.run_env import make_env
from privnav.training.runs import (
    EPISODE_FIELDS,
    POSITION_FIELDS,
    RunExistsError,
    algo_class,
    create_run,
    holds_run,
    is_finished,
    latest_checkpoint,
    load_run_config,
    read_json,
    replay_buffer_path,
    resolve_moved_modules,
    save_model,
    truncate_rows,
    write_json,
)
from privnav.training.train_config import PPOConfig, TrainConfig

logger = logging.getLogger(__name__)


def _env_factory(config: TrainConfig, monitor_file: Path) -> Callable[[], gym.Env[Any, Any]]:
    def factory() -> gym.Env[Any, Any]:
        return make_env(config, monitor_file)

    return factory


def _open_run(
    config: TrainConfig, run_dir: Path, resume: bool, command: str | None
) -> TrainConfig | None:
    """The run's config: a new run's folder made, or a resumed run's stored config (None: the
    resumed run is already finished)."""
    if resume:
        if not holds_run(run_dir):
            raise FileNotFoundError(f"cannot resume {run_dir}: it holds no run (no config.yaml)")
        stored = load_run_config(run_dir)
        if stored != config:
            logger.warning("resuming %s with its stored config (the config given differs)", run_dir)
        if is_finished(run_dir):
            logger.info("%s is already finished", run_dir)
            return None
        config = stored
    else:
        policy_kwargs_for(config)  # fail before the folder is made
        if config.init_from is not None:
            check_init_from(config)
        create_run(run_dir, config, command)  # RunExistsError if it holds anything
    for sub in ("checkpoints", "monitor", "tb"):
        (run_dir / sub).mkdir(exist_ok=True)
    return config


def _vec_envs(config: TrainConfig, run_dir: Path) -> tuple[Any, Any]:
    """The training envs as SB3 sees them: the VecEnv, and the channel-first (and with
    ``ppo.normalize_reward`` reward-normalised) env the model learns on."""
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv

    factories = [
        _env_factory(config, run_dir / "monitor" / f"env{i}") for i in range(config.n_envs)
    ]
    dagger = config.algo == "dagger"
    envs: VecEnv = (
        SubprocVecEnv(factories)
        if config.vec_env == "subproc" and config.n_envs > 1 and not dagger
        else DummyVecEnv(factories)  # DAgger steps the envs itself, in this process
    )
    venv = channels_first(envs)
    if config.ppo.normalize_reward and config.algo == "ppo":
        from stable_baselines3.common.vec_env import VecNormalize

        venv = VecNormalize(venv, norm_obs=False, norm_reward=True, gamma=config.ppo.gamma)
    return envs, venv


def _start_model(config: TrainConfig, venv: Any, run_dir: Path, resume: bool) -> tuple[Any, int]:
    """A new model, or with ``resume`` the last checkpoint's (DAgger: only where its dataset was
    saved up to the same step), and the env steps it has done."""
    import torch

    dagger = config.algo == "dagger"
    checkpoint = None
    if resume:
        from privnav.training.dagger import saved_round_steps

        checkpoint = latest_checkpoint(run_dir, saved_round_steps(run_dir) if dagger else None)
    if checkpoint is None:
        for name in ("episodes.csv", "positions.csv"):
            (run_dir / name).unlink(missing_ok=True)
        model = new_model(config, venv, run_dir)
        if config.init_from is not None:
            load_init_weights(model, config)
        elif dagger:
            with torch.no_grad():
                model.policy.log_std.fill_(config.dagger.log_std)
        return model, 0
    path, done_before = checkpoint
    logger.info("resuming %s from %s", run_dir, path.name)
    truncate_rows(run_dir / "episodes.csv", EPISODE_FIELDS, done_before)
    truncate_rows(run_dir / "positions.csv", POSITION_FIELDS, done_before)
    resolve_moved_modules()
    model = algo_class(config.algo).load(
        path, env=venv, device="cpu", tensorboard_log=str(run_dir / "tb")
    )
    model.set_random_seed(config.seed + done_before)
    buffer = replay_buffer_path(run_dir, done_before)
    if config.algo == "sac" and buffer.is_file():
        model.load_replay_buffer(buffer)
    return model, done_before


def _learn(
    config: TrainConfig,
    run_dir: Path,
    model: Any,
    envs: Any,
    callback: Any,
    keeper: Any,
    done_before: int,
    progress_bar: bool,
) -> None:
    """Train ``model`` up to ``config.total_steps``: DAgger's rounds, or SB3's ``learn``."""
    remaining = config.total_steps - model.num_timesteps
    logger.info(
        "training %s (%s, seed %d) for %d more steps in %s",
        config.hash,
        config.algo,
        config.seed,
        max(remaining, 0),
        run_dir,
    )
    if remaining <= 0:
        return
    if config.algo == "dagger":
        from privnav.training.dagger import train_dagger

        callback.init_callback(model)
        train_dagger(config, run_dir, model, list(envs.envs), callback, keeper, done_before)
        return
    from privnav.training.callbacks import ValidationCallback

    callbacks: list[Any] = [callback]
    if keeper is not None:
        callbacks.append(ValidationCallback(keeper, config.val_every))
    if config.ppo.value_warmup_steps and model.num_timesteps == 0:
        warmup = warm_up_value(model, config.ppo.value_warmup_steps, callbacks)
        write_json(run_dir / "value_warmup.json", warmup)
        remaining = config.total_steps - model.num_timesteps
    model.learn(
        total_timesteps=remaining,
        callback=callbacks,
        reset_num_timesteps=False,
        tb_log_name=config.algo.upper(),
        progress_bar=progress_bar,
    )


def _finish(
    config: TrainConfig, run_dir: Path, model: Any, done_before: int, start: float, before_s: float
) -> None:
    """Save the final model and ``training.json``; delete what exists only to resume."""
    wall = before_s + time.time() - start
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
            "algo": config.algo,
        },
    )
    if config.algo == "dagger":
        from privnav.training.dagger import remove_dataset

        remove_dataset(run_dir)
    for buffer in (run_dir / "checkpoints").glob("replay_*_steps.pkl"):
        buffer.unlink()  # it exists only to resume


def train(
    config: TrainConfig,
    out: str | Path,
    resume: bool = False,
    progress_bar: bool = False,
    command: str | None = None,
) -> Path:
    """Train a policy on the room loop (``config.algo``: PPO or DAgger); returns the run folder.

    Args:
        config: the run's settings.
        out: the run folder; must not hold a run unless ``resume``.
        resume: continue the run in ``out`` from its last checkpoint (its stored config wins).
        progress_bar: show SB3's progress bar.
        command: the command line to record (default: ``sys.argv``).

    Raises:
        RunExistsError: ``out`` holds a run and ``resume`` is False.
        FileNotFoundError: ``resume`` on a folder that holds no run.
        ValueError: the feature extractor does not fit the observation; ``init_from`` does not
            fit this run.

    >>> train(TrainConfig(total_steps=64, ppo=PPOConfig(n_steps=64)), "runs/doc")  # doctest: +SKIP
    """
    import torch

    from privnav.training.callbacks import RunLogCallback

    run_dir = Path(out)
    opened = _open_run(config, run_dir, resume, command)
    if opened is None:
        return run_dir
    config = opened
    torch.set_num_threads(config.torch_threads)
    envs, venv = _vec_envs(config, run_dir)
    model, done_before = _start_model(config, venv, run_dir, resume)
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
    keeper = None
    if config.val_rooms:
        from privnav.training.validation import BestModelKeeper

        keeper = BestModelKeeper(run_dir, config)
    try:
        _learn(config, run_dir, model, envs, callback, keeper, done_before, progress_bar)
        _finish(config, run_dir, model, done_before, start, previous.get("wall_time_s", 0.0))
    finally:
        venv.close()
        if keeper is not None:
            keeper.close()
    return run_dir


__all__ = [
    "PPOConfig",
    "RunExistsError",
    "TrainConfig",
    "train",
]
