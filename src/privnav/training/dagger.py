"""DAgger: imitation of the privileged expert, the second trainer of ``privnav train``.

The student is the same SB3 ``CnnPolicy`` PPO trains (kept inside a PPO model, so ``model.zip``
loads, evaluates, exports and fine-tunes like any PPO run's). Each round it drives the envs (a
per-step mixture with the expert: the expert's action with probability ``beta ** round``), the
pure-pursuit expert labels every visited state from the ground-truth pose the env keeps (never
from the camera), the states' **hashes** and labels join the dataset, and the policy's action
mean is regressed on the labels (:class:`~privnav.training.train_config.DaggerConfig`).

Resuming: every round ends with a checkpoint and that round's data in ``dagger/``; a resumed run
reloads both and goes on from the last complete round. The dataset holds only what the policy
sees (hashes, or the raw baseline's resized frames) and is deleted once the run has finished.
"""

from __future__ import annotations

import logging
import math
import re
import shutil
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from privnav.training.dagger_data import (
    Dataset,
    Mirror,
    SparseRows,
    add_alternatives,
    add_rows,
    draw_weights,
    stack,
)
from privnav.training.expert import action_mean, expert, expert_states, probe_loss
from privnav.training.runs import append_rows, checkpoint_path, save_model
from privnav.training.train_config import TrainConfig

if TYPE_CHECKING:
    import gymnasium as gym
    from stable_baselines3 import PPO

logger = logging.getLogger(__name__)

DAGGER_FIELDS = (
    "round",
    "timestep",
    "beta",
    "samples",
    "loss",
    "train_rooms_loss",
    "val_rooms_loss",
    "collect_s",
    "update_s",
)
"""Columns of ``dagger.csv``: one row per round (loss: mean squared error of its last updates;
the policy's error on the expert's own states in training rooms and in validation rooms, never
trained on (empty when ``probe_steps`` is 0); seconds spent driving and labelling, and in the
supervised updates)."""


def _tensor(obs: Any) -> Any:
    import torch

    if isinstance(obs, dict):
        return {key: torch.as_tensor(value) for key, value in obs.items()}
    return torch.as_tensor(obs)


def _round_file(run_dir: Path, round_index: int, step: int) -> Path:
    return run_dir / "dagger" / f"round_{round_index:04d}_{step}_steps.npz"


def _saved_rounds(run_dir: Path, up_to_step: int) -> list[tuple[int, int, Path]]:
    found = []
    for path in (run_dir / "dagger").glob("round_*_steps.npz"):
        match = re.fullmatch(r"round_(\d+)_(\d+)_steps\.npz", path.name)
        if match and int(match.group(2)) <= up_to_step:
            found.append((int(match.group(1)), int(match.group(2)), path))
    return sorted(found)


def saved_round_steps(run_dir: Path) -> set[int]:
    """The env steps at which a round's data was saved: where a run resumes with its dataset
    whole (a checkpoint written between two of them, as the training callback may mid-round,
    has no data for the steps since the last)."""
    return {step for _, step, _ in _saved_rounds(run_dir, sys.maxsize)}


def _student_actions(model: PPO, obs: Any, sparse: bool = False) -> NDArray[np.float32]:
    """The policy's actions (its Gaussian's mean) for a stacked batch of observations; with
    ``sparse`` (hashes) read from their non-zero bins where the policy's features allow it
    (:func:`_sparse_action_mean`: the same means to float rounding, ~0.6x the time for the
    navigation recipe's batch of two)."""
    import torch

    from privnav.training.policies import env_actions

    policy = model.policy
    with torch.no_grad():
        mean = None
        if sparse:
            n = len(next(iter(obs.values())) if isinstance(obs, dict) else obs)
            batch = Dataset(n, _observation_shape(policy.observation_space), sparse=True)
            batch.add(obs, np.zeros((n, 2), np.float32))
            mean_of = _sparse_action_mean(policy, batch)
            mean = None if mean_of is None else mean_of(np.arange(n))
        if mean is None:
            mean = action_mean(policy, policy.obs_to_tensor(obs)[0])
    return env_actions(policy, mean.cpu().numpy())


def _observation_shape(space: Any) -> Any:
    """The shape of one observation of ``space`` (a dict of shapes for a Dict space), as
    :class:`~privnav.training.dagger_data.Dataset` takes it."""
    from gymnasium import spaces

    if isinstance(space, spaces.Dict):
        return {key: tuple(sub.shape or ()) for key, sub in space.spaces.items()}
    return tuple(space.shape or ())


def _new_dataset(
    config: TrainConfig, env: gym.Env[Any, Any], run_dir: Path, done_before: int
) -> tuple[Dataset, int]:
    """The run's dataset, with the rounds saved before ``done_before`` back in it, and the index
    of the next round."""
    dagger = config.dagger
    shape = _observation_shape(env.observation_space)
    # counterfactual rows come on top of the env steps (~16 % on road networks): room for half
    # as many again, so that the dataset never grows by a copy; untouched rows of np.zeros cost
    # no memory. A hash is stored sparse (it is ~99 % zeros; raw frames are not)
    headroom = (1.5 if dagger.counterfactual else 1.0) * (2 if dagger.mirror else 1)
    data = Dataset(
        math.ceil(headroom * (config.total_steps + dagger.steps_per_round)),
        shape,
        sparse=config.is_private,
    )
    round_index = 0
    for index, _, path in _saved_rounds(run_dir, done_before):
        with np.load(path) as saved:
            data.add_saved(saved)
        round_index = index + 1
    return data, round_index


class _Drives:
    """The training envs as DAgger drives them: each env's last observation and info, and the
    expert that labels its states."""

    def __init__(
        self, envs: list[gym.Env[Any, Any]], config: TrainConfig, done_before: int
    ) -> None:
        self.envs, self.config = envs, config
        self.observations: list[Any] = []
        self.infos: list[dict[str, Any]] = []
        self.experts: list[Any] = []
        for i, env in enumerate(envs):
            obs, info = env.reset(seed=config.seed * 1000 + i + done_before)
            self.observations.append(obs)
            self.infos.append(info)
            self.experts.append(expert(env, config))

    def labels(self) -> NDArray[np.float32]:
        """The expert's action for every env's state now."""
        return np.stack(
            [e.act(i["pos"], i["yaw"]) for e, i in zip(self.experts, self.infos, strict=True)]
        )

    def step(self, actions: NDArray[np.float32]) -> tuple[list[bool], list[dict[str, Any]]]:
        """Step every env (a finished episode resets, with a new expert)."""
        dones, step_infos = [], []
        for i, env in enumerate(self.envs):
            obs, _, terminated, truncated, info = env.step(actions[i])
            dones.append(terminated or truncated)
            step_infos.append(info)
            if terminated or truncated:
                obs, info = env.reset()
                self.experts[i] = expert(env, self.config)
            self.observations[i], self.infos[i] = obs, info
        return dones, step_infos


def _sparse_action_mean(policy: Any, data: Dataset) -> Any:
    """``mean(batch)``: the action mean of the dataset's rows at ``batch``, the hash read from
    its stored non-zero bins (:meth:`~privnav.training.extractors.CellGridCNN.forward_sparse`:
    the same numbers as densifying the rows, 5-6x faster for the colour grid hash); None where
    the policy's features or the dataset's storage do not allow it."""
    import torch
    from stable_baselines3.common.preprocessing import is_image_space

    from privnav.training.extractors import CellGridCNN
    from privnav.training.policies import CommandCNN

    extractor = policy.pi_features_extractor
    obs = data.obs
    if isinstance(obs, dict):
        store, space = obs.get("hash"), policy.observation_space["hash"]
        fits = isinstance(extractor, CommandCNN) and isinstance(extractor.cnn, CellGridCNN)
    else:
        store, space = obs, policy.observation_space
        fits = isinstance(extractor, CellGridCNN)
    if not fits or not isinstance(store, SparseRows) or not policy.share_features_extractor:
        return None
    divide = 255.0 if policy.normalize_images and is_image_space(space) else 1.0

    def mean(batch: NDArray[np.int64]) -> Any:
        counts, flat, value = store.entries(batch)
        values = torch.as_tensor(value, dtype=torch.float32) / divide  # as SB3 preprocesses
        if isinstance(obs, dict):
            n = int(policy.observation_space["command"].n)
            command = torch.nn.functional.one_hot(torch.as_tensor(obs["command"][batch]), n)
            features = extractor.forward_sparse(counts, flat, values, command)
        else:
            features = extractor.forward_sparse(counts, flat, values)
        return policy.action_net(policy.mlp_extractor.forward_actor(features))

    return mean


def _update(
    policy: Any, optimiser: Any, data: Dataset, config: TrainConfig, rng: Any, new_rows: int
) -> list[float]:
    """``epochs * new_rows / batch_size`` minibatch steps of the action mean's squared error
    against the expert's labels, drawn from the whole dataset; the minibatch losses."""
    import torch

    from privnav.training.policies import policy_targets

    dagger = config.dagger
    losses = []
    policy.set_training_mode(True)
    draw = draw_weights(data, dagger.command_weight, dagger.steer_weight)
    sparse_mean = _sparse_action_mean(policy, data)
    for _ in range(math.ceil(dagger.epochs * new_rows / dagger.batch_size)):
        if draw is None:
            batch = rng.integers(data.size, size=dagger.batch_size)
        else:
            batch = rng.choice(data.size, size=dagger.batch_size, p=draw)
        target = torch.as_tensor(policy_targets(policy, data.actions[batch]))
        if sparse_mean is not None:
            mean = sparse_mean(batch)
        else:
            mean = action_mean(policy, _tensor(data.rows(batch)))
        loss = torch.nn.functional.mse_loss(mean, target)
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
        losses.append(loss.item())
    policy.set_training_mode(False)
    return losses


def _log_round(run_dir: Path, row: dict[str, Any]) -> None:
    append_rows(run_dir / "dagger.csv", DAGGER_FIELDS, [row])
    probes = "".join(
        f", {k} {row[k]:.5f}" for k in ("train_rooms_loss", "val_rooms_loss") if row[k] != ""
    )
    logger.info(
        "DAgger round %d: %d steps, beta %.3f, %d samples, loss %.5f%s",
        row["round"],
        row["timestep"],
        row["beta"],
        row["samples"],
        row["loss"],
        probes,
    )


def train_dagger(
    config: TrainConfig,
    run_dir: Path,
    model: PPO,
    envs: list[gym.Env[Any, Any]],
    callback: Any,
    keeper: Any = None,
    done_before: int = 0,
) -> PPO:
    """Train ``model``'s policy by DAgger until ``config.total_steps`` env steps.

    Args:
        config: the run's settings (``config.dagger``, ``n_envs`` = ``len(envs)``).
        run_dir: the run folder (checkpoints, ``dagger/``, ``dagger.csv``).
        model: a PPO model holding the policy; ``model.num_timesteps`` is kept up to date.
        envs: the training envs (each in a ``Monitor``), driven in this process.
        callback: a :class:`~privnav.training.callbacks.RunLogCallback` initialised on ``model``.
        keeper: a :class:`~privnav.training.validation.BestModelKeeper`, or None.
        done_before: env steps done by the checkpoint ``model`` came from (0: a new run).
    """
    import torch

    dagger = config.dagger
    n_envs = len(envs)
    mirror = Mirror(config) if dagger.mirror else None
    data, round_index = _new_dataset(config, envs[0], run_dir, done_before)
    (run_dir / "dagger").mkdir(exist_ok=True)
    policy = model.policy
    optimiser = torch.optim.Adam(policy.parameters(), lr=dagger.learning_rate)
    rng = np.random.default_rng([config.seed, done_before])
    drives = _Drives(envs, config, done_before)
    sparse = config.is_private  # parsing the hash spec costs ~1 ms: not once a step
    probes = {}
    if dagger.probe_steps and config.task == "loop":
        for split in ("train", "val"):  # seeds of their own: the training envs' are untouched
            probes[split] = expert_states(
                config, split, dagger.probe_rooms, dagger.probe_steps, seed=10_000 + config.seed
            )
    step = done_before
    model.num_timesteps = step
    next_validation = (step // config.val_every + 1) * config.val_every
    callback.on_training_start(locals(), globals())
    while step < config.total_steps:
        beta = dagger.beta**round_index
        per_env = max(1, math.ceil(min(dagger.steps_per_round, config.total_steps - step) / n_envs))
        start, collect_start = data.size, time.time()
        for _ in range(per_env):
            obs_batch = stack(drives.observations)
            labels = drives.labels()
            actions = labels
            if beta < 1.0:
                student = _student_actions(model, obs_batch, sparse=sparse)
                actions = np.where((rng.random(n_envs) < beta)[:, None], labels, student)
            add_rows(data, obs_batch, labels, mirror)
            if dagger.counterfactual:
                add_alternatives(data, drives.experts, drives.observations, drives.infos, mirror)
            dones, step_infos = drives.step(actions)
            step += n_envs
            model.num_timesteps = step
            callback.update_locals({"infos": step_infos, "dones": np.array(dones)})
            callback.on_step()
        update_start = time.time()
        new_rows = (data.size - start) // (2 if mirror else 1)  # mirrors add no steps
        losses = _update(policy, optimiser, data, config, rng, new_rows)
        timing = {
            "collect_s": round(update_start - collect_start, 2),
            "update_s": round(time.time() - update_start, 2),
        }
        np.savez(_round_file(run_dir, round_index, step), **data.saved(start))
        callback.flush()
        save_model(model, checkpoint_path(run_dir, step))
        probe_losses = {
            f"{split}_rooms_loss": round(probe_loss(policy, p), 6) for split, p in probes.items()
        }
        _log_round(
            run_dir,
            {
                "round": round_index,
                "timestep": step,
                "beta": round(beta, 4),
                "samples": data.size,
                "loss": round(float(np.mean(losses[-10:])) if losses else float("nan"), 6),
                "train_rooms_loss": probe_losses.get("train_rooms_loss", ""),
                "val_rooms_loss": probe_losses.get("val_rooms_loss", ""),
                **timing,
            },
        )
        callback.on_rollout_end()
        round_index += 1
        if keeper is not None and (step >= next_validation or step >= config.total_steps):
            keeper(model, step)
            next_validation = (step // config.val_every + 1) * config.val_every
    callback.on_training_end()
    return model


def remove_dataset(run_dir: Path) -> None:
    """Delete a finished run's DAgger dataset (it exists only to resume the run)."""
    shutil.rmtree(run_dir / "dagger", ignore_errors=True)


__all__ = [
    "DAGGER_FIELDS",
    "remove_dataset",
    "saved_round_steps",
    "train_dagger",
]
