"""DAgger's data: the aggregated (observation, expert action) rows, stored sparse for hashes,
their mirrors, and the weights minibatches are drawn by.

numpy only (no torch, no MuJoCo): a round's rows are added here, saved with the round, and read
back when a run resumes (:mod:`privnav.training.dagger`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.training.train_config import TrainConfig


def _dtype(key: str) -> type:
    return np.int64 if key == "command" else np.uint8


def stack(observations: list[Any]) -> Any:
    if isinstance(observations[0], dict):
        return {key: np.stack([o[key] for o in observations]) for key in observations[0]}
    return np.stack(observations)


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

    def entries(
        self, index: Any
    ) -> tuple[NDArray[np.int64], NDArray[np.uint32], NDArray[np.uint8]]:
        """The rows at ``index`` (an int array or a slice) as their stored entries: each row's
        count of non-zero bins, and every entry's flat index into ``shape`` and value, row by
        row (what a network that reads only the non-zero bins needs; no dense row is made)."""
        rows = np.atleast_1d(np.arange(self.rows)[index])
        starts, counts = self._offsets[rows], self._offsets[rows + 1] - self._offsets[rows]
        # the position of every stored entry of every wanted row, in row order
        first = np.repeat(np.cumsum(counts) - counts, counts)
        entries = np.arange(counts.sum()) - first + np.repeat(starts, counts)
        return counts, self._index[entries], self._value[entries]

    def __getitem__(self, index: Any) -> NDArray[np.uint8]:
        single = np.ndim(np.arange(self.rows)[index]) == 0
        counts, flat, value = self.entries(index)
        out = np.zeros((len(counts), self._bins), np.uint8)
        out[np.repeat(np.arange(len(counts)), counts), flat] = value
        out = out.reshape(len(counts), *self.shape)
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


def draw_weights(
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


def add_alternatives(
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
        add_rows(data, stack(rows), np.stack(labels), mirror)


def add_rows(data: Dataset, obs: Any, actions: NDArray[np.float32], mirror: Mirror | None) -> None:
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


__all__ = [
    "Dataset",
    "Mirror",
    "SparseRows",
    "add_alternatives",
    "add_rows",
    "draw_weights",
    "stack",
]
