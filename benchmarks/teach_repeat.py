"""Teach and repeat against the privileged map: the shipped driver's routes on a map taught by
one noisy "human" drive, beside the same routes on the simulator's map.

For each test room: a scripted person (the route expert, its steering with Gaussian noise)
drives every edge once (junction to junction, detours through edges already driven), with the
map's hash recorded by :class:`privnav.deploy.MapRecorder`; they press ``junction`` as the car
reaches each junction and ``place NAME`` beside each of the room's places, each mark up to
``--jitter-m`` early or late (uniform); the graph file holds what they drove and their speed
(the median of the drive's, as a stopwatch gives it). ``privnav.navigation.teach`` makes the map
with no ground truth. Then the headline protocol's (start, goal) pairs of the room are driven on
both maps by the shipped driver, by its own settings, and scored against the *true* place (the
simulator's map's position of it), so that a taught metre error counts against the taught map.

With ``--vehicle`` the teach drive and the routes are driven as on a car: the room served by
``privnav sim-server`` in another process, and a donkeycar 5.3 ``Vehicle`` in donkeycar's own
environment (``benchmarks/car_routes.py``; ``PRIVNAV_DONKEY_PYTHON``, else ``.venv-donkey``)
driving it. The teach drive runs SimCamera, HashCamera, a scripted person (the server's route
expert with the steering noise, the marks pressed early or late as they drive) and
MapRecorder; each route runs SimCamera, HashCamera, NavigatorPart and HashPilot on the driver
exported to ONNX, both maps' routes alike.

``--condition dim`` (or ``bright``, ``people``) repeats the routes in the same room under that
light (or with people walking), where the person taught the map, and the simulator's map was
made, in the room's own light.

    python benchmarks/teach_repeat.py --rooms 8 --out runs/teach-repeat [--vehicle]
        [--condition dim]
    python benchmarks/teach_repeat.py --summarise runs/teach-repeat-a runs/teach-repeat-b
        [--against runs/own-light-a runs/own-light-b]
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import os
from collections import deque
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def cover_order(network: Any) -> list[str]:
    """Edges in an order a car can drive (each the previous one's successor) that drives every
    edge at least once, from the first edge with a junction ahead; a dead end (there is at most
    one) comes last, since the car cannot leave it."""
    edges = network.edges
    dead = [name for name in edges if not edges[name].successors]
    if len(dead) > 1:
        raise ValueError(f"{len(dead)} dead ends: one drive cannot map them all")
    order = [next(name for name in edges if edges[name].successors)]
    seen = {order[0]}
    while len(seen) < len(edges):
        wanted = set(edges) - seen - (set(dead) if len(seen) < len(edges) - len(dead) else set())
        queue, parent = deque([order[-1]]), {order[-1]: ""}
        target = None
        while queue and target is None:
            edge = queue.popleft()
            for nxt in edges[edge].successors:
                if nxt in parent:
                    continue
                parent[nxt] = edge
                if nxt in wanted:
                    target = nxt
                    break
                if edges[nxt].successors:
                    queue.append(nxt)
        if target is None:
            raise ValueError(f"edges {sorted(wanted)} cannot be reached")
        path = []
        while target != order[-1]:
            path.append(target)
            target = parent[target]
        order += path[::-1]
        seen |= set(path)
    return order


def teach(
    room: dict[str, Any], hash: str, places: Any, folder: Path, seed: int, attempt: int, args: Any
) -> Any:
    """One noisy drive of every edge, recorded; the map taught from it and its graph."""
    from privnav.deploy import MapRecorder
    from privnav.navigation import command_expert, make_network_env, reset_options
    from privnav.navigation.teach import load_graph, map_from_drive

    env = make_network_env(hash, room, max_steps=20_000)
    network = env.unwrapped.network
    drive = cover_order(network)
    obs, info = env.reset(seed=seed, options=reset_options(room, route=drive, s_m=0.0))
    rng = np.random.default_rng([seed, attempt])
    expert = command_expert(env)
    rows, edges_at, speeds = [], [], []
    passed = 0
    while True:
        action = np.asarray(expert(obs, info), np.float32).copy()
        action[0] = float(np.clip(action[0] + rng.normal(0.0, args.noise), -1, 1))
        rows.append((obs["hash"], float(action[0]), float(action[1])))
        edges_at.append((info["edge"], float(info["edge_s"])))
        speeds.append(info["forward_vel"])
        if passed == len(drive) - 1 and info["edge_s"] >= network.edges[drive[-1]].length_m - 0.3:
            break
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            env.close()
            raise RuntimeError(
                f"room {room['room']}: the teach drive left the lane at {info['edge']}"
            )
        if info["edge"] != edges_at[-1][0]:
            passed += 1
    env.close()
    speed = float(np.median(speeds[20:]))
    frame_m = speed / 15.0
    jitter = lambda: round(rng.uniform(-args.jitter_m, args.jitter_m) / frame_m)  # noqa: E731
    marks: dict[int, str] = {}
    for k in range(1, len(edges_at)):
        if edges_at[k][0] != edges_at[k - 1][0]:
            marks[int(np.clip(k + jitter(), 1, len(rows) - 2))] = "junction"
    first: dict[str, int] = {}
    for k, (edge, _) in enumerate(edges_at):
        first.setdefault(edge, k)
    for place in places:
        on = [k for k, (e, s) in enumerate(edges_at) if e == place.edge and k >= first[e]]
        at = next((k for k in on if edges_at[k][1] >= place.s_m), on[-1])
        frame = int(np.clip(at + jitter(), first[place.edge] + 1, len(rows) - 2))
        while frame in marks:  # one mark a frame: press it a frame later
            frame += 1
        marks[frame] = f"place {place.name}"
    recorder = MapRecorder(folder / f"{room['room']}-{attempt}.npz", hash, camera_px=args.camera_px)
    for k, (hashed, angle, throttle) in enumerate(rows):
        recorder.run(hashed, angle, throttle, marks.get(k) if k < len(rows) - 1 else "end")
    recording = recorder.shutdown()
    graph_file = write_graph(folder / f"{room['room']}-{attempt}.yaml", network, drive, speed)
    return map_from_drive(recording, load_graph(graph_file))


def write_graph(path: Path, network: Any, drive: list[str], speed: float) -> Path:
    """The graph file the person writes: each edge's ways on (``follow`` where there is one),
    the edges in the order driven, and the speed they drove at."""
    import yaml

    edges: dict[str, dict[str, str]] = {}
    for name, edge in network.edges.items():
        if len(edge.successors) > 1:
            edges[name] = dict(network.junctions[name].commands)
        else:
            edges[name] = {edge.successors[0]: "follow"} if edge.successors else {}
    path.write_text(yaml.safe_dump({"speed_m_s": speed, "edges": edges, "drive": drive}))
    return path


def teach_vehicle(
    room_id: int,
    network: Any,
    places: Any,
    folder: Path,
    attempt: int,
    job: dict[str, Any],
    args: Any,
) -> Any:
    """The teach drive in a donkeycar ``Vehicle`` (``benchmarks/car_routes.py``: SimCamera,
    HashCamera, ScriptedPerson, MapRecorder) against the sim-server of ``job``; the map taught
    from its recording."""
    from privnav.navigation.teach import load_graph, map_from_drive

    drive = cover_order(network)
    recording = folder / f"{room_id}-{attempt}.npz"
    teach = {
        "drive": drive,
        "lengths": {name: edge.length_m for name, edge in network.edges.items()},
        "places": [[p.name, p.edge, p.s_m] for p in places],
        "noise": args.noise, "jitter_m": args.jitter_m, "max_cte_m": 0.4,
        "seed": [room_id, attempt], "recording": str(recording),
    }  # fmt: skip
    job = {**job, "max_steps": 20_000, "teach": teach}
    (row,) = _car_side(job, folder / f"{room_id}-teach-{attempt}")
    if row["failure"]:
        raise RuntimeError(f"room {room_id}: the teach drive {row['failure']}")
    graph = write_graph(folder / f"{room_id}-{attempt}.yaml", network, drive, row["speed_m_s"])
    return map_from_drive(recording, load_graph(graph))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--driver", default=str(ROOT / "models" / "colour-grid"))
    parser.add_argument("--rooms", type=int, default=8, help="test rooms 2000048 on (default 8)")
    parser.add_argument("--skip", type=int, default=0, help="after the first SKIP of those")
    parser.add_argument("--routes", type=int, default=4)
    parser.add_argument("--noise", type=float, default=0.1, help="steering noise, sd")
    parser.add_argument("--jitter-m", type=float, default=0.3, help="marks early or late, m")
    parser.add_argument("--out", help="a new folder for the rows and recordings")
    parser.add_argument("--maps", help="the simulator's maps' cache (default: OUT/maps)")
    parser.add_argument("--summarise", nargs="+", metavar="OUT", help="summarise these folders")
    parser.add_argument(
        "--against",
        nargs="+",
        metavar="OUT",
        default=(),
        help="with --summarise: the same routes under another condition, compared route by route",
    )
    parser.add_argument(
        "--vehicle",
        action="store_true",
        help="teach and drive the routes in a donkeycar Vehicle against privnav sim-server",
    )
    parser.add_argument(
        "--condition",
        choices=("dim", "bright", "people"),
        help="repeat the routes under this (the teach drive and the simulator's map in the "
        "room's own light, without people)",
    )
    args = parser.parse_args()
    if args.summarise:
        rows = [Path(f) / "routes.jsonl" for f in args.summarise]
        against = tuple(Path(f) / "routes.jsonl" for f in args.against)
        print(json.dumps(summarise(*rows, against=against), indent=1))
        return
    if not args.out:
        parser.error("--out is required")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from privnav.config import to_mapping
    from privnav.driver import load_driver
    from privnav.navigation import make_network_env
    from privnav.routes import TEST_ROOMS, room_map, route_pairs
    from privnav.sim.rooms import room_ids
    from privnav.training.runs import load_run_config

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=False)
    driver = load_driver(args.driver)
    settings = driver.settings
    base = to_mapping(load_run_config(driver.members[0]).env)
    args.camera_px = (driver.camera_height_px, driver.camera_width_px)
    rows_path = out / "routes.jsonl"
    policy = out / "vehicle" / "driver.onnx"
    if args.vehicle:
        from privnav.deploy import export_driver

        policy.parent.mkdir()
        export_driver(driver, policy)
    for room_id in room_ids("test", args.rooms, TEST_ROOMS[0] + args.skip):
        room = {**base, "room": room_id}
        maps = Path(args.maps) if args.maps else out / "maps"
        privileged = room_map(driver.hash, room, maps, settings.map_side_m)
        env = make_network_env(None, room)  # the room's true geometry, to judge arrival by
        network = env.unwrapped.network
        env.close()
        taught = None
        with sim_server(room_id, None) if args.vehicle else contextlib.nullcontext(0) as port:
            job = {"port": port, "scene": str(room_id), "policy": str(policy)}
            for attempt in range(3):  # the person re-drives a teach drive that left the lane
                try:
                    if args.vehicle:
                        taught = teach_vehicle(
                            room_id, network, privileged.places, policy.parent, attempt, job, args
                        )
                    else:
                        taught = teach(
                            room, driver.hash, privileged.places, out, room_id, attempt, args
                        )
                    break
                except (RuntimeError, ValueError) as error:  # off the lane, or marks refused
                    print(f"room {room_id}: {error}: re-driven", flush=True)
        if taught is None:
            print(f"room {room_id}: three teach drives gave no map; skipped", flush=True)
            continue
        taught = dataclasses.replace(taught, room=privileged.room)
        pairs = list(route_pairs(privileged, room_id, args.routes))
        maps_by = {"privileged": privileged, "taught": taught}
        for row in repeat(driver, room, maps_by, pairs, network, policy, args):
            row["condition"] = args.condition or "own light"
            with rows_path.open("a") as handle:
                handle.write(json.dumps(row) + "\n")
            print(f"room {room_id} pair {row['pair']} {row['map']}: {row['success_true']}")
    print(json.dumps(summarise(rows_path), indent=1))


def repeat(
    driver: Any,
    room: dict[str, Any],
    maps: dict[str, Any],
    pairs: list[Any],
    network: Any,
    policy: Path,
    args: Any,
) -> Iterator[dict[str, Any]]:
    """The room's (start, goal) pairs on each map, under ``args.condition``, in privnav's
    process or (``args.vehicle``) in a Vehicle; each row scored at the true place."""
    from privnav.routes import drive_route

    room_id = int(room["room"])
    if args.vehicle:
        with sim_server(room_id, args.condition) as port:
            job = {"port": port, "scene": str(room_id), "policy": str(policy)}
            yield from vehicle_routes(room_id, maps, pairs, policy.parent, job, network)
        return
    true_map = next(iter(maps.values()))
    for pair, (start, goal) in enumerate(pairs):
        true = true_map.place(goal)
        for label, network_map in maps.items():
            result = drive_route(driver, network_map, goal, start, room, args.condition)
            row = _score(result, true, network)
            yield {**row, "room": room_id, "pair": pair, "map": label}


def vehicle_routes(
    room_id: int,
    maps: dict[str, Any],
    pairs: list[Any],
    folder: Path,
    job: dict[str, Any],
    network: Any,
) -> list[dict[str, Any]]:
    """Every (start, goal) pair on each of ``maps``, driven by a donkeycar ``Vehicle`` in its
    own environment against the sim-server of ``job``; the rows, scored at the true place (the
    first map's)."""
    from privnav.navigation.drive import _intended_route
    from privnav.navigation.map import save_network_map

    true_map = next(iter(maps.values()))
    routes = []
    for label, network_map in maps.items():
        path = save_network_map(network_map, folder / f"{room_id}-{label}.npz")
        for pair, (start, goal) in enumerate(pairs):
            routes.append(
                {"id": f"{room_id}/{pair}/{label}", "pair": pair, "map_label": label,
                 "map": str(path), "goal": goal, "start": [start[0], float(start[1])]}
            )  # fmt: skip
    rows = []
    for row in _car_side({**job, "max_steps": 2500, "routes": routes}, folder / f"{room_id}"):
        label = row.pop("map_label")
        true = true_map.place(row["goal"])
        start = (row["start"][0], row["start"][1])
        outcome = {**row, "intended": _intended_route(true_map, start, true),
                   "driven": row["edges_driven"], "trail": [row["end_xy"]]}  # fmt: skip
        rows.append({**_score(outcome, true, network), "room": room_id, "map": label})
    return rows


@contextlib.contextmanager
def sim_server(room_id: int, condition: str | None) -> Iterator[int]:
    """``privnav sim-server`` serving the room (under ``condition``) in another process; its
    port."""
    import subprocess
    import sys

    extra = ["--condition", condition] if condition else []
    server = subprocess.Popen(
        [sys.executable, "-m", "privnav.cli", "sim-server", "--room", str(room_id), "--port", "0",
         *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )  # fmt: skip
    try:
        line = server.stdout.readline()  # type: ignore[union-attr]
        if "privnav sim-server:" not in line:
            raise RuntimeError(f"privnav sim-server did not start: {line!r}")
        yield int(line.strip().rsplit(":", 1)[1])
    finally:
        server.terminate()
        server.wait(timeout=60)


def _car_side(job: dict[str, Any], stem: Path) -> list[dict[str, Any]]:
    """``benchmarks/car_routes.py`` on ``job`` in donkeycar's environment
    (``PRIVNAV_DONKEY_PYTHON``, else ``.venv-donkey``); its rows."""
    import subprocess

    python = os.environ.get("PRIVNAV_DONKEY_PYTHON") or str(
        ROOT / ".venv-donkey" / "bin" / "python"
    )
    job_path, rows_path = (
        stem.with_name(stem.name + "-job.json"),
        stem.with_name(stem.name + "-rows.jsonl"),
    )
    job_path.write_text(json.dumps(job))
    rows_path.unlink(missing_ok=True)  # a job is driven whole, or again
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "OMP_NUM_THREADS": "1"}
    subprocess.run(
        [python, str(ROOT / "benchmarks" / "car_routes.py"), str(job_path), str(rows_path)],
        check=True,
        env=env,
    )
    return [json.loads(raw) for raw in rows_path.read_text().splitlines()]


def _score(result: dict[str, Any], true: Any, network: Any) -> dict[str, Any]:
    """The route's outcome, its distance and success judged at the true place."""
    goal_xy = np.array(network.edges[true.edge].pose_at(true.s_m)[:2])
    end = np.asarray(result.pop("trail")[-1])
    distance = float(np.hypot(*(end - goal_xy)))
    ok = (
        result["arrived"]
        and distance <= 0.5
        and result["driven"] == result["intended"]
        and result["max_abs_cte_m"] <= 0.2
        and result["hit"] == "none"
    )
    return {**result, "distance_true_m": round(distance, 3), "success_true": bool(ok)}


def summarise(*paths: Path, against: tuple[Path, ...] = ()) -> dict[str, Any]:
    """Success per map, and the taught minus privileged difference paired by route, with a 95 %
    bootstrap interval over rooms. With ``against`` (the same routes' rows under another
    condition, the room's own light say): each map's success there, and this condition minus
    that one, paired by route, for each map."""
    by = _success(paths)
    pairs = sorted({(room, pair) for room, pair, _ in by})
    pairs = [p for p in pairs if (*p, "taught") in by and (*p, "privileged") in by]
    taught = sum(by[(*p, "taught")] for p in pairs)
    privileged = sum(by[(*p, "privileged")] for p in pairs)
    summary: dict[str, Any] = {
        "routes": len(pairs),
        "rooms": len({p[0] for p in pairs}),
        "taught": int(taught),
        "privileged": int(privileged),
        "taught_over_privileged": round(taught / privileged, 3) if privileged else None,
        **_paired({p: by[(*p, "taught")] - by[(*p, "privileged")] for p in pairs}),
    }
    if against:
        other = _success(against)
        for label in ("taught", "privileged"):
            both = [p for p in pairs if (*p, label) in other]
            summary[f"{label}_against"] = {
                "routes": len(both),
                "here": int(sum(by[(*p, label)] for p in both)),
                "there": int(sum(other[(*p, label)] for p in both)),
                **_paired({p: by[(*p, label)] - other[(*p, label)] for p in both}),
            }
    return summary


def _success(paths: tuple[Path, ...]) -> dict[tuple[int, int, str], float]:
    rows = [json.loads(line) for path in paths for line in path.read_text().splitlines()]
    return {(r["room"], r["pair"], r["map"]): float(r["success_true"]) for r in rows}


def _paired(diff: dict[tuple[int, int], float]) -> dict[str, Any]:
    """The mean of route differences, and its 95 % bootstrap interval over rooms."""
    rooms = sorted({room for room, _ in diff})
    if not rooms:
        return {"paired_difference": None, "ci95": None}
    by_room = {room: [d for (r, _), d in diff.items() if r == room] for room in rooms}
    rng = np.random.default_rng(0)
    means = [np.mean([d for r in rng.choice(rooms, len(rooms)) for d in by_room[r]])
             for _ in range(10_000)]  # fmt: skip
    return {
        "paired_difference": round(float(np.mean(list(diff.values()))), 3),
        "ci95": [round(float(np.percentile(means, q)), 3) for q in (2.5, 97.5)],
    }


if __name__ == "__main__":
    main()
