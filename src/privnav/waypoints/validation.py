"""The waypoints a trained policy's recogniser announces on each validation lap, against the true
ones (``privnav evaluate RUN --waypoints MAP``)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from privnav.config import to_mapping
from privnav.envs import ROOM_LOOP_ID
from privnav.evaluation.evaluate import (
    MAX_STEPS,
    N_STARTS,
    drive_attempt,
    evaluation_config,
)
from privnav.evaluation.policies import Policy
from privnav.waypoints.mapping import PlaceMap, load_map
from privnav.waypoints.places import loop_distance
from privnav.waypoints.recognise import WaypointInfo, WaypointRecogniser

CORRECT_M = 1.0
"""An announcement is correct when the car is truly within this of the waypoint [m]."""


def announcements(names: list[str | None], s_true: list[float]) -> list[tuple[str, float]]:
    """(waypoint, true arc length) each time the announced name changes to a waypoint.

    >>> announcements([None, "dock", "dock", None, "sofa"], [0.0, 0.1, 0.2, 0.3, 0.4])
    [('dock', 0.1), ('sofa', 0.4)]
    """
    events, previous = [], None
    for name, s in zip(names, s_true, strict=True):
        if name is not None and name != previous:
            events.append((name, s))
        previous = name
    return events


def validation_waypoints(
    policy: Policy,
    hash: str | None,
    env_config: Any,
    place_map: PlaceMap,
    n_starts: int = N_STARTS,
    max_steps: int = MAX_STEPS,
    matcher: str = "sequence",
) -> dict[str, Any]:
    """Drive ``policy`` from ``n_starts`` starts (as validation) with a recogniser beside it."""
    config = evaluation_config(env_config, max_steps)
    env = WaypointInfo(
        gym.make(ROOM_LOOP_ID, hash=hash, **to_mapping(config)),
        WaypointRecogniser(place_map, matcher),
    )
    where = {w.name: w.s_m for w in place_map.waypoints}
    length = place_map.track_length_m
    starts: list[dict[str, Any]] = []
    all_events: list[dict[str, Any]] = []
    try:
        for k in range(n_starts):
            steps: list[dict[str, Any]] = []
            drive = drive_attempt(env, policy, {"start": k / n_starts}, on_step=steps.append)
            s_true = [float(i["s"]) for i in steps]
            s_hat = [float(i["waypoint"]["s_m"]) for i in steps]
            events = [
                {
                    "name": name,
                    "true_s_m": round(s, 3),
                    "waypoint_s_m": round(where[name], 3),
                    "correct": bool(loop_distance(np.array(s), where[name], length) <= CORRECT_M),
                }
                for name, s in announcements([i["waypoint"]["name"] for i in steps], s_true)
            ]
            all_events += events
            error = loop_distance(np.array(s_hat), np.array(s_true), length)
            starts.append(
                {
                    "start": k / n_starts,
                    "end": drive.end,
                    "steps": drive.steps,
                    "median_error_m": round(float(np.median(error)), 3) if len(error) else None,
                    "announced": events,
                    "s_true": s_true,
                    "s_hat": s_hat,
                }
            )
    finally:
        env.close()
    return {
        "hash": place_map.hash,
        "matcher": matcher,
        "announcements": len(all_events),
        "correct": sum(e["correct"] for e in all_events),
        "starts": starts,
    }


def evaluate_run_waypoints(
    run_dir: str | Path,
    map_path: str | Path,
    n_starts: int = N_STARTS,
    max_steps: int = MAX_STEPS,
) -> dict[str, Any]:
    """A trained run's validation laps with waypoint recognition; writes ``waypoints.json``
    (announcements per start, without the per-frame traces) and ``waypoints.png``.

    Raises:
        ValueError: the map was made with another hash, or in another room, than the run's.
    """
    from matplotlib.figure import Figure

    from privnav.evaluation.policies import model_policy
    from privnav.hashes import make_hash
    from privnav.training.runs import load_model, load_run_config

    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    place_map = load_map(map_path)
    if make_hash(place_map.hash).spec != make_hash(config.hash).spec:
        raise ValueError(
            f"evaluate --waypoints: the map {map_path} holds {place_map.hash!r} hashes; the run "
            f"observes {config.hash!r}"
        )
    from privnav.config import from_mapping
    from privnav.envs import RoomLoopConfig

    map_room = from_mapping(RoomLoopConfig, dict(place_map.room), str(map_path)).scene_config()
    if map_room != config.env.scene_config():
        raise ValueError(
            f"evaluate --waypoints: the map {map_path} was made in another room (or with another "
            "camera) than the run drives; make it with `privnav waypoints map --run RUN`"
        )
    result = validation_waypoints(
        model_policy(load_model(run_dir)), config.hash, config.env, place_map, n_starts, max_steps
    )
    fig = Figure(figsize=(8.0, 1.8 * len(result["starts"]) + 0.6), layout="constrained")
    axes = fig.subplots(len(result["starts"]), 1, squeeze=False)[:, 0]
    for ax, start in zip(axes, result["starts"], strict=True):
        ax.plot(start["s_true"], color="black", lw=1.5, label="true")
        ax.plot(start["s_hat"], ".", ms=2, label="recognised")
        for w in place_map.waypoints:
            ax.axhline(w.s_m, color="0.85", lw=0.5)
        ax.set_ylabel("s [m]", fontsize=7)
        marks = ", ".join(
            f"{e['name']}{'' if e['correct'] else ' (wrong)'}" for e in start["announced"]
        )
        ax.set_title(f"start {start['start']:.3f} ({start['end']}): {marks}", fontsize=6)
    axes[0].legend(fontsize=6)
    fig.savefig(run_dir / "waypoints.png", dpi=110)
    compact = {
        **result,
        "starts": [
            {k: v for k, v in s.items() if k not in ("s_true", "s_hat")} for s in result["starts"]
        ],
    }
    (run_dir / "waypoints.json").write_text(json.dumps(compact, indent=2) + "\n")
    return compact
