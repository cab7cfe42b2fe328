"""Validation as the thesis defines it (§4.5, §5.1.3): one lap from each of K evenly spaced starts.

Each attempt ends after one completed lap, on leaving the track or a collision, or at a time
limit. The verdict is success when every start completes its lap with max |cte| <= 0.2 m and no
collision. The same evaluator runs a trained policy or the privileged expert.
"""

from __future__ import annotations

import dataclasses
import json
import logging
from collections.abc import Callable
from pathlib import Path
from typing import Any, Literal

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from privnav.config import to_mapping
from privnav.envs import ROOM_LOOP_ID, RoomLoopConfig
from privnav.evaluation.policies import Policy, model_policy, one_thread
from privnav.hashes import ImageHash

logger = logging.getLogger(__name__)

"""(observation, info) → action. A learned policy uses only the observation."""

SUCCESS_CTE_M = 0.2
"""Thesis criterion: largest |cte| of a successful lap [m]."""
N_STARTS = 8
"""Validation starts per run (thesis: evenly spaced along the loop)."""
MAX_STEPS = 1500
"""Time limit of one validation attempt [steps] (100 s at 15 Hz)."""

STALL_STEPS = 150
"""An attempt that gains less than :data:`STALL_PROGRESS` of the loop in this many steps (10 s)
has stopped: with a deterministic policy and a still scene its observation, and so its action,
never change again, so it is ended as ``stalled`` instead of idling to the time limit."""
STALL_PROGRESS = 0.005

EndReason = Literal["lap", "off-track", "collision", "time-limit", "stalled"]


@dataclasses.dataclass(frozen=True)
class StartResult:
    """One validation attempt."""

    start: float
    """Arc-length fraction of the loop where the attempt began."""
    lap_completed: bool
    max_abs_cte_m: float
    collisions: int
    hit: str
    """What the car hit ("none" if nothing)."""
    coverage: float
    """Fraction of the loop driven forward, in [0, 1]."""
    lap_time_s: float | None
    steps: int
    end: EndReason
    success: bool
    """Lap completed with max |cte| <= 0.2 m and no collision."""


@dataclasses.dataclass(frozen=True)
class Evaluation:
    """All starts and the verdict."""

    starts: list[StartResult]
    success: bool
    success_cte_m: float
    mean_coverage: float
    laps_completed: int
    trajectories: list[NDArray[np.float64]] = dataclasses.field(repr=False)

    def to_json(self) -> dict[str, Any]:
        return {
            "success": self.success,
            "success_cte_m": self.success_cte_m,
            "n_starts": len(self.starts),
            "laps_completed": self.laps_completed,
            "mean_coverage": round(self.mean_coverage, 4),
            "max_abs_cte_m": round(max(s.max_abs_cte_m for s in self.starts), 4),
            "collisions": sum(s.collisions for s in self.starts),
            "starts": [dataclasses.asdict(s) for s in self.starts],
        }


@dataclasses.dataclass(frozen=True)
class Drive:
    """What happened in one attempt: from a reset until a lap, leaving the lane, a hit or the limit."""

    end: EndReason
    steps: int
    max_abs_cte_m: float
    max_wheel_cte_m: float
    """Largest distance of any wheel from the centreline [m] (NaN unless wheels were tracked)."""
    coverage: float
    hit: str
    path: NDArray[np.float64] = dataclasses.field(repr=False)

    @property
    def lap(self) -> bool:
        return self.end == "lap"

    def success(self, success_cte_m: float = SUCCESS_CTE_M) -> bool:
        """The thesis criterion: a lap, max |cte| <= ``success_cte_m``, no collision."""
        return self.lap and self.max_abs_cte_m <= success_cte_m and self.hit == "none"

    def wheels_inside(self, half_width_m: float) -> bool:
        """The second lane criterion: a lap, no collision, every wheel inside the tape throughout."""
        return self.lap and self.hit == "none" and self.max_wheel_cte_m <= half_width_m


def evaluation_config(
    env_config: RoomLoopConfig, max_steps: int, success_cte_m: float = SUCCESS_CTE_M
) -> RoomLoopConfig:
    """The env an evaluation drives: ``env_config`` with the attempt's time limit, and a lane no
    narrower than the criterion's.

    A run may train in a lane narrower than the thesis criterion (``max_cte_m`` 0.15 m, to keep a
    margin); its evaluation still ends an attempt only where the criterion does, so a lap that
    strays 0.17 m off the path counts as it would for any other run.

    >>> evaluation_config(RoomLoopConfig(max_cte_m=0.15), 1500).max_cte_m
    0.2
    >>> evaluation_config(RoomLoopConfig(), 1500).max_cte_m
    0.4
    """
    return dataclasses.replace(
        env_config, max_steps=max_steps, max_cte_m=max(env_config.max_cte_m, success_cte_m)
    )


def wheel_positions(
    x_m: float, y_m: float, yaw_rad: float, wheelbase_m: float, track_width_m: float
) -> NDArray[np.float64]:
    """``(4, 2)`` contact points of the wheels [m] for the car's centre pose."""
    along = np.array([1.0, 1.0, -1.0, -1.0]) * wheelbase_m / 2
    across = np.array([1.0, -1.0, 1.0, -1.0]) * track_width_m / 2
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    return np.stack([x_m + c * along - s * across, y_m + s * along + c * across], 1)


def drive_attempt(
    env: gym.Env[Any, Any],
    policy: Policy,
    options: dict[str, Any],
    track_wheels: bool = False,
    stall_steps: int | None = None,
    on_step: Callable[[dict[str, Any]], None] | None = None,
) -> Drive:
    """Reset ``env`` with ``options`` and let ``policy`` drive one lap (or until it fails).

    Args:
        track_wheels: also record the largest distance of any wheel from the centreline.
        stall_steps: end as ``stalled`` when the car gains less than :data:`STALL_PROGRESS` of the
            loop in this many steps (None: run to the time limit, as the thesis evaluation).
        on_step: receives each step's ``info`` (e.g. the waypoints a wrapper announces).
    """
    obs, info = env.reset(options=options)
    on_reset = getattr(policy, "on_reset", None)
    if on_reset is not None:  # a privileged policy that needs this episode's room
        on_reset(env)
    room = env.unwrapped
    track, car = room.track, room.scene_config.car  # type: ignore[attr-defined]
    path = [info["pos"]]
    max_cte, max_wheel, best_progress, hit = 0.0, float("nan"), 0.0, "none"
    if track_wheels:
        max_wheel = 0.0
    end: EndReason = "time-limit"
    steps = 0
    progress_marks: list[float] = []
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs, info))
        steps += 1
        if on_step is not None:
            on_step(info)
        path.append(info["pos"])
        progress_marks.append(info["progress"])
        max_cte = max(max_cte, abs(info["cte"]))
        best_progress = max(best_progress, info["progress"])
        if track_wheels:
            x, y = info["pos"]
            wheels = wheel_positions(x, y, info["yaw"], car.wheelbase_m, car.width_m)
            max_wheel = max(max_wheel, *(abs(track.project(*w).cte_m) for w in wheels))
        if info["hit"] != "none":
            hit, end = info["hit"], "collision"
            break
        if info["laps"] >= 1:
            end = "lap"
            break
        if terminated:
            end = "off-track"
            break
        if truncated:
            break
        if (
            stall_steps is not None
            and steps > stall_steps
            and progress_marks[-1] - progress_marks[-1 - stall_steps] < STALL_PROGRESS
        ):
            end = "stalled"
            break
    return Drive(
        end=end,
        steps=steps,
        max_abs_cte_m=max_cte,
        max_wheel_cte_m=max_wheel,
        coverage=min(1.0, max(0.0, best_progress)),
        hit=hit,
        path=np.asarray(path, dtype=np.float64),
    )


def evaluate_policy(
    policy: Policy,
    hash: str | ImageHash | None,
    env_config: RoomLoopConfig,
    n_starts: int = N_STARTS,
    max_steps: int = MAX_STEPS,
    success_cte_m: float = SUCCESS_CTE_M,
) -> Evaluation:
    """Drive ``policy`` from ``n_starts`` evenly spaced starts, one lap each.

    Args:
        policy: maps (observation, info) to an action.
        hash: the camera's hash spec (what the policy observes); None for raw frames.
        env_config: the env the policy was trained in (its room and limits).
        n_starts: starts at arc-length fractions 0, 1/K, ..., (K−1)/K.
        max_steps: time limit of each attempt [steps] (1500 = 100 s at 15 Hz).
        success_cte_m: largest |cte| allowed in a successful lap [m].
    """
    if n_starts < 1:
        raise ValueError(f"evaluate_policy: n_starts must be >= 1; got {n_starts}")
    config = evaluation_config(env_config, max_steps, success_cte_m)
    env = gym.make(ROOM_LOOP_ID, hash=hash, **to_mapping(config))
    dt_s = 1.0 / config.scene_config().camera.fps
    results, trajectories = [], []
    try:
        for k in range(n_starts):
            start = k / n_starts
            drive = drive_attempt(env, policy, {"start": start})
            results.append(
                StartResult(
                    start=start,
                    lap_completed=drive.lap,
                    max_abs_cte_m=round(drive.max_abs_cte_m, 4),
                    collisions=int(drive.hit != "none"),
                    hit=drive.hit,
                    coverage=round(drive.coverage, 4),
                    lap_time_s=round(drive.steps * dt_s, 3) if drive.lap else None,
                    steps=drive.steps,
                    end=drive.end,
                    success=drive.success(success_cte_m),
                )
            )
            trajectories.append(drive.path)
    finally:
        env.close()
    return Evaluation(
        starts=results,
        success=all(r.success for r in results),
        success_cte_m=success_cte_m,
        mean_coverage=float(np.mean([r.coverage for r in results])),
        laps_completed=sum(r.lap_completed for r in results),
        trajectories=trajectories,
    )


def evaluate_returns(
    run_dir: Path, model: Any, config: Any, n_episodes: int, name: str = "eval.json"
) -> dict[str, Any]:
    """A third-party env (laps are a RoomLoop notion): mean episode return of the deterministic
    policy over ``n_episodes`` seeded episodes; writes ``name`` (``eval.json``)."""
    from privnav.training.run_env import make_env

    env = make_env(config)
    returns, lengths = [], []
    try:
        for episode in range(n_episodes):
            obs, _ = env.reset(seed=episode)
            total, steps, done = 0.0, 0, False
            while not done:
                action, _ = model.predict(obs, deterministic=True)
                obs, reward, terminated, truncated, _ = env.step(action)
                total += float(reward)
                steps += 1
                done = terminated or truncated
            returns.append(round(total, 3))
            lengths.append(steps)
    finally:
        env.close()
    report = {
        "run": run_dir.name,
        "hash": config.hash,
        "env_id": config.env_id,
        "n_episodes": n_episodes,
        "mean_return": round(float(np.mean(returns)), 3),
        "returns": returns,
        "lengths": lengths,
    }
    (run_dir / name).write_text(json.dumps(report, indent=2) + "\n")
    logger.info("%s: mean return %.1f over %d episodes", run_dir, report["mean_return"], n_episodes)
    return report


def evaluate_run(
    run_dir: str | Path,
    n_starts: int = N_STARTS,
    max_steps: int = MAX_STEPS,
    checkpoint: int | None = None,
) -> Evaluation:
    """Evaluate a trained run; writes ``eval.json`` and ``validation.png`` into its folder.

    The sensor and the room are rebuilt from the run's ``config.yaml``. With ``checkpoint``
    (env steps) the checkpoint ``checkpoints/model_<steps>_steps.zip`` is evaluated instead of the
    run's result model, into ``eval_<steps>.json``, ``eval_trajectories_<steps>.npz`` and
    ``validation_<steps>.png`` (``eval.json`` stays the result model's; a third-party env's
    returns go to ``eval_<steps>.json`` likewise).
    """
    from privnav.figures.plots import map_figure
    from privnav.sim import map_geometry
    from privnav.training.runs import checkpoint_path, checkpoints, load_model, load_run_config

    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    one_thread()
    suffix, title = "", run_dir.name
    if checkpoint is None:
        model = load_model(run_dir)
    else:
        path = checkpoint_path(run_dir, checkpoint)
        if not path.is_file():
            saved = ", ".join(p.name for _, p in checkpoints(run_dir)) or "no checkpoints"
            raise FileNotFoundError(
                f"evaluate_run: checkpoint={checkpoint} has no {path}; the run holds {saved}"
            )
        model = load_model(run_dir, path)
        suffix, title = f"_{checkpoint}", f"{run_dir.name} at {checkpoint:,} steps"
    if not config.is_room_loop:
        return evaluate_returns(  # type: ignore[return-value]
            run_dir, model, config, n_starts, name=f"eval{suffix}.json"
        )
    evaluation = evaluate_policy(
        model_policy(model), config.hash, config.env, n_starts=n_starts, max_steps=max_steps
    )
    report = {"run": run_dir.name, "hash": config.hash, **evaluation.to_json()}
    if checkpoint is not None:
        report["checkpoint_steps"] = checkpoint
    (run_dir / f"eval{suffix}.json").write_text(json.dumps(report, indent=2) + "\n")
    trajectories = {f"start_{i}": t for i, t in enumerate(evaluation.trajectories)}
    np.savez_compressed(
        run_dir / f"eval_trajectories{suffix}.npz", allow_pickle=False, **trajectories
    )
    fig = map_figure(
        map_geometry(config.env.scene_config()),
        evaluation.trajectories,
        labels=[f"start {r.start:.3f}: {r.end}, cov {r.coverage:.2f}" for r in evaluation.starts],
        title=f"{title}: validation "
        f"({'success' if evaluation.success else 'failure'}, "
        f"{evaluation.laps_completed}/{len(evaluation.starts)} laps)",
    )
    fig.savefig(run_dir / f"validation{suffix}.png", dpi=110)
    logger.info(
        "%s: %d/%d laps, success %s",
        run_dir,
        evaluation.laps_completed,
        n_starts,
        evaluation.success,
    )
    return evaluation
