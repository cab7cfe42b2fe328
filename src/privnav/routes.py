"""The route protocol: seeded (start, goal) pairs in rooms of a split, driven and summarised.

For each room a map is made once per hash (the privileged expert's drive of every edge, hashes
only; cached), and the same (start, goal) pairs, seeded by the room (no start within 1 m of its
goal), are driven by every driver. A route succeeds when the car stops within 0.5 m of the goal,
by the intended route, within 0.2 m of the lane on every edge and without a collision
(:func:`privnav.navigation.navigate`). Rows are appended to a JSON-lines file as they end, so an
interrupted protocol resumes. ``privnav reproduce navigation`` and ``benchmarks/navigation.py``
both drive it.
"""

from __future__ import annotations

import json
import time
from collections import defaultdict
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from privnav.sim.rooms import Split, room_ids

ROUTES_PER_ROOM = 4
"""Routes a room in the protocol."""
TEST_ROOMS = (48, 48)
"""The headline's test rooms: (skip, count) of the test split, rooms 2000048-2000095, which
nothing was trained, tuned or chosen on."""

CONDITIONS: dict[str, dict[str, Any]] = {
    "dim": {"distribution": {"ambient": [0.3, 0.3], "diffuse": [0.1, 0.1], "sun": [0.0, 0.0]}},
    "bright": {"distribution": {"ambient": [1.0, 1.0], "diffuse": [0.5, 0.5], "sun": [0.3, 0.3]}},
    "people": {"scene": {"walkers": 2}},
}
"""Conditions a route can be driven under, the map always made in the room's own light and
without people: ``distribution`` draws the same room with that light (ambient, diffuse and sun
ranges), ``scene`` adds to it."""


def condition_fields(condition: str | None) -> dict[str, Any]:
    """What ``condition`` changes in a room (:data:`CONDITIONS`; None: nothing).

    Raises:
        ValueError: an unknown ``condition``.
    """
    if condition is None:
        return {}
    if condition not in CONDITIONS:
        raise ValueError(f"condition must be one of {sorted(CONDITIONS)}; got {condition!r}")
    return CONDITIONS[condition]


def map_path(maps: Path, hash: str, room_id: int) -> Path:
    """Where a room's map of ``hash`` is cached under ``maps``."""
    return maps / hash.replace(":", "_").replace(",", "_").replace("=", "-") / f"{room_id}.npz"


def room_map(hash: str, room: Mapping[str, Any], maps: Path, side_m: float = 0.0) -> Any:
    """The room's map from the cache ``maps`` (made there first if missing; ``side_m`` > 0: with
    side passes that far left and right of the centreline).

    Raises:
        ValueError: the cached map was made with other side passes.
    """
    from privnav.navigation import build_network_map, load_network_map, save_network_map

    path = map_path(maps, hash, int(room["room"]))
    sides = (-side_m, side_m) if side_m else ()
    if path.is_file():
        network_map = load_network_map(path)
        if network_map.side_m != sides:
            raise ValueError(
                f"{path} was made with side passes at {list(network_map.side_m)} m; asked for "
                f"{list(sides)}: give another map cache"
            )
        return network_map
    network_map = build_network_map(hash, room, side_m=sides)
    try:
        save_network_map(network_map, path)
    except FileExistsError:  # another process made the same map meanwhile: the same drive
        pass
    return network_map


def route_pairs(network_map: Any, room_id: int, n: int) -> list[tuple[tuple[str, float], str]]:
    """``n`` (start, goal) pairs of a room, the same for every hash and driver."""
    rng = np.random.default_rng([room_id, 20])
    edges = network_map.edges
    starts = [name for name, edge in edges.items() if edge["successors"]]
    pairs: list[tuple[tuple[str, float], str]] = []
    while len(pairs) < n:
        edge = starts[int(rng.integers(len(starts)))]
        start = (edge, round(float(rng.uniform(0.0, edges[edge]["length_m"] - 0.5)), 3))
        goal = network_map.places[int(rng.integers(len(network_map.places)))]
        if goal.edge == edge and abs(goal.s_m - start[1]) < 1.0:
            continue  # a start at the goal is no route
        pairs.append((start, goal.name))
    return pairs


def read_rows(path: Path) -> list[dict[str, Any]]:
    """The rows of a JSON-lines file written so far (none when it is not there yet)."""
    return [json.loads(line) for line in path.read_text().splitlines()] if path.is_file() else []


@dataclass(frozen=True)
class RoomJob:
    """One room's routes for one driver (a picklable unit of work for a process pool)."""

    driver: str
    label: str
    room: Mapping[str, Any]
    split: str
    routes: int
    maps: str
    done: frozenset[int] = frozenset()


def drive_route(
    driver: Any,
    network_map: Any,
    goal: str,
    start: tuple[str, float],
    room: Mapping[str, Any],
    condition: str | None = None,
) -> dict[str, Any]:
    """One route of the protocol: ``driver`` (a :class:`~privnav.driver.Driver`) by its own
    settings from ``start`` to ``goal`` on ``network_map`` in ``room``, at most 2,500 frames;
    ``condition``: one of :data:`CONDITIONS` (the room in other light, or with people).

    Raises:
        ValueError: an unknown ``condition``.
    """
    from privnav.navigation import navigate

    extra = condition_fields(condition)
    return navigate(
        list(driver.members),
        network_map,
        goal,
        start=start,
        options=driver.settings.drive_options(max_steps=2500),
        room=room,
        scene_overrides=extra.get("scene"),
        distribution=extra.get("distribution"),
    )


def drive_room(job: RoomJob) -> list[dict[str, Any]]:
    """Drive a room's routes (those not in ``job.done``) by a driver folder or run, by its own
    settings; one row a route, the trail left out."""
    import os

    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from privnav.driver import load_driver

    driver = load_driver(job.driver, verify=False)  # drive_protocol verified it once
    settings = driver.settings
    network_map = room_map(driver.hash, job.room, Path(job.maps), settings.map_side_m)
    rows = []
    for k, (start, goal) in enumerate(route_pairs(network_map, int(job.room["room"]), job.routes)):
        if k in job.done:
            continue
        result = drive_route(driver, network_map, goal, start, job.room)
        result.pop("trail")
        rows.append(
            {
                "driver": job.driver,
                "label": job.label,
                "split": job.split,
                "condition": "normal",
                "room": int(job.room["room"]),
                "network": network_map.network,
                "pair": k,
                "map_steer": settings.map_steer,
                "map_side_m": settings.map_side_m,
                **result,
            }
        )
    return rows


def drive_protocol(
    driver: str | Path,
    out: str | Path,
    split: Split = "test",
    n_rooms: int = TEST_ROOMS[1],
    skip: int = TEST_ROOMS[0],
    routes: int = ROUTES_PER_ROOM,
    jobs: int = 1,
    maps: str | Path | None = None,
    report: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Drive ``driver`` (a driver folder or run) by its own settings through ``routes`` routes
    in each of ``n_rooms`` rooms of ``split`` after its first ``skip``, ``jobs`` rooms at a time.

    Rows go to ``out/routes.jsonl`` as each room ends; a second call resumes from it. Maps are
    cached under ``maps`` (default ``out/maps``).

    Returns:
        Every row of the driver's routes in those rooms, old and new.
    """
    from concurrent.futures import ProcessPoolExecutor

    from privnav.config import to_mapping
    from privnav.driver import load_driver
    from privnav.training.runs import load_run_config

    if jobs < 1:
        raise ValueError(f"jobs must be >= 1; got {jobs!r}")
    if routes < 1:
        raise ValueError(f"routes must be >= 1; got {routes!r}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    maps = Path(maps) if maps else out / "maps"
    loaded = load_driver(driver)  # verified once here, before any room
    base = to_mapping(load_run_config(loaded.members[0]).env)
    label = f"{loaded.name} ({loaded.hash})"
    path = out / "routes.jsonl"
    rows = read_rows(path)
    ids = room_ids(split, n_rooms, skip)
    done: dict[int, set[int]] = defaultdict(set)
    for row in rows:
        if row["driver"] == str(driver):
            done[row["room"]].add(row["pair"])
    todo = [
        RoomJob(
            str(driver), label, {**base, "room": r}, split, routes, str(maps), frozenset(done[r])
        )
        for r in ids
        if len(done[r]) < routes
    ]
    start = time.time()
    with path.open("a") as log:

        def keep(new: list[dict[str, Any]]) -> None:
            new = [json.loads(json.dumps(row)) for row in new]  # as a resumed call reads them
            for row in new:
                log.write(json.dumps(row) + "\n")
            log.flush()
            rows.extend(new)
            if report and new:
                ok = sum(r["success"] for r in new)
                report(
                    f"room {new[0]['room']}: {ok}/{len(new)} routes reached "
                    f"({len({r['room'] for r in rows if r['driver'] == str(driver)})}/{len(ids)} "
                    f"rooms, {time.time() - start:.0f} s)"
                )

        if jobs == 1:
            for job in todo:
                keep(drive_room(job))
        else:
            with ProcessPoolExecutor(jobs) as pool:
                for new in pool.map(drive_room, todo):
                    keep(new)
    wanted = set(ids)
    return [r for r in rows if r["driver"] == str(driver) and r["room"] in wanted]


def _decision_edges(rows: Sequence[Mapping[str, Any]], maps: Path) -> dict[int, set[str]]:
    """Per room, the edges that end at a decision (two ways on), from its cached maps."""
    from privnav.navigation import load_network_map

    out: dict[int, set[str]] = {}
    for room in {r["room"] for r in rows}:
        path = next(iter(sorted(maps.glob(f"*/{room}.npz"))), None)
        if path is not None:
            edges = load_network_map(path).edges
            out[room] = {name for name, edge in edges.items() if len(edge["successors"]) > 1}
    return out


def summarise(rows: Sequence[Mapping[str, Any]], maps: Path) -> dict[str, Any]:
    """Per (label, split, condition): success with a 95 % bootstrap CI clustered by room,
    decisions at decision junctions reached, localisation near junctions, lane kept,
    collisions, arrivals at the wrong place and the median time to the goal."""
    from privnav.evaluation.evaluate import SUCCESS_CTE_M
    from privnav.evaluation.stats import bootstrap_ci

    decisions = _decision_edges(rows, maps)
    out: dict[str, Any] = {}
    grouped: dict[tuple[str, str, str], list[Mapping[str, Any]]] = defaultdict(list)
    for row in rows:
        grouped[(row["label"], row["split"], row["condition"])].append(row)
    for (label, split, condition), group in sorted(grouped.items()):
        success = [float(r["success"]) for r in group]
        junctions = [  # the decision junctions the car reached (a lane lost before one is not
            # a decision made)
            j
            for r in group
            for j in r["junctions"]
            if j["taken"] is not None and j["from"] in decisions.get(r["room"], set())
        ]
        correct = sum(j["taken"] == j["intended"] for j in junctions)
        times = [r["time_s"] for r in group if r["success"]]
        out[f"{label} | {split} | {condition}"] = {
            "label": label,
            "split": split,
            "condition": condition,
            "routes": len(group),
            "seeds": len({r["driver"] for r in group}),
            "rooms": len({r["room"] for r in group}),
            "success": bootstrap_ci(success, groups=[r["room"] for r in group]).to_json(),
            "junction_decisions_correct": [correct, len(junctions)],
            "localisation_near_junctions_within_0.5m": round(
                float(np.mean([r["localisation_near_junctions_within_0.5m"] for r in group])), 4
            ),
            "lane_kept": round(
                float(np.mean([r["max_abs_cte_m"] <= SUCCESS_CTE_M for r in group])), 4
            ),
            "collisions": sum(r["hit"] != "none" for r in group),
            "arrived_wrong_place": sum(
                r["arrived"] and r["distance_to_goal_m"] > 0.5 for r in group
            ),
            "median_time_to_goal_s": round(float(np.median(times)), 1) if times else None,
        }
    return out


def paired(new: Sequence[Mapping[str, Any]], old: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Two drivers' rows route for route: the routes both drove, paired by (room, pair) (the
    same seeded start and goal in the same room), each side's successes, the difference in
    success (new minus old) with a 95 % bootstrap CI that resamples whole rooms, and the routes
    whose outcome differs.

    Raises:
        ValueError: no route in common, or a pair whose start or goal differs between the two.
    """
    from privnav.evaluation.stats import bootstrap_ci

    by_new = {(r["room"], r["pair"]): r for r in new}
    by_old = {(r["room"], r["pair"]): r for r in old}
    keys = sorted(set(by_new) & set(by_old))
    if not keys:
        raise ValueError(
            f"paired: the two sets of rows share no (room, pair): {len(by_new)} and "
            f"{len(by_old)} routes"
        )
    for key in keys:
        a, b = by_new[key], by_old[key]
        if (a["start"], a["goal"]) != (b["start"], b["goal"]):
            raise ValueError(
                f"paired: room {key[0]} pair {key[1]} is not the same route: start/goal "
                f"{a['start']}/{a['goal']} against {b['start']}/{b['goal']}"
            )
    diff = [float(by_new[k]["success"]) - float(by_old[k]["success"]) for k in keys]
    return {
        "routes": len(keys),
        "rooms": len({k[0] for k in keys}),
        "new_successes": sum(bool(by_new[k]["success"]) for k in keys),
        "old_successes": sum(bool(by_old[k]["success"]) for k in keys),
        "difference": bootstrap_ci(diff, groups=[k[0] for k in keys]).to_json(),
        "won": [list(k) for k, d in zip(keys, diff, strict=True) if d > 0],
        "lost": [list(k) for k, d in zip(keys, diff, strict=True) if d < 0],
    }


def table(summary: Mapping[str, Any]) -> str:
    """The summary as a Markdown table."""
    lines = [
        "| driver | rooms | condition | routes (drivers x rooms) | success [95 % CI] | "
        "decisions correct | localised near junctions | lane kept | collisions | stopped "
        "elsewhere | time to goal (s) |",
        "|---|---|---|---:|---|---:|---:|---:|---:|---:|---:|",
    ]
    for row in summary.values():
        ci = row["success"]
        correct, total = row["junction_decisions_correct"]
        lines.append(
            f"| {row['label']} | {row['split']} | {row['condition']} | {row['routes']} "
            f"({row['seeds']} x {row['rooms']}) | {ci['estimate']:.2f} [{ci['low']:.2f}, "
            f"{ci['high']:.2f}] | {correct}/{total} | "
            f"{row['localisation_near_junctions_within_0.5m']:.3f} | {row['lane_kept']:.2f} | "
            f"{row['collisions']} | {row['arrived_wrong_place']} | "
            f"{row['median_time_to_goal_s'] if row['median_time_to_goal_s'] is not None else '-'} |"
        )
    return "\n".join(lines) + "\n"
