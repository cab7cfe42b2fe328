"""Training from hashes (or raw frames) on privnav's room, with resumable runs.

Three trainers share one run folder: PPO on the gym-donkeycar reward (``algo: ppo``) and DAgger
from the privileged expert (``algo: dagger``, :mod:`privnav.dagger`), which train the same
policy network (SB3's ``CnnPolicy`` or :class:`~privnav.policies.SymmetricActionPolicy`), and
SB3's SAC on the reward (``algo: sac``). A run trains in one room (``privnav/RoomLoop-v0``)
or in ``rooms`` rooms of the train split (``privnav/RandomRooms-v0``), may keep
``best_model.zip`` by validation on the validation split (:mod:`privnav.validation`), and may start from another run's weights
(``init_from``; PPO can first fit its value head alone, ``ppo.value_warmup_steps``).

The run folder's contents are :mod:`privnav.runs`'s contract. A run folder is never overwritten:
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
import numpy as np

from privnav.run_env import make_env, observation_shape
from privnav.runs import (
    EPISODE_FIELDS,
    POSITION_FIELDS,
    RunExistsError,
    algo_class,
    create_run,
    holds_run,
    is_finished,
    latest_checkpoint,
    load_model,
    load_run_config,
    read_json,
    replay_buffer_path,
    save_model,
    truncate_rows,
    write_json,
)
from privnav.train_config import PPOConfig, TrainConfig

logger = logging.getLogger(__name__)


def _env_factory(config: TrainConfig, monitor_file: Path) -> Callable[[], gym.Env[Any, Any]]:
    def factory() -> gym.Env[Any, Any]:
        return make_env(config, monitor_file)

    return factory


def channels_first(venv: Any) -> Any:
    """``venv`` marked as channel-first for Stable-Baselines3, which it always is here.

    SB3 guesses an image's channel axis from its smallest dimension and transposes the
    observation when that is not the first (``VecTransposeImage``, with the warning "Treating
    image space as channels-last"): a hash with more channels than its histogram side, such as
    ``hvline:regions=4,bin=64`` (8, 4, 4) or a 24-channel 16x16 grid hash, would reach the
    network scrambled. privnav's observations are channel-first by contract, so the venv is
    wrapped in SB3's own no-op ``VecTransposeImage(skip=True)``, which SB3 then leaves alone.
    """
    from gymnasium import spaces
    from stable_baselines3.common.preprocessing import is_image_space
    from stable_baselines3.common.vec_env import VecTransposeImage

    space = venv.observation_space
    if isinstance(space, spaces.Dict):  # the road network's hash and command
        space = space["hash"]
    if not is_image_space(space, check_channels=False):
        return venv
    return VecTransposeImage(venv, skip=True)


def policy_kwargs_for(config: TrainConfig) -> dict[str, Any]:
    """SB3 ``policy_kwargs`` for the run's feature extractor, checked against its observation.

    Raises:
        ValueError: NatureCNN on an observation under 36×36 (the message names ``cifar``).
    """
    from gymnasium import spaces

    from privnav.policies import policy_kwargs

    space = spaces.Box(0, 255, observation_shape(config), dtype=np.uint8)
    try:
        kwargs = policy_kwargs(config.features, space, _cell_layout(config))
    except ValueError as error:
        raise ValueError(f"TrainConfig: {error}") from None
    if config.task == "network":
        from privnav.policies import CommandCNN

        return {  # CommandCNN ends in two layers of its own: no tanh MLP after it (SB3's
            # default for dict observations, which saturates on its ReLU features)
            "features_extractor_class": CommandCNN,
            "features_extractor_kwargs": {
                "cnn": config.features,
                "branched": config.command_head == "branched",
                "cnn_kwargs": kwargs.get("features_extractor_kwargs", {}),
            },
            "net_arch": [],
        }
    return kwargs


def _cell_layout(config: TrainConfig) -> tuple[int, int, int, int] | None:
    """The hash's ``(planes, rows, cols, kinds)`` for ``features="cells"`` (stacked frames as
    more planes); None for other features."""
    if config.features != "cells":
        return None
    from privnav.hashes.symmetry import cell_layout

    planes, rows, cols, kinds = cell_layout(config.hash)
    return planes * config.env.frame_stack, rows, cols, kinds


def _ppo_schedules(ppo: PPOConfig) -> dict[str, Any]:
    if ppo.schedule == "constant":
        return {"learning_rate": ppo.learning_rate, "clip_range": ppo.clip_range}
    from stable_baselines3.common.utils import LinearSchedule

    return {
        "learning_rate": LinearSchedule(ppo.learning_rate, 0.0, 1.0),
        "clip_range": LinearSchedule(ppo.clip_range, 0.0, 1.0),
    }


def _new_model(config: TrainConfig, venv: Any, run_dir: Path) -> Any:
    """A fresh SB3 model of the run's algorithm (DAgger keeps its policy in a PPO model)."""
    if config.algo == "sac":
        from stable_baselines3 import SAC

        sac = config.sac
        return SAC(
            "CnnPolicy",
            venv,
            learning_rate=sac.learning_rate,
            buffer_size=sac.buffer_size,
            learning_starts=sac.learning_starts,
            batch_size=sac.batch_size,
            tau=sac.tau,
            gamma=sac.gamma,
            train_freq=sac.train_freq,
            gradient_steps=sac.gradient_steps,
            ent_coef=sac.ent_coef,
            policy_kwargs={
                **policy_kwargs_for(config),
                "share_features_extractor": sac.share_features,
            },
            tensorboard_log=str(run_dir / "tb"),
            seed=config.seed,
            device="cpu",
            verbose=0,
        )
    from stable_baselines3 import PPO

    from privnav.policies import COMMAND_POLICY_CLASSES, POLICY_CLASSES

    ppo: PPOConfig = config.ppo
    classes = COMMAND_POLICY_CLASSES if config.task == "network" else POLICY_CLASSES
    return PPO(
        classes[ppo.action],
        venv,
        n_steps=ppo.n_steps // config.n_envs,
        batch_size=ppo.batch_size,
        n_epochs=ppo.n_epochs,
        gamma=ppo.gamma,
        gae_lambda=ppo.gae_lambda,
        ent_coef=ppo.ent_coef,
        vf_coef=ppo.vf_coef,
        max_grad_norm=ppo.max_grad_norm,
        target_kl=ppo.target_kl,
        use_sde=ppo.use_sde,
        sde_sample_freq=ppo.sde_sample_freq,
        policy_kwargs={
            **policy_kwargs_for(config),
            "log_std_init": ppo.log_std_init,
            "share_features_extractor": ppo.share_features,
        },
        tensorboard_log=str(run_dir / "tb"),
        seed=config.seed,
        device="cpu",
        verbose=0,
        **_ppo_schedules(ppo),
    )


def warm_up_value(model: Any, steps: int, callbacks: list[Any]) -> dict[str, float]:
    """Fit the value head of ``model`` (a PPO model holding a loaded policy) to the returns of
    ``steps`` env steps that policy drives, leaving every policy weight as it is.

    The rollouts are PPO's own (``collect_rollouts``: sampled actions, GAE returns, bootstrapped
    from the value estimates, refitted for ``n_epochs`` per rollout), and they count as the run's
    env steps; only ``value_net`` is optimised, on features the policy shares. Returns the value
    loss before and after (the mean squared error over the last rollout).
    """
    import torch
    from torch.nn import functional

    policy = model.policy
    head = policy.value_net.parameters()
    optimizer = torch.optim.Adam(head, lr=model.lr_schedule(1.0))
    total, callback = model._setup_learn(steps, callbacks, False, "warmup", False)
    callback.on_training_start(locals(), globals())
    first: float | None = None
    while model.num_timesteps < total:
        model.collect_rollouts(model.env, callback, model.rollout_buffer, model.n_steps)
        losses: list[float] = []  # this rollout's
        for _ in range(model.n_epochs):
            for batch in model.rollout_buffer.get(model.batch_size):
                with torch.no_grad():
                    features = policy.extract_features(batch.observations)
                    if isinstance(features, tuple):  # separate actor and critic extractors
                        features = features[1]
                    latent = policy.mlp_extractor.forward_critic(features)
                values = policy.value_net(latent).flatten()
                loss = functional.mse_loss(values, batch.returns)
                optimizer.zero_grad()
                loss.backward()
                optimizer.step()
                losses.append(loss.item())
        first = losses[0] if first is None else first
    result = {"value_loss_first": float(first or 0.0), "value_loss_last": float(np.mean(losses))}
    logger.info("value warm-up over %d steps: loss %.3f -> %.3f", steps, *result.values())
    return result


def check_init_from(config: TrainConfig) -> Path:
    """The run folder ``config.init_from``, checked against this run before anything is made.

    Raises:
        FileNotFoundError: ``init_from`` is not a run folder.
        ValueError: its observation, feature extractor, action parameterisation or feature
            sharing differs from this run's.
    """
    source = Path(str(config.init_from))
    if not holds_run(source):
        raise FileNotFoundError(
            f"TrainConfig: init_from={str(source)!r} is not a run folder (no config.yaml)"
        )
    other = load_run_config(source)
    if (observation_shape(other), other.features) != (observation_shape(config), config.features):
        raise ValueError(
            f"TrainConfig: init_from={str(source)!r} has observation {observation_shape(other)} "
            f"and features {other.features!r}; this run has {observation_shape(config)} and "
            f"{config.features!r}"
        )
    if other.ppo.action != config.ppo.action:
        raise ValueError(
            f"TrainConfig: init_from={str(source)!r} has ppo.action={other.ppo.action!r}; this "
            f"run has {config.ppo.action!r} (the same weights would mean other actions)"
        )
    if other.ppo.share_features != config.ppo.share_features:
        raise ValueError(
            f"TrainConfig: init_from={str(source)!r} has ppo.share_features="
            f"{other.ppo.share_features!r}; this run has {config.ppo.share_features!r} (its "
            "weights hold a different set of feature extractors)"
        )
    return source


def load_init_weights(model: Any, config: TrainConfig) -> None:
    """Copy the policy weights of run ``config.init_from`` into ``model`` (a new run's).

    Raises:
        FileNotFoundError: ``init_from`` is not a run folder or holds no model.
        ValueError: its observation or feature extractor differs from this run's.
    """
    source = check_init_from(config)
    model.policy.load_state_dict(load_model(source).policy.state_dict())
    logger.info("policy weights from %s", source)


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
        if config.init_from is not None:
            check_init_from(config)
        create_run(run_dir, config, command)  # RunExistsError if it holds anything
    for sub in ("checkpoints", "monitor", "tb"):
        (run_dir / sub).mkdir(exist_ok=True)

    torch.set_num_threads(config.torch_threads)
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
    checkpoint = None
    if resume:  # DAgger: only where its dataset was saved up to the same step
        from privnav.dagger import saved_round_steps

        checkpoint = latest_checkpoint(run_dir, saved_round_steps(run_dir) if dagger else None)
    if checkpoint is None:
        for name in ("episodes.csv", "positions.csv"):
            (run_dir / name).unlink(missing_ok=True)
        model = _new_model(config, venv, run_dir)
        if config.init_from is not None:
            load_init_weights(model, config)
        elif dagger:
            with torch.no_grad():
                model.policy.log_std.fill_(config.dagger.log_std)
        done_before = 0
    else:
        path, done_before = checkpoint
        logger.info("resuming %s from %s", run_dir, path.name)
        truncate_rows(run_dir / "episodes.csv", EPISODE_FIELDS, done_before)
        truncate_rows(run_dir / "positions.csv", POSITION_FIELDS, done_before)
        model = algo_class(config.algo).load(
            path, env=venv, device="cpu", tensorboard_log=str(run_dir / "tb")
        )
        model.set_random_seed(config.seed + done_before)
        buffer = replay_buffer_path(run_dir, done_before)
        if config.algo == "sac" and buffer.is_file():
            model.load_replay_buffer(buffer)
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
        from privnav.validation import BestModelKeeper

        keeper = BestModelKeeper(run_dir, config)
    remaining = config.total_steps - model.num_timesteps
    logger.info(
        "training %s (%s, seed %d) for %d more steps in %s",
        config.hash,
        config.algo,
        config.seed,
        max(remaining, 0),
        run_dir,
    )
    try:
        if remaining > 0 and dagger:
            from privnav.dagger import train_dagger

            callback.init_callback(model)
            train_dagger(config, run_dir, model, list(envs.envs), callback, keeper, done_before)  # type: ignore[attr-defined]
        elif remaining > 0:
            from privnav.callbacks import ValidationCallback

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
                "algo": config.algo,
            },
        )
        if dagger:
            from privnav.dagger import remove_dataset

            remove_dataset(run_dir)
        for buffer in (run_dir / "checkpoints").glob("replay_*_steps.pkl"):
            buffer.unlink()  # it exists only to resume
    finally:
        venv.close()
        if keeper is not None:
            keeper.close()
    return run_dir


__all__ = [
    "PPOConfig",
    "RunExistsError",
    "TrainConfig",
    "load_init_weights",
    "policy_kwargs_for",
    "train",
]
