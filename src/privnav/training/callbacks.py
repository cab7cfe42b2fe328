"""The SB3 callbacks of a run: its logs, live progress and checkpoints; validation-room selection."""

from __future__ import annotations

import time
from collections import deque
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from privnav.training.runs import (
    EPISODE_FIELDS,
    POSITION_FIELDS,
    append_rows,
    checkpoint_path,
    save_model,
    save_replay_buffer,
    write_json,
)

RECENT_EPISODES = 20
"""Episodes in the live "mean reward" of ``progress.json``."""


class RunLogCallback(BaseCallback):
    """Episodes and positions to CSV, ``progress.json`` each rollout, atomic checkpoints (an
    off-policy model's replay buffer saved beside its newest one).

    Args:
        run_dir: the run folder.
        n_envs: envs stepped in parallel (one position track and max |cte| each).
        total_steps: the run's target step count (for progress and ETA).
        checkpoint_every: env steps between checkpoints.
        position_log_every: steps (per env) between logged positions.
        wall_offset_s: training seconds spent before this process (a resumed run).
    """

    def __init__(
        self,
        run_dir: Path,
        n_envs: int,
        total_steps: int,
        checkpoint_every: int,
        position_log_every: int,
        wall_offset_s: float = 0.0,
    ) -> None:
        super().__init__()
        self.run_dir = run_dir
        self.total_steps = total_steps
        self.checkpoint_every = checkpoint_every
        self.position_log_every = position_log_every
        self.wall_offset_s = wall_offset_s
        self.max_cte = np.zeros(n_envs)
        self.episode_rows: list[dict[str, Any]] = []
        self.position_rows: list[dict[str, Any]] = []
        self.recent_rewards: deque[float] = deque(maxlen=RECENT_EPISODES)
        self.next_checkpoint = 0
        self.start_s = time.time()
        self.start_steps = 0

    def _on_training_start(self) -> None:
        interval = self.checkpoint_every
        self.next_checkpoint = (self.num_timesteps // interval + 1) * interval
        self.start_s = time.time()
        self.start_steps = self.num_timesteps

    def _on_step(self) -> bool:
        infos = self.locals["infos"]
        dones = self.locals["dones"]
        step = self.num_timesteps
        log_position = (step // len(infos)) % self.position_log_every == 0
        for i, info in enumerate(infos):
            self.max_cte[i] = max(self.max_cte[i], abs(info.get("cte", 0.0)))
            if log_position and "pos" in info:  # privnav's room; other envs have no position
                x, y = info["pos"]
                self.position_rows.append(
                    {"timestep": step, "env": i, "x": round(x, 4), "y": round(y, 4)}
                )
            if dones[i] and "episode" in info:
                reward = round(float(info["episode"]["r"]), 4)
                self.recent_rewards.append(reward)
                self.episode_rows.append(
                    {
                        "timestep": step,
                        "env": i,
                        "reward": reward,
                        "length": int(info["episode"]["l"]),
                        "laps": info.get("laps", 0),
                        "progress": round(float(info.get("progress", 0.0)), 4),
                        "max_abs_cte": round(float(self.max_cte[i]), 4),
                        "hit": info.get("hit", "none"),
                        "wall_time_s": round(self.wall_offset_s + time.time() - self.start_s, 2),
                    }
                )
                self.max_cte[i] = 0.0
        if step >= self.next_checkpoint:
            self.flush()
            if hasattr(self.model, "replay_buffer"):  # SAC: its memory, to resume with
                save_replay_buffer(self.model, self.run_dir, step)
            save_model(self.model, checkpoint_path(self.run_dir, step))
            self.next_checkpoint += self.checkpoint_every
        return True

    def _on_rollout_end(self) -> None:
        self.flush()
        elapsed = max(time.time() - self.start_s, 1e-9)
        rate = (self.num_timesteps - self.start_steps) / elapsed
        write_json(
            self.run_dir / "progress.json",
            {
                "steps": int(self.num_timesteps),
                "total_steps": self.total_steps,
                "steps_per_s": round(rate, 1),
                "eta_s": round((self.total_steps - self.num_timesteps) / max(rate, 1e-9), 1),
                "mean_reward": (
                    round(float(np.mean(self.recent_rewards)), 2) if self.recent_rewards else None
                ),
                "updated": time.time(),
            },
        )

    def _on_training_end(self) -> None:
        self.flush()

    def flush(self) -> None:
        append_rows(self.run_dir / "episodes.csv", EPISODE_FIELDS, self.episode_rows)
        append_rows(self.run_dir / "positions.csv", POSITION_FIELDS, self.position_rows)
        self.episode_rows.clear()
        self.position_rows.clear()


class ValidationCallback(BaseCallback):
    """Every ``every`` env steps (and at the end), hand the model to a
    :class:`~privnav.training.validation.BestModelKeeper`, which keeps the best as ``best_model.zip``."""

    def __init__(self, keeper: Any, every: int) -> None:
        super().__init__()
        self.keeper = keeper
        self.every = every
        self.next_validation = 0
        self.last_validated = -1

    def _on_training_start(self) -> None:
        self.next_validation = (self.num_timesteps // self.every + 1) * self.every

    def _on_step(self) -> bool:
        if self.num_timesteps >= self.next_validation:
            self._validate()
            self.next_validation += self.every
        return True

    def _on_training_end(self) -> None:
        if self.last_validated != self.num_timesteps:
            self._validate()

    def _validate(self) -> None:
        self.keeper(self.model, self.num_timesteps)
        self.last_validated = self.num_timesteps
