"""The run-folder contract: what ``runs/<name>/`` holds, and every reader and writer of it.

A run folder holds ``config.yaml`` (the resolved :class:`~privnav.training.train_config.TrainConfig`, the
one source of the run's hash and env), ``command.txt``, ``versions.txt`` (with the git commit),
``monitor/`` (SB3 monitor CSVs), ``tb/`` (TensorBoard), ``checkpoints/model_<steps>_steps.zip``,
``episodes.csv`` and ``positions.csv`` (schemas below), ``progress.json`` (live progress, rewritten
each rollout), ``training.json`` and finally ``model.zip``; after evaluation ``eval.json``,
``eval_trajectories.npz`` and ``validation.png``. A run that validates on the validation rooms
also holds ``validation.csv`` and ``best_model.zip`` (the model its results come from); a DAgger
run ``dagger.csv`` (and ``dagger/``, its dataset, until it finishes); a SAC run its replay
buffer beside its newest checkpoint (``checkpoints/replay_<steps>_steps.pkl``, until it
finishes); a PPO run started from another with a value warm-up ``value_warmup.json``. A run
folder is never overwritten.
"""

from __future__ import annotations

import csv
import json
import os
import platform
import re
import subprocess
import sys
import time
from collections.abc import Collection, Iterable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml
from numpy.typing import NDArray

from privnav.config import from_mapping, to_mapping
from privnav.training.train_config import TrainConfig

if TYPE_CHECKING:
    from stable_baselines3.common.base_class import BaseAlgorithm

EPISODE_FIELDS = (
    "timestep", "env", "reward", "length", "laps", "progress", "max_abs_cte", "hit", "wall_time_s",
)  # fmt: skip
"""Columns of ``episodes.csv``: one row per finished training episode."""
POSITION_FIELDS = ("timestep", "env", "x", "y")
"""Columns of ``positions.csv``: the car's position every few steps, per env."""
_NUMERIC_EPISODE_FIELDS = ("timestep", "env", "reward", "length", "laps", "progress", "max_abs_cte")


class RunExistsError(FileExistsError):
    """The run folder already holds a run and ``resume`` was not asked for."""


# -- creating and recognising runs ---------------------------------------------------------------
def versions() -> str:
    """Versions of privnav and its main dependencies, the platform and the git commit."""
    import gymnasium
    import mujoco
    import stable_baselines3
    import torch

    import privnav

    lines = [
        f"privnav {privnav.__version__}",
        f"python {platform.python_version()}",
        f"numpy {np.__version__}",
        f"gymnasium {gymnasium.__version__}",
        f"mujoco {mujoco.__version__}",
        f"stable-baselines3 {stable_baselines3.__version__}",
        f"torch {torch.__version__}",
        # PPO's floats (and so its episodes) depend on the CPU kernels torch picks: runs
        # reproduce on one kind of machine, not across CPUs with different vector units
        f"torch cpu capability {torch.backends.cpu.get_cpu_capability()}",
        f"platform {platform.platform()}",
    ]
    root = Path(__file__).resolve().parents[2]

    def git(*args: str) -> str:
        return subprocess.run(
            ["git", "-C", str(root), *args], capture_output=True, text=True, timeout=10
        ).stdout.strip()

    try:
        commit, dirty = git("rev-parse", "HEAD"), git("status", "--porcelain")
        lines.append(f"git {commit or 'unknown'}{' (uncommitted changes)' if dirty else ''}")
    except (OSError, subprocess.SubprocessError):
        lines.append("git unknown")
    return "\n".join(lines) + "\n"


def holds_run(run_dir: str | Path) -> bool:
    """True when ``run_dir`` is a privnav run folder (it has ``config.yaml``)."""
    return (Path(run_dir) / "config.yaml").is_file()


def create_run(run_dir: str | Path, config: TrainConfig, command: str | None = None) -> Path:
    """Make a new run folder with its config, command and provenance.

    Raises:
        RunExistsError: the folder holds a run, or anything at all.
    """
    run_dir = Path(run_dir)
    if holds_run(run_dir):
        raise RunExistsError(
            f"{run_dir} already holds a run; pass --resume to continue it, or choose another --out"
        )
    run_dir.mkdir(parents=True, exist_ok=True)
    if any(run_dir.iterdir()):
        raise RunExistsError(f"{run_dir} is not empty; choose another --out")
    (run_dir / "config.yaml").write_text(yaml.safe_dump(to_mapping(config), sort_keys=False))
    (run_dir / "command.txt").write_text((command or " ".join(sys.argv)) + "\n")
    (run_dir / "versions.txt").write_text(versions())
    return run_dir


def load_run_config(run_dir: str | Path) -> TrainConfig:
    """The resolved :class:`TrainConfig` stored in a run folder (its hash, env and PPO settings)."""
    path = Path(run_dir) / "config.yaml"
    if not path.is_file():
        raise FileNotFoundError(f"{run_dir} is not a privnav run folder (no config.yaml)")
    with path.open() as handle:
        return from_mapping(TrainConfig, yaml.safe_load(handle), str(path))


def is_finished(run_dir: str | Path) -> bool:
    """True when the run has written its final ``model.zip`` and ``training.json``."""
    return (Path(run_dir) / "model.zip").is_file() and (Path(run_dir) / "training.json").is_file()


def is_evaluated(run_dir: str | Path) -> bool:
    return (Path(run_dir) / "eval.json").is_file()


def find_runs(root: str | Path) -> list[Path]:
    """The run folders directly inside ``root``, sorted by name.

    Raises:
        FileNotFoundError: ``root`` is not a folder.
        ValueError: it holds no runs.
    """
    root = Path(root)
    if not root.is_dir():
        raise FileNotFoundError(f"no experiment folder {root}")
    runs = sorted(p for p in root.iterdir() if holds_run(p))
    if not runs:
        raise ValueError(f"{root} holds no runs")
    return runs


def default_run_name(config: TrainConfig, parent: str | Path = "runs") -> Path:
    """``runs/<hash name or raw>-s<seed>-<date>-<time>``."""
    label = config.hash.split(":")[0] if config.is_private and config.hash else "raw"
    return Path(parent) / f"{label}-s{config.seed}-{time.strftime('%Y%m%d-%H%M%S')}"


# -- checkpoints and models -----------------------------------------------------------------------
def checkpoint_path(run_dir: Path, step: int) -> Path:
    return run_dir / "checkpoints" / f"model_{step}_steps.zip"


def replay_buffer_path(run_dir: Path, step: int) -> Path:
    """An off-policy run's replay buffer as of its checkpoint at ``step`` (only to resume)."""
    return run_dir / "checkpoints" / f"replay_{step}_steps.pkl"


def save_replay_buffer(model: Any, run_dir: Path, step: int) -> None:
    """Save ``model``'s replay buffer beside its checkpoint at ``step``, atomically, and delete
    the buffers of earlier checkpoints (one buffer is the run's whole memory)."""
    path = replay_buffer_path(run_dir, step)
    tmp = path.with_suffix(".tmp")
    with tmp.open("wb") as file:
        model.save_replay_buffer(file)
    os.replace(tmp, path)
    for old in path.parent.glob("replay_*_steps.pkl"):
        if old != path:
            old.unlink()


def checkpoints(run_dir: str | Path) -> list[tuple[int, Path]]:
    """Every complete checkpoint ``checkpoints/model_<steps>_steps.zip`` as (steps, path), oldest
    first."""
    found = []
    for path in (Path(run_dir) / "checkpoints").glob("model_*_steps.zip"):
        match = re.fullmatch(r"model_(\d+)_steps\.zip", path.name)
        if match:
            found.append((int(match.group(1)), path))
    return sorted(found)


def latest_checkpoint(
    run_dir: str | Path, steps: Collection[int] | None = None
) -> tuple[Path, int] | None:
    """The newest complete checkpoint ``checkpoints/model_<steps>_steps.zip`` and its step;
    with ``steps``, the newest at one of them (DAgger resumes only where a round's data was
    saved too)."""
    found = [(step, path) for step, path in checkpoints(run_dir) if steps is None or step in steps]
    if not found:
        return None
    step, path = found[-1]
    return path, step


def save_model(model: BaseAlgorithm, path: Path) -> None:
    """Save atomically: a reader (or a resume after ``kill -9``) never sees half a zip."""
    tmp = path.with_suffix(".tmp")
    model.save(tmp)
    os.replace(tmp, path)


BEST_MODEL = "best_model.zip"
"""The checkpoint chosen on validation rooms (runs with ``val_rooms``); preferred by load_model."""


def result_model_path(run_dir: str | Path) -> Path:
    """The model a run's results come from: ``best_model.zip`` when the run validated (it is
    chosen on validation rooms), else ``model.zip``."""
    run_dir = Path(run_dir)
    best = run_dir / BEST_MODEL
    return best if best.is_file() and (run_dir / "model.zip").is_file() else run_dir / "model.zip"


MOVED_MODULES = {
    "privnav.policies": "privnav.training.policies",
    "privnav.train": "privnav.training.train",
}
"""Old module names that models saved before the package was grouped pickle their feature
extractors and schedules by (a saved ``policy_kwargs`` names ``privnav.policies``)."""


def resolve_moved_modules() -> None:
    """Let a model saved under an old module name load: alias each old name to its new home."""
    import importlib
    import sys

    for old, new in MOVED_MODULES.items():
        if old not in sys.modules:
            sys.modules[old] = importlib.import_module(new)


def algo_class(algo: str) -> Any:
    """The SB3 class a run of ``algo`` saves: SAC, or PPO (DAgger's policy lives in a PPO
    model)."""
    from stable_baselines3 import PPO, SAC

    return SAC if algo == "sac" else PPO


def load_model(run_dir: str | Path, path: Path | None = None) -> Any:
    """The trained model of a run (the checkpoint ``path``, or :func:`result_model_path`).

    PPO and DAgger runs save a PPO model (DAgger trains the same policy), SAC runs a SAC one."""
    path = path or result_model_path(run_dir)
    if not path.is_file():
        raise FileNotFoundError(f"{run_dir} has no {path.name}: train it first (or resume it)")
    algo = load_run_config(run_dir).algo if holds_run(run_dir) else "ppo"
    resolve_moved_modules()
    return algo_class(algo).load(path, device="cpu")


# -- result files ----------------------------------------------------------------------------------
def write_json(path: Path, data: Mapping[str, Any]) -> None:
    """Write JSON atomically (live files such as ``progress.json`` are read while written)."""
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=2, default=float) + "\n")
    os.replace(tmp, path)


def read_json(run_dir: str | Path, name: str) -> dict[str, Any]:
    """A JSON file of the run (``training.json``, ``eval.json``, ``progress.json``), or {}."""
    path = Path(run_dir) / name
    if not path.is_file():
        return {}
    result: dict[str, Any] = json.loads(path.read_text())
    return result


def append_rows(path: Path, fields: Iterable[str], rows: list[dict[str, Any]]) -> None:
    """Append rows to a CSV of the run, writing the header when the file is new."""
    if not rows:
        return
    new = not path.exists()
    with path.open("a", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(fields))
        if new:
            writer.writeheader()
        writer.writerows(rows)


def truncate_rows(path: Path, fields: Iterable[str], max_timestep: int) -> None:
    """Drop rows logged after ``max_timestep`` (work lost with an interrupted process)."""
    if not path.exists():
        return
    with path.open() as handle:
        rows = list(csv.DictReader(handle))
    kept = [r for r in rows if int(r["timestep"]) <= max_timestep]
    if len(kept) == len(rows):
        return
    tmp = path.with_suffix(".tmp")
    with tmp.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(fields))
        writer.writeheader()
        writer.writerows(kept)
    os.replace(tmp, path)


def _read_columns(path: Path, numeric: Iterable[str]) -> dict[str, NDArray[Any]]:
    with path.open() as handle:
        rows = list(csv.DictReader(handle))
    return {key: np.array([float(r[key]) for r in rows], dtype=np.float64) for key in numeric}


def read_episodes(run_dir: str | Path) -> dict[str, NDArray[Any]]:
    """``episodes.csv`` as columns by name (numeric columns; ``timestep`` as int64)."""
    path = Path(run_dir) / "episodes.csv"
    if not path.exists():
        empty = {key: np.zeros(0) for key in _NUMERIC_EPISODE_FIELDS}
        empty["timestep"] = np.zeros(0, np.int64)
        return empty
    columns = _read_columns(path, _NUMERIC_EPISODE_FIELDS)
    columns["timestep"] = columns["timestep"].astype(np.int64)
    return columns


def read_positions(run_dir: str | Path) -> dict[str, NDArray[Any]]:
    """``positions.csv`` as columns ``timestep`` (int64), ``env``, ``x``, ``y`` [m]."""
    path = Path(run_dir) / "positions.csv"
    if not path.exists():
        return {key: np.zeros(0) for key in POSITION_FIELDS}
    columns = _read_columns(path, POSITION_FIELDS)
    columns["timestep"] = columns["timestep"].astype(np.int64)
    return columns


__all__ = [
    "EPISODE_FIELDS",
    "MOVED_MODULES",
    "POSITION_FIELDS",
    "RunExistsError",
    "append_rows",
    "checkpoint_path",
    "create_run",
    "default_run_name",
    "find_runs",
    "holds_run",
    "is_evaluated",
    "is_finished",
    "latest_checkpoint",
    "load_model",
    "load_run_config",
    "read_episodes",
    "read_json",
    "read_positions",
    "resolve_moved_modules",
    "save_model",
    "truncate_rows",
    "versions",
    "write_json",
]
