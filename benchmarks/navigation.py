"""Navigation to named places in road networks: routes between random (start, goal) pairs.

    python benchmarks/navigation.py RUN [RUN ...] --out DIR [--train-rooms 4] [--test-rooms 6]
        [--routes 4] [--expert] [--conditions]

Each RUN is a command-conditioned policy (``task: network``). For each room (the first rooms of
the train split, which every run trained in, and of the test split, which none saw) a map is
made once per hash (one expert drive of every edge, hashes only; cached under ``--maps``), and
the same (start, goal) pairs, seeded by the room (no start within 1 m of its goal), are driven
by every run: the navigator
localises, plans and commands, the policy drives (:func:`privnav.navigation.navigate`). A route
succeeds when the car stops within 0.5 m of the goal, by the intended route, within 0.2 m of the
lane on every edge and without a collision. ``--expert`` adds the command-obeying expert driven
by the same navigator (the navigator's upper bound, per hash); ``--conditions`` repeats the
test rooms for the first run under dim and bright light and with two people walking.

Writes ``routes.jsonl`` (one line per route; the run resumes from it), ``navigation.json`` and
``navigation.md`` (success with a 95 % bootstrap CI clustered by room, junction decisions,
localisation near junctions, time to goal, and the navigator's cost per frame).
"""

from __future__ import annotations

import argparse
import json
import os
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core, as on the car
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

CONDITIONS: dict[str, dict[str, Any]] = {
    "dim": {"distribution": {"ambient": [0.3, 0.3], "diffuse": [0.1, 0.1], "sun": [0.0, 0.0]}},
    "bright": {"distribution": {"ambient": [1.0, 1.0], "diffuse": [0.5, 0.5], "sun": [0.3, 0.3]}},
    "people": {"scene": {"walkers": 2}},
}
"""Query conditions (the map is always made in the room's own light, without people)."""


def _map(hash: str, room: dict[str, Any], maps: Path) -> Any:
    from privnav.navigation import build_network_map, load_network_map, save_network_map

    path = maps / hash.replace(":", "_").replace(",", "_").replace("=", "-") / f"{room['room']}.npz"
    if path.is_file():
        return load_network_map(path)
    network_map = build_network_map(hash, room)
    save_network_map(network_map, path)
    return network_map


def _pairs(network_map: Any, room_id: int, n: int) -> list[tuple[tuple[str, float], str]]:
    """``n`` (start, goal) pairs of a room, the same for every hash and run."""
    rng = np.random.default_rng([room_id, 20])
    edges = network_map.edges
    starts = [name for name, edge in edges.items() if edge["successors"]]
    pairs = []
    while len(pairs) < n:
        edge = starts[int(rng.integers(len(starts)))]
        start = (edge, round(float(rng.uniform(0.0, edges[edge]["length_m"] - 0.5)), 3))
        goal = network_map.places[int(rng.integers(len(network_map.places)))]
        if goal.edge == edge and abs(goal.s_m - start[1]) < 1.0:
            continue  # a start at the goal is no route
        pairs.append((start, goal.name))
    return pairs


def _drive(
    driver: str, network_map: Any, room: dict[str, Any], start: Any, goal: str, condition: str
) -> dict[str, Any]:
    from privnav.navigation import command_expert, drive_to, make_network_env, navigate

    extra = CONDITIONS.get(condition, {})
    if driver.startswith("expert:"):
        env = make_network_env(network_map.hash, room, max_steps=2500)
        try:
            return drive_to(env, room, network_map, goal, command_expert(env), start, 0, 2500)
        finally:
            env.close()
    return navigate(
        driver,
        network_map,
        goal,
        start=start,
        max_steps=2500,
        room=room,
        scene_overrides=extra.get("scene"),
        distribution=extra.get("distribution"),
    )


def _navigator_cost(network_map: Any, goal: str, frames: int = 300) -> float:
    """Median ms a frame of :meth:`Navigator.step` on the map's own hashes (one core)."""
    from privnav.navigation import Navigator

    navigator = Navigator(network_map, goal)
    times = []
    for i in range(min(frames, len(network_map.hashes))):
        start = time.perf_counter()
        navigator.step(network_map.hashes[i])
        times.append(time.perf_counter() - start)
    return 1000 * float(np.median(times))


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    from privnav.stats import bootstrap_ci

    out: dict[str, Any] = {}
    grouped: dict[tuple[str, str, str], list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        grouped[(row["label"], row["split"], row["condition"])].append(row)
    for (label, split, condition), group in sorted(grouped.items()):
        success = [float(r["success"]) for r in group]
        junctions = [j for r in group for j in r["junctions"]]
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
            "lane_kept": round(float(np.mean([r["max_abs_cte_m"] <= 0.2 for r in group])), 4),
            "collisions": sum(r["hit"] != "none" for r in group),
            "arrived_wrong_place": sum(
                r["arrived"] and r["distance_to_goal_m"] > 0.5 for r in group
            ),
            "median_time_to_goal_s": round(float(np.median(times)), 1) if times else None,
        }
    return out


def table(summary: dict[str, Any]) -> str:
    lines = [
        "| driver | rooms | condition | routes (seeds x rooms) | success [95 % CI] | junctions correct "
        "| localised near junctions | lane kept | collisions | stopped elsewhere | time to goal (s) |",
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="runs trained with task: network")
    parser.add_argument("--out", required=True, help="output folder (resumes routes.jsonl)")
    parser.add_argument("--maps", default="runs/nav-maps", help="map cache (default: %(default)s)")
    parser.add_argument("--train-rooms", type=int, default=4)
    parser.add_argument("--test-rooms", type=int, default=6)
    parser.add_argument("--routes", type=int, default=4, help="routes per room")
    parser.add_argument("--expert", action="store_true", help="add the command-obeying expert")
    parser.add_argument("--conditions", action="store_true", help="dim, bright, people (run 1)")
    args = parser.parse_args()

    from privnav.config import to_mapping
    from privnav.runs import load_run_config
    from privnav.sim.rooms import room_ids

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    done_file = out / "routes.jsonl"
    rows = (
        [json.loads(line) for line in done_file.read_text().splitlines()]
        if done_file.is_file()
        else []
    )
    done = {(r["driver"], r["room"], r["pair"], r["condition"]) for r in rows}
    jobs: list[tuple[str, str, str, str, str]] = []  # driver, label, hash, split, condition
    configs = {run: load_run_config(run) for run in args.runs}
    for run, config in configs.items():
        label = f"{Path(run).name.rsplit('-s', 1)[0]} ({config.hash})"
        for split in ("train", "test"):
            jobs.append((run, label, config.hash, split, "normal"))
    if args.expert:
        for hash in dict.fromkeys(c.hash for c in configs.values()):
            for split in ("train", "test"):
                jobs.append(
                    (f"expert:{hash}", f"expert + navigator ({hash})", hash, split, "normal")
                )
    if args.conditions:
        first = args.runs[0]
        label = f"{Path(first).name.rsplit('-s', 1)[0]} ({configs[first].hash})"
        for condition in CONDITIONS:
            jobs.append((first, label, configs[first].hash, "test", condition))
    base = to_mapping(next(iter(configs.values())).env)
    costs = []
    start_time = time.time()
    with done_file.open("a") as log:
        for driver, label, hash, split, condition in jobs:
            n = args.train_rooms if split == "train" else args.test_rooms
            for room_id in room_ids(split, n):
                room = {**base, "room": room_id}
                network_map = _map(hash, room, Path(args.maps))
                if len(costs) < 3:
                    costs.append(_navigator_cost(network_map, network_map.places[0].name))
                for k, (start, goal) in enumerate(_pairs(network_map, room_id, args.routes)):
                    if (driver, room_id, k, condition) in done:
                        continue
                    result = _drive(driver, network_map, room, start, goal, condition)
                    result.pop("trail")
                    row = {
                        "driver": driver,
                        "label": label,
                        "split": split,
                        "condition": condition,
                        "room": room_id,
                        "network": network_map.network,
                        "pair": k,
                        **result,
                    }
                    rows.append(row)
                    log.write(json.dumps(row) + "\n")
                    log.flush()
                    print(
                        f"{label[:40]:40} {split:5} {condition:6} room {room_id} route {k}: "
                        f"{'ok  ' if result['success'] else 'FAIL'} {' > '.join(result['driven'])} "
                        f"({time.time() - start_time:.0f} s)",
                        flush=True,
                    )
    summary = summarise(rows)
    report = {
        "summary": summary,
        "navigator_ms_per_frame": [round(c, 3) for c in costs],
        "settings": vars(args),
    }
    (out / "navigation.json").write_text(json.dumps(report, indent=2) + "\n")
    md = table(summary)
    md += (
        f"\nNavigator (localisation + planning) per frame, one core, median over 300 frames of "
        f"three maps: {', '.join(f'{c:.2f}' for c in costs)} ms.\n"
    )
    (out / "navigation.md").write_text(md)
    print(md)


if __name__ == "__main__":
    main()
