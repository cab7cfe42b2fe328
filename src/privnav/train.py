"""PPO training from hashes (or raw frames) on ``privnav/RoomLoop-v0``, with resumable runs.

A run folder ``runs/<name>/`` holds ``config.yaml`` (resolved), ``command.txt``,
``versions.txt`` (with the git commit), ``monitor/`` (SB3 monitor CSVs), ``tb/`` (TensorBoard),
``checkpoints/``, ``episodes.csv`` and ``positions.csv`` (for the figures), ``training.json``
and finally ``model.zip``. A run folder is never overwritten: ``resume=True`` continues it from
its last checkpoint, losing at most one checkpoint interval even after ``kill -9``.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import logging
import os
import platform
import re
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml

from privnav.config import ConfigError, from_mapping, to_mapping
from privnav.envs import RoomLoopConfig
from privnav.hashes import make_hash

logger = logging.getLogger(__name__)

ENV_ID = "privnav/RoomLoop-v0"
VEC_ENVS = ("subproc", "dummy")
FEATURES = ("nature", "cifar")
EPISODE_FIELDS = [
    "timestep", "env", "reward", "length", "laps", "progress", "max_abs_cte", "hit", "wall_time_s",
]  # fmt: skip
POSITION_FIELDS = ["timestep", "env", "x", "y"]


class RunExistsError(FileExistsError):
    """The run folder already holds a run and ``resume`` was not asked for."""


@dataclasses.dataclass(frozen=True)
class PPOConfig:
    """PPO hyperparameters, named as in Stable-Baselines3; defaults are SB3's (as the thesis)."""

    n_steps: int = 2048
    """Env steps per policy update, summed over all envs (thesis: 2048)."""
    batch_size: int = 64
    """Minibatch size."""
    n_epochs: int = 10
    """Passes over each rollout."""
    learning_rate: float = 3e-4
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5

    def __post_init__(self) -> None:
        for key in ("n_steps", "batch_size", "n_epochs"):
            if getattr(self, key) < 1:
                raise ValueError(f"PPOConfig: {key} must be >= 1; got {getattr(self, key)!r}")
        if not self.learning_rate > 0:
            raise ValueError(f"PPOConfig: learning_rate must be > 0; got {self.learning_rate!r}")


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """One training run."""

    hash: str | None = "hline"
    """Hash spec of the camera, or null / "none" for raw grey frames."""
    total_steps: int = 75_000
    """Env steps to train for (thesis: 75,000)."""
    seed: int = 0
    """Seeds PPO, the envs' random starts and torch."""
    n_envs: int = 2
    """Envs stepped in parallel."""
    vec_env: str = "subproc"
    """"subproc" (one process per env) or "dummy" (all in this process)."""
    features: str = "nature"
    """CNN feature extractor: "nature" (NatureCNN, inputs >= 36x36) or "cifar" (the thesis's)."""
    torch_threads: int = 1
    """Threads for the PPO update."""
    checkpoint_every: int = 10_000
    """Env steps between checkpoints."""
    position_log_every: int = 5
    """Steps between logged positions of each env (for the positions-visited figure)."""
    env: dict[str, Any] = dataclasses.field(default_factory=dict)
    """RoomLoopConfig fields (except hash): preset, scene, max_cte_m, reward, max_steps, ..."""
    ppo: PPOConfig = dataclasses.field(default_factory=PPOConfig)

    def __post_init__(self) -> None:
        make_hash(self.hash)  # fails with the valid names and keys
        if self.total_steps < 1 or self.n_envs < 1 or self.checkpoint_every < 1:
            raise ValueError(
                "TrainConfig: total_steps, n_envs and checkpoint_every must be >= 1; got "
                f"{self.total_steps}, {self.n_envs}, {self.checkpoint_every}"
            )
        if self.vec_env not in VEC_ENVS:
            raise ValueError(
                f"TrainConfig: vec_env must be one of {VEC_ENVS}; got {self.vec_env!r}"
            )
        if self.features not in FEATURES:
            raise ValueError(
                f"TrainConfig: features must be one of {FEATURES}; got {self.features!r}"
            )
        if self.ppo.n_steps % self.n_envs:
            raise ValueError(
                f"TrainConfig: ppo.n_steps={self.ppo.n_steps} must be a multiple of n_envs={self.n_envs}"
            )
        if "hash" in self.env:
            raise ValueError(
                "TrainConfig: set the hash with the top-level 'hash' key, not env.hash"
            )
        env_config = self.env_config()  # validates the env keys against RoomLoopConfig
        self._check_features(env_config)

    def _check_features(self, env_config: RoomLoopConfig) -> None:
        from gymnasium import spaces

        from privnav.policies import policy_kwargs
        from privnav.sim import make_scene

        camera = make_scene(env_config.preset, env_config.scene).camera
        shape = make_hash(self.hash).output_shape(camera.height_px, camera.width_px)
        policy_kwargs(self.features, spaces.Box(0, 255, shape, dtype=np.uint8))

    def env_config(self) -> RoomLoopConfig:
        """The env's config, as every training and evaluation env is built from it."""
        return from_mapping(RoomLoopConfig, {**self.env, "hash": self.hash_spec}, "TrainConfig.env")

    @property
    def hash_spec(self) -> str:
        """Canonical spec of the camera's encoding (``none:...`` for raw frames)."""
        return make_hash(self.hash).spec


def make_env(env_config: RoomLoopConfig, monitor_file: Path | None = None) -> gym.Env[Any, Any]:
    """The training env: ``privnav/RoomLoop-v0`` from a config, in an SB3 ``Monitor``."""
    from stable_baselines3.common.monitor import Monitor

    env = gym.make(ENV_ID, **to_mapping(env_config))
    return Monitor(
        env,
        filename=str(monitor_file) if monitor_file else None,
        info_keywords=("laps", "progress"),
        override_existing=False,
    )


def _env_factory(
    env_config: RoomLoopConfig, monitor_file: Path | None
) -> Callable[[], gym.Env[Any, Any]]:
    def factory() -> gym.Env[Any, Any]:
        return make_env(env_config, monitor_file)

    return factory


def _versions() -> str:
    import mujoco
    import stable_baselines3
    import torch

    import privnav

    lines = [
        f"privnav {privnav.__version__}",
        f"python {platform.python_version()}",
        f"numpy {np.__version__}",
        f"gymnasium {gym.__version__}",
        f"mujoco {mujoco.__version__}",
        f"stable-baselines3 {stable_baselines3.__version__}",
        f"torch {torch.__version__}",
        f"platform {platform.platform()}",
    ]
    try:
        root = Path(__file__).resolve().parents[2]
        commit = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain"],
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
        lines.append(f"git {commit or 'unknown'}{' (uncommitted changes)' if dirty else ''}")
    except (OSError, subprocess.SubprocessError):
        lines.append("git unknown")
    return "\n".join(lines) + "\n"


def latest_checkpoint(run_dir: Path) -> tuple[Path, int] | None:
    """The newest complete checkpoint ``checkpoints/model_<steps>_steps.zip`` and its step."""
    found = []
    for path in (run_dir / "checkpoints").glob("model_*_steps.zip"):
        match = re.fullmatch(r"model_(\d+)_steps\.zip", path.name)
        if match:
            found.append((int(match.group(1)), path))
    if not found:
        return None
    step, path = max(found)
    return path, step


def _truncate_csv(path: Path, max_timestep: int) -> None:
    """Drop rows logged after ``max_timestep`` (work lost with the interrupted process)."""
    if not path.exists():
        return
    with path.open() as handle:
        rows = list(csv.DictReader(handle))
    kept = [r for r in rows if int(r["timestep"]) <= max_timestep]
    if len(kept) == len(rows):
        return
    fields = EPISODE_FIELDS if path.name == "episodes.csv" else POSITION_FIELDS
    tmp = path.with_suffix(".tmp")
    with tmp.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=fields)
        writer.writeheader()
        writer.writerows(kept)
    os.replace(tmp, path)


def _make_callback(run_dir: Path, config: TrainConfig, start_wall: float) -> Any:
    from stable_baselines3.common.callbacks import BaseCallback

    class RunLog(BaseCallback):
        """Episodes and positions to CSV; atomic checkpoints every ``checkpoint_every`` steps."""

        def __init__(self) -> None:
            super().__init__()
            self.max_cte = np.zeros(config.n_envs)
            self.episode_rows: list[dict[str, Any]] = []
            self.position_rows: list[dict[str, Any]] = []
            self.next_checkpoint = 0

        def _on_training_start(self) -> None:
            interval = config.checkpoint_every
            self.next_checkpoint = (self.num_timesteps // interval + 1) * interval

        def _on_step(self) -> bool:
            infos = self.locals["infos"]
            dones = self.locals["dones"]
            step = self.num_timesteps
            for i, info in enumerate(infos):
                self.max_cte[i] = max(self.max_cte[i], abs(info.get("cte", 0.0)))
                if (step // config.n_envs) % config.position_log_every == 0:
                    x, y = info["pos"]
                    self.position_rows.append(
                        {"timestep": step, "env": i, "x": round(x, 4), "y": round(y, 4)}
                    )
                if dones[i] and "episode" in info:
                    self.episode_rows.append(
                        {
                            "timestep": step,
                            "env": i,
                            "reward": round(float(info["episode"]["r"]), 4),
                            "length": int(info["episode"]["l"]),
                            "laps": info.get("laps", 0),
                            "progress": round(float(info.get("progress", 0.0)), 4),
                            "max_abs_cte": round(float(self.max_cte[i]), 4),
                            "hit": info.get("hit", "none"),
                            "wall_time_s": round(time.time() - start_wall, 2),
                        }
                    )
                    self.max_cte[i] = 0.0
            if step >= self.next_checkpoint:
                self.flush()
                tmp = run_dir / "checkpoints" / f"model_{step}_steps.tmp"
                self.model.save(tmp)
                os.replace(tmp, run_dir / "checkpoints" / f"model_{step}_steps.zip")
                self.next_checkpoint += config.checkpoint_every
            return True

        def _on_rollout_end(self) -> None:
            self.flush()

        def _on_training_end(self) -> None:
            self.flush()

        def flush(self) -> None:
            for name, fields, rows in (
                ("episodes.csv", EPISODE_FIELDS, self.episode_rows),
                ("positions.csv", POSITION_FIELDS, self.position_rows),
            ):
                if not rows:
                    continue
                path = run_dir / name
                new = not path.exists()
                with path.open("a", newline="") as handle:
                    writer = csv.DictWriter(handle, fieldnames=fields)
                    if new:
                        writer.writeheader()
                    writer.writerows(rows)
                rows.clear()

    return RunLog()


def load_run_config(run_dir: str | Path) -> TrainConfig:
    """The resolved :class:`TrainConfig` stored in a run folder."""
    path = Path(run_dir) / "config.yaml"
    if not path.is_file():
        raise FileNotFoundError(f"{run_dir} is not a privnav run folder (no config.yaml)")
    with path.open() as handle:
        return from_mapping(TrainConfig, yaml.safe_load(handle), f"{path}")


def is_finished(run_dir: str | Path) -> bool:
    """True when the run has written its final ``model.zip``."""
    return (Path(run_dir) / "model.zip").is_file() and (Path(run_dir) / "training.json").is_file()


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

    >>> train(TrainConfig(total_steps=64, ppo=PPOConfig(n_steps=64)), "runs/doc")  # doctest: +SKIP
    """
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv

    from privnav.policies import policy_kwargs

    run_dir = Path(out)
    has_run = (run_dir / "config.yaml").is_file()
    if has_run and not resume:
        raise RunExistsError(
            f"{run_dir} already holds a run; pass --resume to continue it, or choose another --out"
        )
    if resume and not has_run:
        raise FileNotFoundError(f"cannot resume {run_dir}: it holds no run (no config.yaml)")
    if resume:
        stored = load_run_config(run_dir)
        if stored != config:
            logger.warning("resuming %s with its stored config (the config given differs)", run_dir)
        config = stored
        if is_finished(run_dir):
            logger.info("%s is already finished", run_dir)
            return run_dir
    else:
        run_dir.mkdir(parents=True, exist_ok=True)
        if any(run_dir.iterdir()):
            raise RunExistsError(f"{run_dir} is not empty; choose another --out")
        (run_dir / "config.yaml").write_text(yaml.safe_dump(to_mapping(config), sort_keys=False))
        (run_dir / "command.txt").write_text((command or " ".join(sys.argv)) + "\n")
        (run_dir / "versions.txt").write_text(_versions())
    for sub in ("checkpoints", "monitor", "tb"):
        (run_dir / sub).mkdir(exist_ok=True)

    torch.set_num_threads(config.torch_threads)
    env_config = config.env_config()
    factories = [
        _env_factory(env_config, run_dir / "monitor" / f"env{i}") for i in range(config.n_envs)
    ]
    venv: VecEnv = (
        SubprocVecEnv(factories)
        if config.vec_env == "subproc" and config.n_envs > 1
        else DummyVecEnv(factories)
    )
    checkpoint = latest_checkpoint(run_dir) if resume else None
    ppo = config.ppo
    if checkpoint is None:
        for name in ("episodes.csv", "positions.csv"):
            (run_dir / name).unlink(missing_ok=True)
        model = PPO(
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
            policy_kwargs=policy_kwargs(config.features, venv.observation_space),
            tensorboard_log=str(run_dir / "tb"),
            seed=config.seed,
            device="cpu",
            verbose=0,
        )
        done_before = 0
    else:
        path, done_before = checkpoint
        logger.info("resuming %s from %s", run_dir, path.name)
        for name in ("episodes.csv", "positions.csv"):
            _truncate_csv(run_dir / name, done_before)
        model = PPO.load(path, env=venv, device="cpu", tensorboard_log=str(run_dir / "tb"))
        model.set_random_seed(config.seed + done_before)
    model.privnav = {"env_id": ENV_ID, "env": to_mapping(env_config), "hash": config.hash_spec}  # type: ignore[attr-defined]
    previous = (
        json.loads((run_dir / "training.json").read_text())
        if (run_dir / "training.json").exists()
        else {}
    )
    start = time.time()
    callback = _make_callback(run_dir, config, start - previous.get("wall_time_s", 0.0))
    remaining = config.total_steps - model.num_timesteps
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
        tmp = run_dir / "model.tmp"
        model.save(tmp)
        os.replace(tmp, run_dir / "model.zip")
        summary = {
            "total_steps": int(model.num_timesteps),
            "wall_time_s": round(wall, 2),
            "steps_per_s": round(
                (model.num_timesteps - done_before) / max(time.time() - start, 1e-9), 1
            ),
            "resumed_from": done_before or None,
            "hash": config.hash_spec,
        }
        (run_dir / "training.json").write_text(json.dumps(summary, indent=2) + "\n")
    finally:
        venv.close()
    return run_dir


def load_model(run_dir: str | Path) -> Any:
    """The trained PPO model of a run, with its ``privnav`` metadata (hash, env config)."""
    from stable_baselines3 import PPO

    path = Path(run_dir) / "model.zip"
    if not path.is_file():
        raise FileNotFoundError(f"{run_dir} has no model.zip: train it first (or resume it)")
    return PPO.load(path, device="cpu")


__all__ = [
    "ConfigError",
    "PPOConfig",
    "RunExistsError",
    "TrainConfig",
    "is_finished",
    "latest_checkpoint",
    "load_model",
    "load_run_config",
    "make_env",
    "train",
]
