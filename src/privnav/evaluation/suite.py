"""The held-out evaluation suite: is a policy's lap a memorised room or a learned skill?

``privnav evaluate RUN --suite heldout`` drives a trained policy under each condition of a
suite and writes ``suite_<name>.json`` and ``suite_<name>.png`` into the run folder. Conditions
(``heldout``): the training room; 20 test rooms never used for training or selection, 4 starts
each; the plain preset; the training room's loop driven the other way (mirrored turns); dim and
bright light; four people walking beside the lane. Every attempt starts at an evenly spaced
point with the training start noise (seeded), and is scored by the thesis criterion (a lap,
max |cte| <= 0.2 m, no collision) and by a second lane criterion (a lap, no collision, every
wheel inside the tape throughout). Rates carry 95 % bootstrap intervals, resampling rooms.
An attempt whose car has stopped (under 0.5 % of the loop in 10 s) ends there as ``stalled``.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from privnav.config import merge, to_mapping
from privnav.envs import RANDOM_ROOMS_ID, ROOM_LOOP_ID, RoomLoopConfig
from privnav.evaluation.evaluate import (
    MAX_STEPS,
    STALL_STEPS,
    SUCCESS_CTE_M,
    Drive,
    drive_attempt,
    evaluation_config,
)
from privnav.evaluation.policies import Policy
from privnav.evaluation.stats import bootstrap_ci

logger = logging.getLogger(__name__)


@dataclasses.dataclass(frozen=True)
class Condition:
    """One way of changing the evaluation env."""

    name: str
    description: str
    change: Callable[[RoomLoopConfig], RoomLoopConfig] = lambda config: config
    """The env config of this condition, from the run's own."""
    rooms: str | None = None
    """A split of ``privnav/RandomRooms-v0`` (``"test"``); None: the (changed) training room."""
    n_rooms: int = 1
    starts_per_room: int = 8
    skip_rooms: int = 0
    """Rooms of the split left out before the ``n_rooms`` driven (those runs select on)."""


def _scene(config: RoomLoopConfig, overrides: Mapping[str, Any]) -> RoomLoopConfig:
    return dataclasses.replace(config, scene=merge(dict(config.scene or {}), overrides))


def _mirrored(config: RoomLoopConfig) -> RoomLoopConfig:
    clockwise = config.scene_config().track.clockwise
    return _scene(config, {"track": {"clockwise": not clockwise}})


def _lit(factor: float) -> Callable[[RoomLoopConfig], RoomLoopConfig]:
    def change(config: RoomLoopConfig) -> RoomLoopConfig:
        return _scene(config, {"light": config.scene_config().light.scaled(factor)})

    return change


HELDOUT: tuple[Condition, ...] = (
    Condition("training room", "the room and loop it trained in"),
    Condition(
        "test rooms",
        "20 rooms of the test split, 4 starts each",
        rooms="test",
        n_rooms=20,
        starts_per_room=4,
    ),
    Condition(
        "plain", "the plain preset (flat colours)", lambda c: dataclasses.replace(c, preset="plain")
    ),
    Condition("mirrored", "the training loop driven the other way round", _mirrored),
    Condition("dim", "headlight at half intensity", _lit(0.5)),
    Condition("bright", "headlight at 1.5x intensity", _lit(1.5)),
    Condition("people", "4 people walking beside the lane", lambda c: _scene(c, {"walkers": 4})),
)

VALIDATION = (
    Condition(
        "validation rooms",
        "16 rooms of the validation split, 2 starts each (rooms 8-23: no run selects on them)",
        rooms="val",
        n_rooms=16,
        skip_rooms=8,
        starts_per_room=2,
    ),
)

SUITES: dict[str, tuple[Condition, ...]] = {
    "heldout": HELDOUT,
    "validation": VALIDATION,
    "quick": tuple(
        dataclasses.replace(c, n_rooms=min(c.n_rooms, 2), starts_per_room=2) for c in HELDOUT
    ),
}
"""Suites by name: ``heldout`` (the full one: the test), ``validation`` (validation rooms that
training never selects on, ``val_rooms`` <= 8: to choose a recipe before the test) and ``quick``
(2 starts, 2 test rooms: for tests)."""


def condition_env(
    condition: Condition,
    hash: str | None,
    config: RoomLoopConfig,
    max_steps: int = MAX_STEPS,
    **env_kwargs: Any,
) -> gym.Env[Any, Any]:
    """The env of a condition: the run's hash and task in the condition's room(s).

    ``env_kwargs`` go to ``gym.make`` (``debug_view=True`` for tests that compare frames).
    """
    changed = evaluation_config(condition.change(config), max_steps)
    if condition.rooms is None:
        return gym.make(ROOM_LOOP_ID, hash=hash, **to_mapping(changed), **env_kwargs)
    return gym.make(
        RANDOM_ROOMS_ID,
        hash=hash,
        rooms=condition.rooms,
        n_rooms=condition.skip_rooms + condition.n_rooms,
        cache_size=1,
        **to_mapping(changed),
        **env_kwargs,
    )


def start_options(
    config: RoomLoopConfig, rng: np.random.Generator, k: int, n: int
) -> dict[str, float]:
    """Reset options of start ``k`` of ``n`` evenly spaced, with the task's start noise."""
    return {
        "start": k / n,
        "lateral_m": float(rng.uniform(-1, 1)) * config.start_lateral_noise_m,
        "heading_deg": float(rng.uniform(-1, 1)) * config.start_heading_noise_deg,
    }


def _attempt_json(room: int, start: float, drive: Drive, half_width_m: float) -> dict[str, Any]:
    return {
        "room": room,
        "start": round(start, 4),
        "end": drive.end,
        "steps": drive.steps,
        "coverage": round(drive.coverage, 4),
        "max_abs_cte_m": round(drive.max_abs_cte_m, 4),
        "max_wheel_cte_m": round(drive.max_wheel_cte_m, 4),
        "half_width_m": round(half_width_m, 4),
        "hit": drive.hit,
        "success": drive.success(SUCCESS_CTE_M),
        "wheels_inside": drive.wheels_inside(half_width_m),
    }


def summarise(attempts: list[dict[str, Any]], seed: int = 0) -> dict[str, Any]:
    """Rates with 95 % bootstrap intervals over rooms (attempts when there is one room)."""
    rooms = [a["room"] for a in attempts]
    groups = rooms if len(set(rooms)) > 1 else None
    return {
        "n_attempts": len(attempts),
        "n_rooms": len(set(rooms)),
        "success": bootstrap_ci([a["success"] for a in attempts], groups, seed=seed).to_json(),
        "wheels_inside": bootstrap_ci(
            [a["wheels_inside"] for a in attempts], groups, seed=seed
        ).to_json(),
        "laps": sum(a["end"] == "lap" for a in attempts),
        "mean_coverage": round(float(np.mean([a["coverage"] for a in attempts])), 4),
    }


def evaluate_suite_policy(
    policy: Policy,
    hash: str | None,
    config: RoomLoopConfig,
    suite: str = "heldout",
    max_steps: int = MAX_STEPS,
    seed: int = 0,
) -> dict[str, Any]:
    """Drive ``policy`` under every condition of ``suite``; returns the results (JSON-ready)."""
    if suite not in SUITES:
        raise ValueError(
            f"evaluate_suite: unknown suite {suite!r}; valid suites: {', '.join(SUITES)}"
        )
    start_s = time.time()
    results = []
    for index, condition in enumerate(SUITES[suite]):
        env = condition_env(condition, hash, config, max_steps)
        room_env = env.unwrapped
        skip = condition.skip_rooms
        rooms = getattr(room_env, "room_ids", [None])[skip : skip + condition.n_rooms]
        attempts = []
        try:
            for room in rooms:
                for k in range(condition.starts_per_room):
                    rng = np.random.default_rng([seed, index, k, room or 0])
                    options: dict[str, Any] = start_options(
                        config, rng, k, condition.starts_per_room
                    )
                    if room is not None:
                        options["room"] = room
                    drive = drive_attempt(
                        env, policy, options, track_wheels=True, stall_steps=STALL_STEPS
                    )
                    half = room_env.track.half_width_m  # type: ignore[attr-defined]
                    attempts.append(_attempt_json(room or 0, options["start"], drive, half))
        finally:
            env.close()
        summary = summarise(attempts, seed)
        logger.info(
            "%s: success %.2f [%.2f, %.2f], %d/%d laps",
            condition.name,
            summary["success"]["estimate"],
            summary["success"]["low"],
            summary["success"]["high"],
            summary["laps"],
            summary["n_attempts"],
        )
        results.append(
            {
                "name": condition.name,
                "description": condition.description,
                **summary,
                "attempts": attempts,
            }
        )
    return {
        "suite": suite,
        "hash": hash,
        "success_cte_m": SUCCESS_CTE_M,
        "max_steps": max_steps,
        "conditions": results,
        "wall_time_s": round(time.time() - start_s, 1),
    }


def evaluate_suite(
    run_dir: str | Path, suite: str = "heldout", max_steps: int = MAX_STEPS
) -> dict[str, Any]:
    """Run a suite on a trained run, or on a lane driver (``privnav driver`` of ``task: loop``
    runs: its members driven as one, by its settings); writes ``suite_<suite>.json`` and
    ``.png`` into its folder."""
    from privnav.driver import is_driver, load_driver
    from privnav.evaluation.policies import model_policy, one_thread
    from privnav.figures.plots import suite_figure
    from privnav.training.runs import load_model, load_run_config, write_json

    run_dir = Path(run_dir)
    driver = load_driver(run_dir) if is_driver(run_dir) else None
    members = driver.members if driver is not None else (run_dir,)
    configs = [load_run_config(member) for member in members]
    config = configs[0]
    if driver is not None and config.task != "loop":
        raise ValueError(
            f"evaluate_suite: {run_dir} is a driver of task {config.task!r} runs; the suites "
            "drive the loop, so they take lane drivers (task: loop): navigation drivers are "
            "measured on routes (benchmarks/navigation.py)"
        )
    for member, member_config in zip(members, configs, strict=True):
        chose_on = member_config.val_rooms
        for condition in SUITES.get(suite, ()):
            if condition.rooms == "val" and chose_on > condition.skip_rooms:
                raise ValueError(
                    f"evaluate_suite: {member.name} selected its model on val_rooms={chose_on} "
                    f"validation rooms; suite {suite!r} drives validation rooms from room "
                    f"{condition.skip_rooms} on, so it would score rooms the run chose on"
                )
    one_thread()
    extra: dict[str, Any] = {}
    if driver is None:
        policy = model_policy(load_model(run_dir))
    else:
        from privnav.navigation.drivers import driver_policy
        from privnav.training.dagger_data import Mirror

        settings = driver.settings
        policy = driver_policy(
            [load_model(m) for m in members],
            Mirror(config) if settings.symmetric else None,
            settings.steer_gain,
        )
        extra = {
            "driver": {
                "members": [m.name for m in members],
                "symmetric": settings.symmetric,
                "steer_gain": settings.steer_gain,
            }
        }
    result = evaluate_suite_policy(policy, config.hash, config.env, suite, max_steps)
    result = {"run": run_dir.name, **extra, **result}
    write_json(run_dir / f"suite_{suite}.json", result)
    suite_figure(result).savefig(run_dir / f"suite_{suite}.png", dpi=110)
    return result


__all__ = [
    "HELDOUT",
    "SUITES",
    "Condition",
    "condition_env",
    "evaluate_suite",
    "evaluate_suite_policy",
    "summarise",
]


def mirror_check(specs: list[str], n_frames: int = 32, preset: str = "default") -> dict[str, float]:
    """For each hash, the fraction of camera frames along the loop it cannot tell from their mirror.

    Frames are taken at ``n_frames`` evenly spaced points of the ``preset`` room's loop (the
    debug view of the simulated camera; nothing is written), mirrored left-right, and both
    encoded: 1.0 means the hash is blind to the turn direction on every frame.
    """
    from privnav.hashes import mirror_identical_fraction
    from privnav.sim import make_scene
    from privnav.sim.world import RoomSim

    sim = RoomSim(make_scene(preset))
    try:
        frames = []
        for k in range(n_frames):
            sim.set_car_pose(*sim.track.pose_at(k / n_frames * sim.track.length_m))
            frames.append(sim.render_camera())
    finally:
        sim.close()
    rgb = np.stack(frames)  # every hash takes the camera's RGB (a grey one its luma)
    return {spec: mirror_identical_fraction(spec, rgb) for spec in specs}
