"""Choosing a run's result on validation rooms: ``best_model.zip`` and ``validation.csv``.

A run with ``val_rooms > 0`` drives its current policy every ``val_every`` env steps (and once
at the end) from ``val_starts`` evenly spaced starts in each of ``val_rooms`` rooms of the
**validation** split of ``privnav/RandomRooms-v0``: rooms that neither training (train split)
nor the held-out suite (test split) uses. The best policy so far, by success rate (the thesis
criterion), then mean coverage, is saved as ``best_model.zip``; :func:`privnav.training.runs.load_model`
prefers it, so every reported number of such a run comes from a checkpoint chosen here and
measured elsewhere.
"""

from __future__ import annotations

import csv
import logging
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from privnav.config import to_mapping
from privnav.envs import RANDOM_ROOMS_ID
from privnav.evaluation.evaluate import (
    MAX_STEPS,
    STALL_STEPS,
    SUCCESS_CTE_M,
    drive_attempt,
    evaluation_config,
)
from privnav.evaluation.policies import Policy
from privnav.evaluation.suite import start_options
from privnav.training.runs import append_rows, save_model
from privnav.training.train_config import TrainConfig

logger = logging.getLogger(__name__)

VALIDATION_SPLIT = "val"
"""The only split validation drives in."""
VALIDATION_FIELDS = ("timestep", "success", "mean_coverage", "laps", "attempts", "rooms", "best")
"""Columns of ``validation.csv``: one row per validation."""


def validation_env(config: TrainConfig, max_steps: int = MAX_STEPS) -> gym.Env[Any, Any]:
    """``privnav/RandomRooms-v0`` on the validation split, with the run's hash and task."""
    env_config = evaluation_config(config.env, max_steps)
    return gym.make(
        RANDOM_ROOMS_ID,
        hash=config.hash,
        rooms=VALIDATION_SPLIT,
        n_rooms=config.val_rooms,
        cache_size=config.val_rooms,
        **to_mapping(env_config),
    )


def validate_policy(
    policy: Policy, env: gym.Env[Any, Any], starts_per_room: int, seed: int = 0
) -> dict[str, Any]:
    """Drive ``policy`` from evenly spaced starts (training start noise, seeded) in every room of
    ``env`` (a ``RandomRoomsEnv``); returns success rate, mean coverage and the rooms driven."""
    room_env = env.unwrapped
    rooms = list(room_env.room_ids)  # type: ignore[attr-defined]
    task = room_env.config  # type: ignore[attr-defined]
    successes, coverages, laps = [], [], 0
    for room in rooms:
        for k in range(starts_per_room):
            rng = np.random.default_rng([seed, k, room])
            options = {**start_options(task, rng, k, starts_per_room), "room": room}
            drive = drive_attempt(env, policy, options, stall_steps=STALL_STEPS)
            successes.append(drive.success(SUCCESS_CTE_M))
            coverages.append(drive.coverage)
            laps += drive.end == "lap"
    return {
        "success": round(float(np.mean(successes)), 4),
        "mean_coverage": round(float(np.mean(coverages)), 4),
        "laps": laps,
        "attempts": len(successes),
        "rooms": rooms,
    }


class BestModelKeeper:
    """Validates a model on the validation rooms and keeps the best as ``best_model.zip``.

    Args:
        run_dir: the run folder (``validation.csv`` and ``best_model.zip`` go there).
        config: the run's config (hash, task, ``val_rooms``, ``val_starts``).
        max_steps: time limit of each validation attempt.

    A resumed run reads the best score so far back from ``validation.csv``.
    """

    def __init__(self, run_dir: Path, config: TrainConfig, max_steps: int = MAX_STEPS) -> None:
        if config.val_rooms < 1:
            raise ValueError(f"BestModelKeeper: val_rooms must be >= 1; got {config.val_rooms!r}")
        self.run_dir = run_dir
        self.config = config
        self.env = validation_env(config, max_steps)
        self.best: tuple[float, float] | None = None
        path = run_dir / "validation.csv"
        if path.is_file() and (run_dir / "best_model.zip").is_file():
            with path.open() as handle:
                for row in csv.DictReader(handle):
                    score = (float(row["success"]), float(row["mean_coverage"]))
                    self.best = score if self.best is None else max(self.best, score)

    def __call__(self, model: Any, step: int) -> dict[str, Any]:
        """Validate ``model`` (an SB3 model) at ``step``; save it if it is the best so far."""
        from privnav.evaluation.policies import model_policy

        result = validate_policy(model_policy(model), self.env, self.config.val_starts)
        score = (result["success"], result["mean_coverage"])
        best = self.best is None or score >= self.best
        if best:
            self.best = score
            save_model(model, self.run_dir / "best_model.zip")
        row = {**result, "timestep": step, "rooms": len(result["rooms"]), "best": int(best)}
        append_rows(self.run_dir / "validation.csv", VALIDATION_FIELDS, [row])
        logger.info(
            "validation at %d steps: success %.2f, coverage %.2f over %d attempts%s",
            step,
            result["success"],
            result["mean_coverage"],
            result["attempts"],
            " (best so far)" if best else "",
        )
        return {**result, "best": best}

    def close(self) -> None:
        self.env.close()


__all__ = [
    "VALIDATION_FIELDS",
    "VALIDATION_SPLIT",
    "BestModelKeeper",
    "validate_policy",
    "validation_env",
]
