"""DAgger: imitation of the privileged expert, the second trainer of ``privnav train``.

The student is the same SB3 ``CnnPolicy`` PPO trains (kept inside a PPO model, so ``model.zip``
loads, evaluates, exports and fine-tunes like any PPO run's). Each round it drives the envs (a
per-step mixture with the expert: the expert's action with probability ``beta ** round``), the
pure-pursuit expert labels every visited state from the ground-truth pose the env keeps (never
from the camera), the states' **hashes** and labels join the dataset, and the policy's action
mean is regressed on the labels (:class:`~privnav.train_config.DaggerConfig`).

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

from privnav.runs import append_rows, checkpoint_path, save_model
from privnav.train_config import TrainConfig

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


def _expert(env: gym.Env[Any, Any], config: TrainConfig) -> Any:
    from privnav.sim import PurePursuitDriver

    room = env.unwrapped
    if hasattr(room, "route_expert"):  # a road network: the expert drives the env's route
        return room.route_expert(config.dagger.expert_lookahead_m, config.dagger.expert_throttle)
    return PurePursuitDriver(
        room.track,  # type: ignore[attr-defined]
        room.scene_config.car,  # type: ignore[attr-defined]
        lookahead_m=config.dagger.expert_lookahead_m,
        throttle=config.dagger.expert_throttle,
    )


def _with_room(array: NDArray[Any], needed: int) -> NDArray[Any]:
    """``array``, or a copy at least twice as long when it holds fewer than ``needed`` entries."""
    if needed <= len(array):
        return array
    grown = np.zeros(max(needed, 2 * len(array)), array.dtype)
    grown[: len(array)] = array
    return grown


class SparseRows:
    """uint8 rows of one shape, kept as their non-zero entries: (flat index, value) pairs and
    each row's offset into them.

    A hash is mostly zeros (the navigation recipe's colour hash on road networks: 0.6 % of its 126 x 32 x
    32 bins are non-zero), so a row costs 5 bytes per non-zero bin instead of 1 byte per bin.
    Indexing (an int, a slice or an int array) returns dense rows.
    """

    def __init__(self, shape: tuple[int, ...]) -> None:
        self.shape = shape
        self._bins = math.prod(shape)
        if self._bins > np.iinfo(np.uint32).max:
            raise ValueError(f"SparseRows: shape must hold < 2**32 bins; got {shape}")
        self._index = np.zeros(1024, np.uint32)
        self._value = np.zeros(1024, np.uint8)
        self._offsets = np.zeros(1024, np.int64)
        self.rows = 0

    def __len__(self) -> int:
        return self.rows

    @property
    def nbytes(self) -> int:
        """Bytes held by the stored entries (not the arrays' spare room)."""
        return int(self._offsets[self.rows]) * 5 + 8 * (self.rows + 1)

    def append(self, rows: NDArray[np.uint8] | SparseRows) -> None:
        """Append rows: dense, shape ``(n, *shape)``, or another :class:`SparseRows`'s."""
        if isinstance(rows, SparseRows):
            if rows.shape != self.shape:
                raise ValueError(f"SparseRows.append: rows of {rows.shape}, not {self.shape}")
            other = rows.saved(0)
            self._extend(other["index"], other["value"], other["counts"])
            return
        if rows.shape[1:] != self.shape:
            raise ValueError(
                f"SparseRows.append: rows must be (n, *{self.shape}); got {rows.shape}"
            )
        flat = np.ascontiguousarray(rows, np.uint8).reshape(-1)
        if len(flat) % 8 == 0:  # 8 bins at a time: most words are 0 (4x faster than np.nonzero)
            words = np.flatnonzero(flat.view(np.uint64))
            candidates = (words[:, None] * 8 + np.arange(8)).reshape(-1)
            positions = candidates[flat[candidates] != 0]
        else:
            positions = np.flatnonzero(flat)
        row, column = np.divmod(positions, self._bins)
        self._extend(
            column.astype(np.uint32), flat[positions], np.bincount(row, minlength=len(rows))
        )

    def _extend(self, index: NDArray[Any], value: NDArray[Any], counts: NDArray[Any]) -> None:
        end, n = int(self._offsets[self.rows]), len(counts)
        self._index = _with_room(self._index, end + len(index))
        self._value = _with_room(self._value, end + len(index))
        self._offsets = _with_room(self._offsets, self.rows + 1 + n)
        self._index[end : end + len(index)] = index
        self._value[end : end + len(index)] = value
        self._offsets[self.rows + 1 : self.rows + 1 + n] = end + np.cumsum(counts)
        self.rows += n

    def __getitem__(self, index: Any) -> NDArray[np.uint8]:
        rows = np.arange(self.rows)[index]
        single = np.ndim(rows) == 0
        rows = np.atleast_1d(rows)
        starts, counts = self._offsets[rows], self._offsets[rows + 1] - self._offsets[rows]
        # the position of every stored entry of every wanted row, in row order
        first = np.repeat(np.cumsum(counts) - counts, counts)
        entries = np.arange(counts.sum()) - first + np.repeat(starts, counts)
        out = np.zeros((len(rows), self._bins), np.uint8)
        out[np.repeat(np.arange(len(rows)), counts), self._index[entries]] = self._value[entries]
        out = out.reshape(len(rows), *self.shape)
        return out[0] if single else out

    def saved(self, start: int) -> dict[str, NDArray[Any]]:
        """The rows from ``start`` as arrays for ``np.savez`` (keys ``index``, ``value``, ``counts``)."""
        begin, end = int(self._offsets[start]), int(self._offsets[self.rows])
        return {
            "index": self._index[begin:end],
            "value": self._value[begin:end],
            "counts": np.diff(self._offsets[start : self.rows + 1]),
        }

    def add_saved(self, index: NDArray[Any], value: NDArray[Any], counts: NDArray[Any]) -> None:
        self._extend(index.astype(np.uint32), value.astype(np.uint8), counts)


class Dataset:
    """The aggregated (observation, expert action) pairs.

    ``shape`` is the observation's shape, or for a dict observation (the road network's hash
    and command) a dict of shapes: ``obs`` is then a dict of arrays too. With ``sparse`` the
    uint8 observations (hashes) are kept as :class:`SparseRows` (the colour hash's 81,920-step
    run: ~0.4 GiB instead of ~11.4 GiB); otherwise every array is preallocated for ``capacity``
    rows, whose untouched pages cost no memory.
    """

    def __init__(
        self,
        capacity: int,
        shape: tuple[int, ...] | dict[str, tuple[int, ...]],
        sparse: bool = False,
    ) -> None:
        shapes = shape if isinstance(shape, dict) else {"": shape}
        self._keys = list(shapes)
        self._obs: dict[str, Any] = {
            key: SparseRows(s)
            if sparse and _dtype(key) is np.uint8
            else np.zeros((capacity, *s), _dtype(key))
            for key, s in shapes.items()
        }
        self.actions = np.zeros((capacity, 2), np.float32)
        self.size = 0

    @property
    def obs(self) -> Any:
        """The observations: arrays, or :class:`SparseRows` (index them for dense rows)."""
        return self._obs[""] if self._keys == [""] else self._obs

    def rows(self, index: Any) -> Any:
        """The observations at ``index`` as dense arrays (or a dict of them)."""
        return (
            self._obs[""][index]
            if self._keys == [""]
            else {k: v[index] for k, v in self._obs.items()}
        )

    def add(self, obs: Any, actions: NDArray[np.float32]) -> None:
        parts = obs if isinstance(obs, dict) else {"": obs}
        n = len(actions)
        if self.size + n > len(self.actions):  # a resumed run's rounds can end past the plan
            grow = max(n, len(self.actions) // 4)
            for key, array in self._obs.items():
                if not isinstance(array, SparseRows):
                    extra = np.zeros((grow, *array.shape[1:]), array.dtype)
                    self._obs[key] = np.concatenate([array, extra])
            self.actions = np.concatenate([self.actions, np.zeros((grow, 2), np.float32)])
        for key in self._keys:
            store, part = self._obs[key], parts[key]
            if isinstance(store, SparseRows):
                store.append(part if isinstance(part, SparseRows) else np.asarray(part))
            else:
                store[self.size : self.size + n] = part[:] if isinstance(part, SparseRows) else part
        self.actions[self.size : self.size + n] = actions
        self.size += n

    def saved(self, start: int) -> dict[str, Any]:
        """``np.savez`` keywords of the rows from ``start`` (a sparse key as three arrays)."""
        saved: dict[str, Any] = {}
        for key, store in self._obs.items():
            name = f"obs{'_' + key if key else ''}"
            if isinstance(store, SparseRows):
                saved |= {f"{name}_sparse_{part}": a for part, a in store.saved(start).items()}
            else:
                saved[name] = store[start : self.size]
        return saved | {"actions": self.actions[start : self.size]}

    def add_saved(self, saved: Any) -> None:
        """Add a round saved by :meth:`saved`, dense or sparse, into this dataset's own store."""
        obs = {}
        for key in self._keys:
            name = f"obs{'_' + key if key else ''}"
            if name in saved:
                obs[key] = saved[name]
            else:
                store = self._obs[key]
                rows = SparseRows(store.shape if isinstance(store, SparseRows) else store.shape[1:])
                rows.add_saved(*(saved[f"{name}_sparse_{p}"] for p in ("index", "value", "counts")))
                obs[key] = rows
        self.add(obs if self._keys != [""] else obs[""], saved["actions"])


def _draw_weights(
    data: Dataset, command_weight: float, steer_weight: float = 0.0
) -> NDArray[np.float64] | None:
    """Minibatch probabilities: the states under a command other than ``follow`` (index 0)
    ``command_weight`` times as likely, and each state's odds times ``1 + steer_weight *
    |steering label|``; None: uniform."""
    obs = data.obs
    commanded = command_weight != 1.0 and isinstance(obs, dict) and "command" in obs
    if not commanded and steer_weight == 0.0:
        return None
    weights = np.ones(data.size)
    if commanded:
        weights = np.where(obs["command"][: data.size] != 0, command_weight, 1.0)
    if steer_weight:
        weights = weights * (1.0 + steer_weight * np.abs(data.actions[: data.size, 0]))
    return weights / weights.sum()


def _add_alternatives(
    data: Dataset,
    experts: list[Any],
    observations: list[Any],
    infos: list[dict[str, Any]],
    mirror: Mirror | None = None,
) -> None:
    """Add each env's observation under every command it could have been given instead, with
    the expert's action for that command (``dagger.counterfactual``; road networks only, whose
    experts are the envs' route experts), and, with ``mirror``, their mirrors too."""
    rows, labels = [], []
    for expert, obs, info in zip(experts, observations, infos, strict=True):
        for command, label in expert.alternatives(info["pos"], info["yaw"]):
            rows.append({**obs, "command": np.int64(command)})
            labels.append(label)
    if rows:
        _add(data, _stack(rows), np.stack(labels), mirror)


def _add(data: Dataset, obs: Any, actions: NDArray[np.float32], mirror: Mirror | None) -> None:
    """Add rows, and with ``mirror`` their mirrors after them."""
    data.add(obs, actions)
    if mirror is not None:
        data.add(mirror.obs(obs), mirror.actions(actions))


class Mirror:
    """The left-right mirror of DAgger's rows (``dagger.mirror``): the observation as the camera
    would hash the mirrored frame, the expert's action for the mirrored world (steering negated)
    and the mirrored command (``left`` and ``right`` swapped)."""

    def __init__(self, config: TrainConfig) -> None:
        from privnav.hashes.symmetry import mirror_channels
        from privnav.sim.network import COMMANDS

        self.channels: NDArray[np.intp] | None = None
        if config.is_private:  # frame_stack hashes side by side along the channels
            one = mirror_channels(config.hash)
            stack = np.arange(config.env.frame_stack)[:, None] * len(one)
            self.channels = (stack + one[None]).ravel()
        swap = list(range(len(COMMANDS)))
        left, right = COMMANDS.index("left"), COMMANDS.index("right")
        swap[left], swap[right] = right, left
        self.commands = np.array(swap, np.int64)

    def _image(self, batch: NDArray[np.uint8]) -> NDArray[np.uint8]:
        if self.channels is None:  # raw frames (B, C, H, W): flip the width
            return np.ascontiguousarray(batch[..., ::-1])
        return np.ascontiguousarray(batch[:, self.channels])

    def obs(self, obs: Any) -> Any:
        """A stacked batch of observations (an array, or a dict with ``hash`` and ``command``),
        mirrored."""
        if not isinstance(obs, dict):
            return self._image(obs)
        out = dict(obs)
        out["hash"] = self._image(obs["hash"])
        if "command" in obs:
            out["command"] = self.commands[np.asarray(obs["command"], np.int64)]
        return out

    @staticmethod
    def actions(actions: NDArray[np.float32]) -> NDArray[np.float32]:
        """Env actions ``(B, 2)`` (steering, throttle) for the mirrored world."""
        out = np.array(actions, np.float32, copy=True)
        out[:, 0] *= -1.0
        return out


def _dtype(key: str) -> type:
    return np.int64 if key == "command" else np.uint8


def _stack(observations: list[Any]) -> Any:
    if isinstance(observations[0], dict):
        return {key: np.stack([o[key] for o in observations]) for key in observations[0]}
    return np.stack(observations)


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


def _action_mean(policy: Any, obs: Any) -> Any:
    """The policy's Gaussian mean (before clipping to the action bounds) for a batch."""
    return policy.get_distribution(obs).distribution.mean


def _student_actions(model: PPO, obs: NDArray[np.uint8]) -> NDArray[np.float32]:
    import torch

    from privnav.policies import env_actions

    with torch.no_grad():
        mean = _action_mean(model.policy, model.policy.obs_to_tensor(obs)[0])
    return env_actions(model.policy, mean.cpu().numpy())


def expert_states(
    config: TrainConfig, split: str, n_rooms: int, steps: int, seed: int
) -> tuple[NDArray[np.uint8], NDArray[np.float32]]:
    """``steps`` states the expert drives, an equal share in each of the first ``n_rooms`` rooms
    of ``split`` (from random starts), with its labels: what the student should do there.

    ``split="train"`` with ``config.rooms == 0`` drives the run's own room.
    """
    import gymnasium as gym

    from privnav.config import to_mapping
    from privnav.envs import RANDOM_ROOMS_ID, ROOM_LOOP_ID
    from privnav.sim.rooms import room_ids

    rooms: list[int | None]
    if split == "train" and not config.rooms:
        env = gym.make(ROOM_LOOP_ID, hash=config.hash, **to_mapping(config.env))
        rooms = [None]
    else:
        n = min(n_rooms, config.rooms) if split == "train" else n_rooms
        env = gym.make(
            RANDOM_ROOMS_ID,
            hash=config.hash,
            rooms=split,
            n_rooms=n,
            distribution=config.room_distribution if split == "train" else None,
            cache_size=n,
            **to_mapping(config.env),
        )
        rooms = list(room_ids(split, n))  # type: ignore[arg-type]
    obs_list: list[NDArray[np.uint8]] = []
    labels: list[NDArray[np.float32]] = []
    per_room = math.ceil(steps / len(rooms))
    try:
        for index, room in enumerate(rooms):
            options = {} if room is None else {"room": room}
            obs, info = env.reset(seed=seed + index, options=options)
            expert = _expert(env, config)
            for _ in range(min(per_room, steps - len(obs_list))):
                label = expert.act(info["pos"], info["yaw"])
                obs_list.append(obs)
                labels.append(label)
                obs, _, terminated, truncated, info = env.step(label)
                if terminated or truncated:
                    obs, info = env.reset(options=options)
                    expert = _expert(env, config)
    finally:
        env.close()
    return np.stack(obs_list), np.asarray(labels, np.float32)


def probe_loss(policy: Any, probe: tuple[NDArray[np.uint8], NDArray[np.float32]]) -> float:
    """The policy's mean squared error (action mean against the expert's labels, in the
    policy's own action space) on a probe."""
    import torch

    from privnav.policies import policy_targets

    obs, labels = probe
    labels = policy_targets(policy, labels)
    with torch.no_grad():
        losses = [
            float(
                torch.nn.functional.mse_loss(
                    _action_mean(policy, torch.as_tensor(obs[i : i + 512])),
                    torch.as_tensor(labels[i : i + 512]),
                    reduction="sum",
                )
            )
            for i in range(0, len(obs), 512)
        ]
    return sum(losses) / (2 * len(obs))  # mean over both action dimensions, as the loss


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
        callback: a :class:`~privnav.callbacks.RunLogCallback` initialised on ``model``.
        keeper: a :class:`~privnav.validation.BestModelKeeper`, or None.
        done_before: env steps done by the checkpoint ``model`` came from (0: a new run).
    """
    import torch

    from privnav.policies import policy_targets

    dagger = config.dagger
    n_envs = len(envs)
    from gymnasium import spaces

    space = envs[0].observation_space
    shape: Any = (
        {key: tuple(sub.shape or ()) for key, sub in space.spaces.items()}
        if isinstance(space, spaces.Dict)
        else tuple(space.shape or ())
    )
    # counterfactual rows come on top of the env steps (~16 % on road networks): room for half
    # as many again, so that the dataset never grows by a copy; untouched rows of np.zeros cost
    # no memory. A hash is stored sparse (it is ~99 % zeros; raw frames are not)
    headroom = (1.5 if dagger.counterfactual else 1.0) * (2 if dagger.mirror else 1)
    mirror = Mirror(config) if dagger.mirror else None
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
    (run_dir / "dagger").mkdir(exist_ok=True)
    policy = model.policy
    optimiser = torch.optim.Adam(policy.parameters(), lr=dagger.learning_rate)
    rng = np.random.default_rng([config.seed, done_before])
    observations, infos, experts = [], [], []
    for i, env in enumerate(envs):
        obs, info = env.reset(seed=config.seed * 1000 + i + done_before)
        observations.append(obs)
        infos.append(info)
        experts.append(_expert(env, config))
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
            obs_batch = _stack(observations)
            labels = np.stack(
                [experts[i].act(infos[i]["pos"], infos[i]["yaw"]) for i in range(n_envs)]
            )
            actions = labels
            if beta < 1.0:
                student = _student_actions(model, obs_batch)
                actions = np.where((rng.random(n_envs) < beta)[:, None], labels, student)
            _add(data, obs_batch, labels, mirror)
            if dagger.counterfactual:
                _add_alternatives(data, experts, observations, infos, mirror)
            dones, step_infos = [], []
            for i, env in enumerate(envs):
                obs, _, terminated, truncated, info = env.step(actions[i])
                dones.append(terminated or truncated)
                step_infos.append(info)
                if terminated or truncated:
                    obs, info = env.reset()
                    experts[i] = _expert(env, config)
                observations[i], infos[i] = obs, info
            step += n_envs
            model.num_timesteps = step
            callback.update_locals({"infos": step_infos, "dones": np.array(dones)})
            callback.on_step()
        losses = []
        update_start = time.time()
        policy.set_training_mode(True)
        draw = _draw_weights(data, dagger.command_weight, dagger.steer_weight)
        new_rows = (data.size - start) // (2 if mirror else 1)  # mirrors add no steps
        for _ in range(math.ceil(dagger.epochs * new_rows / dagger.batch_size)):
            if draw is None:
                batch = rng.integers(data.size, size=dagger.batch_size)
            else:
                batch = rng.choice(data.size, size=dagger.batch_size, p=draw)
            target = torch.as_tensor(policy_targets(policy, data.actions[batch]))
            mean = _action_mean(policy, _tensor(data.rows(batch)))
            loss = torch.nn.functional.mse_loss(mean, target)
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            losses.append(loss.item())
        policy.set_training_mode(False)
        timing = {
            "collect_s": round(update_start - collect_start, 2),
            "update_s": round(time.time() - update_start, 2),
        }
        np.savez(_round_file(run_dir, round_index, step), **data.saved(start))
        callback.flush()
        save_model(model, checkpoint_path(run_dir, step))
        loss_now = float(np.mean(losses[-10:])) if losses else float("nan")
        probe_losses = {
            f"{split}_rooms_loss": round(probe_loss(policy, probe), 6)
            for split, probe in probes.items()
        }
        append_rows(
            run_dir / "dagger.csv",
            DAGGER_FIELDS,
            [
                {
                    "round": round_index,
                    "timestep": step,
                    "beta": round(beta, 4),
                    "samples": data.size,
                    "loss": round(loss_now, 6),
                    "train_rooms_loss": probe_losses.get("train_rooms_loss", ""),
                    "val_rooms_loss": probe_losses.get("val_rooms_loss", ""),
                    **timing,
                }
            ],
        )
        logger.info(
            "DAgger round %d: %d steps, beta %.3f, %d samples, loss %.5f%s",
            round_index,
            step,
            beta,
            data.size,
            loss_now,
            "".join(f", {k} {v:.5f}" for k, v in probe_losses.items()),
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
    "Dataset",
    "Mirror",
    "SparseRows",
    "expert_states",
    "probe_loss",
    "remove_dataset",
    "saved_round_steps",
    "train_dagger",
]
