"""A drive to a named place in the simulator: the navigator commands, the driver steers, the
map's steering is blended in; the outcome of the route."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from privnav.navigation.drivers import DriveOptions, driver_policy
from privnav.navigation.map import GOAL_M, NetworkMap, Place
from privnav.navigation.mapping import make_network_env, reset_options
from privnav.navigation.navigator import Navigator
from privnav.sim.network import ANNOUNCE_M, COMMANDS, HOLD_M


def _check_runs(runs: list[str | Path], network_map: NetworkMap) -> Any:
    """The runs' configs, checked to drive as one on ``network_map``; the first run's config."""
    from privnav.training.runs import load_run_config

    if not runs:
        raise ValueError("run_dir: expected a run, or a non-empty list of runs; got none")
    configs = [load_run_config(run) for run in runs]
    config = configs[0]
    for run, other in zip(runs, configs, strict=True):
        if other.task != "network":
            raise ValueError(
                f"{run} was trained on task {other.task!r}; navigation needs a run trained "
                "with task: network (a command-conditioned policy)"
            )
        if other.hash != network_map.hash:
            raise ValueError(
                f"the map holds {network_map.hash!r} hashes; {run} sees {other.hash!r}"
            )
        if other.env.announce_m != config.env.announce_m:
            raise ValueError(
                f"an ensemble's runs must be told commands as far before a junction: {run} at "
                f"{other.env.announce_m} m, {runs[0]} at {config.env.announce_m} m"
            )
        if other.env.frame_stack != config.env.frame_stack:
            raise ValueError(
                f"an ensemble's runs must see as many hashes a frame: {run} "
                f"{other.env.frame_stack} (frame_stack), {runs[0]} {config.env.frame_stack}"
            )
    return config


def navigate(
    run_dir: str | Path | Sequence[str | Path],
    network_map: NetworkMap,
    goal: str,
    start: tuple[str, float] | None = None,
    seed: int = 0,
    options: DriveOptions | None = None,
    on_decision: Any = None,
    room: Mapping[str, Any] | None = None,
    scene_overrides: Mapping[str, Any] | None = None,
    distribution: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """Drive ``run_dir``'s policy to ``goal`` from ``start`` (edge, metres; else a seeded random
    point), the navigator commanding it, in the map's room (``room``: the env fields and room id
    the car is in, refused when they are not the map's; ``scene_overrides``: the same room with
    people in it, say; ``distribution``: a split room drawn with other light). Stops when the
    navigator announces arrival, on a collision or leaving the lane, or after
    ``options.max_steps``. Several runs (``run_dir`` a list) drive as one ensemble: each frame
    their actions are averaged (:func:`ensemble_predict`; with ``options.symmetric``, each
    policy's and its mirror's, one batch of two a policy). ``options``: how it drives
    (:class:`DriveOptions`: mirror averaging, steering gain, throttle, map steering, odometry).
    ``on_decision(step, decision)`` hears each of the navigator's announcements. A policy
    trained with ``env.frame_stack`` > 1 sees that many hashes a frame, as in training; the
    navigator localises the newest.

    Returns the outcome: ``success`` (stopped within :data:`GOAL_M` of the goal, by the
    intended route, the lane criterion (0.2 m) on every edge, no collision), the intended and
    driven edges, junction decisions, localisation errors, steps and the trail.
    """
    from privnav.training.runs import load_model

    options = options or DriveOptions()
    runs = [run_dir] if isinstance(run_dir, (str, Path)) else list(run_dir)
    config = _check_runs(runs, network_map)
    _check_map_steer(options.map_steer, network_map)
    models = [load_model(run) for run in runs]
    room = dict(room if room is not None else network_map.room)
    network_map.check_room(room)
    if scene_overrides:
        room["scene"] = _merge(room.get("scene") or {}, scene_overrides)
    if distribution:
        room["distribution"] = dict(distribution)
    env = make_network_env(
        config.hash,
        room,
        max_steps=options.max_steps,
        announce_m=config.env.announce_m,
        frame_stack=config.env.frame_stack,
    )
    from privnav.evaluation.policies import one_thread
    from privnav.training.dagger_data import Mirror

    one_thread()

    act = driver_policy(
        models,
        Mirror(config) if options.symmetric else None,
        options.steer_gain,
        options.throttle_scale,
    )
    try:
        return drive_to(env, room, network_map, goal, act, start, seed, options, on_decision)
    finally:
        env.close()


def _check_map_steer(map_steer: float, network_map: NetworkMap) -> None:
    if map_steer > 0 and network_map.steering is None:
        raise ValueError(
            "map_steer > 0 needs a map that holds the expert's steering; this map was made "
            "before maps kept it: make it again (privnav navmap)"
        )


@dataclass
class _Trip:
    """What a drive records frame by frame."""

    trail: list[Any]
    errors: list[float] = field(default_factory=list)
    near_junction: list[float] = field(default_factory=list)
    said: list[tuple[int, str]] = field(default_factory=list)
    max_cte: float = 0.0
    hit: str = "none"
    arrived: bool = False
    steps: int = 0


def _blend_map_steering(
    action: Any, navigator: Navigator, command: str, options: DriveOptions
) -> Any:
    """The driver's action, its steering blended toward the map's (``options.map_steer``)."""
    if options.map_steer <= 0 or (options.map_steer_follow_only and command != "follow"):
        return action
    action = np.array(action, np.float32, copy=True)
    prior = navigator.prior_steering()
    action[0] = np.clip((1.0 - options.map_steer) * action[0] + options.map_steer * prior, -1, 1)
    return action


def _drive(
    env: Any,
    network_map: NetworkMap,
    navigator: Navigator,
    act: Any,
    obs: Any,
    info: dict[str, Any],
    options: DriveOptions,
    on_decision: Any,
) -> tuple[_Trip, dict[str, Any]]:
    """Frame by frame until the navigator announces arrival, the episode ends or
    ``options.max_steps``; the trip and the last info."""
    network = env.unwrapped.network
    trip = _Trip(trail=[info["pos"]])
    # odometry: map frames moved in one frame at 1 m/s (the map was driven a frame apart)
    pace = env.unwrapped.dt_s / network_map.frame_m if options.odometry else 0.0
    for trip.steps in range(1, options.max_steps + 1):
        # the mapping drive's pace, or the car's own up to the motion kernel's reach (4 frames)
        advance = min(4.0, max(0.0, info["forward_vel"]) * pace) if options.odometry else 1.0
        # the newest hash (a policy trained with frame_stack > 1 sees the last few, oldest first)
        decision = navigator.step(obs["hash"][-len(network_map.hashes[0]) :], advance)
        if decision.announcement:
            trip.said.append((trip.steps, decision.announcement))
            if on_decision is not None:
                on_decision(trip.steps, decision)
        true_edge = network.edges[info["edge"]]
        est = network.edges[decision.edge].pose_at(decision.s_m)[:2]
        error = float(np.hypot(est[0] - info["pos"][0], est[1] - info["pos"][1]))
        trip.errors.append(error)
        to_end = true_edge.length_m - info["edge_s"]
        # near a junction: a fixed 1.5 m before it (whatever the policy's announce_m) or HOLD_M past
        if (true_edge.successors and to_end < ANNOUNCE_M) or info["edge_s"] < HOLD_M:
            trip.near_junction.append(error)
        if decision.arrived:
            trip.arrived = True
            break
        obs = {**obs, "command": COMMANDS.index(decision.command)}
        action = _blend_map_steering(act(obs, info), navigator, decision.command, options)
        obs, _, terminated, truncated, info = env.step(action)
        trip.trail.append(info["pos"])
        trip.max_cte = max(trip.max_cte, abs(info["cte"]))
        if info["hit"] != "none":
            trip.hit = info["hit"]
        if terminated or truncated:
            break
    return trip, info


def drive_to(
    env: Any,
    room: Mapping[str, Any],
    network_map: NetworkMap,
    goal: str,
    act: Any,
    start: tuple[str, float] | None = None,
    seed: int = 0,
    options: DriveOptions | None = None,
    on_decision: Any = None,
) -> dict[str, Any]:
    """:func:`navigate`'s drive with any driver ``act(obs, info) -> action`` (``obs`` carries
    the navigator's command) in a road-network ``env`` of ``room``, by ``options`` (its
    map steering, odometry, navigator settings and step limit; the driver's own settings are
    already in ``act``)."""
    from privnav.evaluation.evaluate import SUCCESS_CTE_M

    options = options or DriveOptions()
    _check_map_steer(options.map_steer, network_map)
    env.reset(options=reset_options(room))  # into the map's room (a split env may be elsewhere)
    network = env.unwrapped.network
    goal_place = network_map.place(goal)
    rng = np.random.default_rng(seed)
    if start is None:
        names = [n for n in network.edges if network.edges[n].successors]
        edge = names[int(rng.integers(len(names)))]
        start = (edge, float(rng.uniform(0.0, network.edges[edge].length_m - 0.5)))
    intended = _intended_route(network_map, start, goal_place)
    obs, info = env.reset(seed=seed, options=reset_options(room, edge=start[0], s_m=start[1]))
    # commands as far before a junction as the env gives them (the policy's training distance)
    navigator = Navigator(
        network_map, goal, announce_m=env.unwrapped.config.announce_m, **options.navigator
    )
    trip, info = _drive(env, network_map, navigator, act, obs, info, options, on_decision)
    driven = env.unwrapped.edges_driven_so_far()
    goal_xy = np.array(network.edges[goal_place.edge].pose_at(goal_place.s_m)[:2])
    distance = float(np.hypot(*(np.asarray(info["pos"]) - goal_xy)))
    success = (
        trip.arrived
        and distance <= GOAL_M
        and driven == intended
        and trip.max_cte <= SUCCESS_CTE_M
        and trip.hit == "none"
    )
    return {
        "goal": goal,
        "start": [start[0], round(float(start[1]), 3)],
        "success": bool(success),
        "arrived": trip.arrived,
        "distance_to_goal_m": round(distance, 3),
        "intended": intended,
        "driven": driven,
        "junctions": _junction_decisions(intended, driven),
        "max_abs_cte_m": round(trip.max_cte, 4),
        "hit": trip.hit,
        "ended_on": [info["edge"], round(float(info["edge_s"]), 2)],
        "ended_near_junction": bool(
            info["edge_s"] < HOLD_M + 0.5
            or network.edges[info["edge"]].length_m - info["edge_s"] < ANNOUNCE_M
        ),
        "steps": trip.steps,
        "time_s": round(trip.steps / 15.0, 2),
        "localisation_within_0.5m": round(float(np.mean(np.asarray(trip.errors) <= 0.5)), 4),
        "localisation_near_junctions_within_0.5m": round(
            float(np.mean(np.asarray(trip.near_junction) <= 0.5)) if trip.near_junction else 1.0,
            4,
        ),
        "announcements": trip.said,
        "trail": [[round(float(x), 3), round(float(y), 3)] for x, y in trip.trail],
    }


def _merge(a: Mapping[str, Any], b: Mapping[str, Any]) -> dict[str, Any]:
    out = dict(a)
    for key, value in b.items():
        out[key] = _merge(out.get(key) or {}, value) if isinstance(value, Mapping) else value
    return out


def _intended_route(network_map: NetworkMap, start: tuple[str, float], goal: Place) -> list[str]:
    if start[0] == goal.edge and start[1] < goal.s_m:
        return [start[0]]
    return network_map.path(start[0], goal.edge)


def _junction_decisions(intended: list[str], driven: list[str]) -> list[dict[str, Any]]:
    """Each decision junction of the intended route: the branch intended and the one taken."""
    out = []
    for i in range(len(intended) - 1):
        taken = driven[i + 1] if i + 1 < len(driven) else None
        out.append({"from": intended[i], "intended": intended[i + 1], "taken": taken})
        if taken != intended[i + 1]:
            break
    return out
