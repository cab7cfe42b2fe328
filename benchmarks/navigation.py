"""Navigation to named places in road networks: routes between random (start, goal) pairs.

    python benchmarks/navigation.py DRIVER | RUN [RUN ...] --out DIR [--train-rooms 0]
        [--val-rooms 0] [--test-rooms 48] [--test-skip 48]
        [--routes 4] [--[no-]symmetric] [--ensemble] [--steer-gain G] [--throttle-scale 1.0]
        [--map-steer W] [--map-side-m M]
        [--expert | --expert-only]
        [--conditions]
        [--junctions [--junction-split val] [--lane-control]]

Each RUN is a command-conditioned policy (``task: network``); a DRIVER folder
(``privnav driver``, e.g. ``models/colour-grid``) drives its members as one, by its own
settings. ``--symmetric``, ``--steer-gain``, ``--map-steer`` and ``--map-side-m`` default to
the driver's settings (for plain runs, the recipe's: ``privnav.driver.RECIPE``); the room
defaults are the test protocol's (``privnav.routes``: test rooms 2000048-95, 4 routes each). For each room (the first rooms of
the train split, which every run trained in, of the validation split, to choose the navigator's
settings on, and of the test split, which none saw) a map is
made once per hash (one expert drive of every edge, hashes only; cached under ``--maps``), and
the same (start, goal) pairs, seeded by the room (no start within 1 m of its goal), are driven
by every run: the navigator
localises, plans and commands, the policy drives (:func:`privnav.navigation.navigate`;
``--symmetric``: averaged with its own mirror image; ``--ensemble``: the RUNs drive as one
driver, their actions averaged each frame; ``--steer-gain``: the steering scaled;
``--throttle-scale``: the throttle scaled, the car slower than it was trained;
``--map-steer W``: the steering blended with the mapping expert's where the navigator believes
the car is, ``(1 - W) * driver + W * map``, on maps that hold steering; ``--map-side-m M``:
maps with side passes M m left and right of the centreline, matched at each place's mean over
them). A route
succeeds when the car stops within 0.5 m of the goal, by the intended route, within 0.2 m of the
lane on every edge and without a collision. ``--expert`` adds the command-obeying expert driven
by the same navigator (the navigator's upper bound, per hash; ``--expert-only``: it alone);
``--conditions`` repeats the test rooms for the first run under dim and bright light and with
two people walking; ``--junctions`` tells each run each branch at every decision junction of
the test rooms (or ``--junction-split val`` rooms, to choose a recipe on; with
``--junction-skip 16``, the validation rooms after the first 16, that nothing was chosen on),
without the navigator (does the policy take the branch it is told?); ``--lane-control``
drives each run 4 m along the middle of every edge of the same rooms, away from junctions (the
lane lost there, the control for the junction trials' lane losses); ``--untape-other-branch``
repeats ``--junctions`` with the other branch's tape left off the floor (the masking
ablation); ``--routes 0`` drives no routes, ``--train-rooms 0`` (or ``--test-rooms 0``) none in
that split; ``--test-skip 8`` drives the test rooms after the first 8 (``--val-skip``: the
validation rooms).

Writes ``routes.jsonl`` (one line per route; the run resumes from it), ``navigation.json`` and
``navigation.md`` (success with a 95 % bootstrap CI clustered by room, junction decisions,
localisation near junctions, time to goal, and the navigator's cost per frame).
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import time
from pathlib import Path
from typing import Any

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core, as on the car
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

from privnav.routes import CONDITIONS, TEST_ROOMS, summarise, table
from privnav.routes import read_rows as _jsonl
from privnav.routes import room_map as _map
from privnav.routes import route_pairs as _pairs


def _drive(
    driver: str,
    network_map: Any,
    room: dict[str, Any],
    start: Any,
    goal: str,
    condition: str,
    options: Any,
) -> dict[str, Any]:
    from privnav.navigation import command_expert, drive_to, make_network_env, navigate
    from privnav.navigation.drivers import DriveOptions

    extra = CONDITIONS.get(condition, {})
    if driver.startswith("expert:"):
        env = make_network_env(network_map.hash, room, max_steps=options.max_steps)
        try:
            # the expert steers itself, at the map's own pace
            expert_options = DriveOptions(max_steps=options.max_steps, navigator=options.navigator)
            return drive_to(
                env, room, network_map, goal, command_expert(env), start, 0, expert_options
            )
        finally:
            env.close()
    return navigate(
        driver.split("+"),  # one run, or an ensemble's runs
        network_map,
        goal,
        start=start,
        options=options,
        room=room,
        scene_overrides=extra.get("scene"),
        distribution=extra.get("distribution"),
    )


@functools.cache
def _model(run: str) -> Any:
    """A run's model, loaded once for all its rooms."""
    from privnav.training.runs import load_model

    return load_model(run)


def _junction_trials(
    run: str, room: dict[str, Any], network_map: Any, announce_m: float, untape_other: bool = False
) -> list[dict[str, Any]]:
    """The policy told each branch at each decision junction of the room: starts 3 and 4 m
    before the junction, the env announcing the branch's command (no navigator), driven until
    the branch taken is known (or the lane is lost). ``untape_other``: the masking ablation,
    the same trials in the same room with the other branches' tape left off the floor
    (``TrackConfig.untaped_edges``), so the junction looks like a road going on."""
    from privnav.config import merge
    from privnav.navigation import make_network_env, reset_options

    model = _model(run)

    def env_for(untaped: list[str]) -> Any:
        scene = merge(room.get("scene") or {}, {"track": {"untaped_edges": untaped}})
        where = {**room, "scene": scene} if untaped else room
        return make_network_env(network_map.hash, where, max_steps=400, announce_m=announce_m)

    shared = None if untape_other else env_for([])
    trials = []
    try:
        for edge, spec in network_map.edges.items():
            if len(spec["successors"]) < 2:
                continue
            for branch in spec["successors"]:
                untaped = [b for b in spec["successors"] if b != branch] if untape_other else []
                env = shared or env_for(untaped)  # (a masked room is a room of its own)
                for before in (3.0, 4.0):
                    s0 = max(0.0, spec["length_m"] - before)
                    obs, info = env.reset(options=reset_options(room, route=[edge, branch], s_m=s0))
                    taken = None
                    for _ in range(400):
                        action, _ = model.predict(obs, deterministic=True)
                        obs, _, terminated, truncated, info = env.step(action)
                        if len(info["edges_driven"]) > 1:
                            taken = info["edges_driven"][1]
                            break
                        if terminated or truncated:
                            break
                    trials.append(
                        {
                            "edge": edge,
                            "command": spec["commands"][branch],
                            "intended": branch,
                            "taken": taken,
                            "before_m": before,
                            # where it ended: the edge and metres along it, and the cte there
                            "end_edge": info["edge"],
                            "end_s_m": round(float(info["edge_s"]), 3),
                            "end_cte_m": round(float(info["cte"]), 3),
                            **({"untaped": untaped} if untape_other else {}),
                        }
                    )
                if env is not shared:
                    env.close()
    finally:
        if shared is not None:
            shared.close()
    return trials


LANE_TRIAL_M = 4.0
"""A lane-control trial drives this far (as far as a junction trial's start is from its
junction)."""


def _lane_trials(
    run: str, room: dict[str, Any], network_map: Any, announce_m: float
) -> list[dict[str, Any]]:
    """The control for the junction trials: the same policy driving ``LANE_TRIAL_M`` along the
    middle of each edge long enough to hold that stretch away from any junction (1.5 m clear
    of its end, where a command could be given, and of its start), starts on the centreline as
    there; ``lost``: the lane was left (or the car hit something) before the stretch's end."""
    from privnav.navigation import make_network_env, reset_options
    from privnav.sim.network import ANNOUNCE_M, HOLD_M

    model = _model(run)
    env = make_network_env(network_map.hash, room, max_steps=400, announce_m=announce_m)
    trials = []
    try:
        for edge, spec in network_map.edges.items():
            room_m = spec["length_m"] - ANNOUNCE_M - HOLD_M - LANE_TRIAL_M
            if room_m < 1.0:
                continue
            for share in (0.25, 0.75):
                s0 = HOLD_M + share * room_m
                obs, info = env.reset(options=reset_options(room, edge=edge, s_m=s0))
                lost = True
                for _ in range(400):
                    action, _ = model.predict(obs, deterministic=True)
                    obs, _, terminated, truncated, info = env.step(action)
                    if info["edge"] == edge and info["edge_s"] - s0 >= LANE_TRIAL_M:
                        lost = False
                        break
                    if terminated or truncated:
                        break
                trials.append(
                    {
                        "edge": edge,
                        "start_s_m": round(s0, 3),
                        "lost": lost,
                        "driven_m": round(float(info["edge_s"]) - s0, 3),
                        "end_cte_m": round(float(info["cte"]), 3),
                    }
                )
    finally:
        env.close()
    return trials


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


def _label(run: str, config: Any) -> str:
    return f"{Path(run).name.rsplit('-s', 1)[0]} ({config.hash})"


def main() -> None:
    from privnav.navigation import ARRIVE_FRAMES, ARRIVE_PAST_M

    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "runs",
        nargs="+",
        help="runs trained with task: network, or one driver folder (its members drive as one)",
    )
    parser.add_argument("--out", required=True, help="output folder (resumes routes.jsonl)")
    parser.add_argument("--maps", default="runs/nav-maps", help="map cache (default: %(default)s)")
    parser.add_argument(
        "--train-rooms", type=int, default=0, help="train rooms routes drive (default: 0, none)"
    )
    parser.add_argument(
        "--val-rooms",
        type=int,
        default=0,
        help="validation rooms routes drive (default: %(default)s): to choose the navigator's "
        "settings on, not the test rooms",
    )
    parser.add_argument(
        "--test-rooms",
        type=int,
        default=TEST_ROOMS[1],
        help="test rooms routes drive (default: %(default)s, the protocol's; 0: none)",
    )
    parser.add_argument(
        "--test-skip",
        type=int,
        default=TEST_ROOMS[0],
        help="skip the test split's first N rooms for routes (default: %(default)s)",
    )
    parser.add_argument(
        "--val-skip",
        type=int,
        default=0,
        help="skip the validation split's first N rooms for routes (default: %(default)s)",
    )
    parser.add_argument("--routes", type=int, default=4, help="routes per room")
    parser.add_argument(
        "--odometry",
        action="store_true",
        help="the navigator's motion model moves at the policy's car's own speed (wheel "
        "odometry), not the mapping drive's (the expert drives at the mapping pace)",
    )
    parser.add_argument(
        "--arrive-frames",
        type=int,
        default=ARRIVE_FRAMES,
        help="frames in a row the estimate must be at the goal before arrival (default: "
        "%(default)s)",
    )
    parser.add_argument(
        "--arrive-past-m",
        type=float,
        default=ARRIVE_PAST_M,
        help="arrival only while the estimate is at most this far past the goal [m] (default: "
        "%(default)s)",
    )
    parser.add_argument(
        "--symmetric",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="each policy drives averaged with its own mirror image (the hash's channels "
        "mirrored, left and right swapped, the steering negated back; default: the driver's)",
    )
    parser.add_argument(
        "--ensemble",
        action="store_true",
        help="the RUNs drive as one driver, their actions averaged each frame (with "
        "--symmetric, each policy's averaged with its mirror's first)",
    )
    parser.add_argument(
        "--steer-gain",
        type=float,
        default=None,
        help="the driver's steering multiplied by this and clipped to [-1, 1] (default: the "
        "driver's)",
    )
    parser.add_argument(
        "--throttle-scale",
        type=float,
        default=1.0,
        help="the driver's throttle multiplied by this, in (0, 1]: the car slower than it was "
        "trained to drive (default: %(default)s)",
    )
    parser.add_argument(
        "--map-steer",
        type=float,
        default=None,
        metavar="W",
        help="the driver's steering blended with the map's where the navigator believes the "
        "car is: (1 - W) * driver + W * map, W in [0, 1] (default: the driver's)",
    )
    parser.add_argument(
        "--map-side-m",
        type=float,
        default=None,
        metavar="M",
        help="make the maps with side passes M m left and right of the centreline (the "
        "navigator matches each place's mean over its passes); a --maps cache holds maps of one "
        "kind (default: the driver's; 0: the centreline alone)",
    )
    parser.add_argument(
        "--map-steer-follow-only",
        action="store_true",
        help="--map-steer only while the navigator's command is follow (the policy alone at a "
        "commanded junction)",
    )
    parser.add_argument("--expert", action="store_true", help="add the command-obeying expert")
    parser.add_argument(
        "--expert-only",
        action="store_true",
        help="drive the routes with the command-obeying expert alone (the runs give its hashes)",
    )
    parser.add_argument("--conditions", action="store_true", help="dim, bright, people (run 1)")
    parser.add_argument(
        "--junctions",
        action="store_true",
        help="also tell each run each branch at every decision junction (--junction-split rooms)",
    )
    parser.add_argument(
        "--junction-split",
        choices=("train", "val", "test"),
        default="test",
        help="the split whose rooms --junctions tries (val: to choose a recipe on; default: "
        "%(default)s)",
    )
    parser.add_argument(
        "--junction-rooms", type=int, default=None, help="rooms --junctions tries (--test-rooms)"
    )
    parser.add_argument(
        "--junction-skip",
        type=int,
        default=0,
        help="skip the --junction-split's first N rooms (val with 16: validation rooms that no "
        "recipe was chosen on; default: %(default)s)",
    )
    parser.add_argument(
        "--untape-other-branch",
        action="store_true",
        help="--junctions as the masking ablation: each trial's room drawn without the other "
        "branch's tape (the same room otherwise), summarised apart",
    )
    parser.add_argument(
        "--lane-control",
        action="store_true",
        help="also drive each run 4 m along the middle of every edge of the --junction-split "
        "rooms, away from junctions: the lane lost there, beside the junction trials' rate",
    )
    args = parser.parse_args()
    from privnav.driver import is_driver, load_driver

    driver = load_driver(args.runs[0])  # a driver folder, or a run by the recipe's settings
    if is_driver(args.runs[0]):
        if len(args.runs) > 1:
            parser.error(f"a driver folder drives alone; got {len(args.runs)} arguments")
        args.runs = [str(m) for m in driver.members]
        args.ensemble = len(args.runs) > 1
    own = driver.settings
    if args.expert_only or args.expert:  # the map's steering blends a policy's, not the expert's
        own = own.override(map_steer=0.0)
    for field in ("symmetric", "steer_gain", "map_steer", "map_side_m"):
        if getattr(args, field) is None:
            setattr(args, field, getattr(own, field))
    for name in (
        "train_rooms",
        "val_rooms",
        "test_rooms",
        "test_skip",
        "val_skip",
        "routes",
        "junction_skip",
    ):
        if getattr(args, name) < 0:
            parser.error(f"--{name.replace('_', '-')} must be >= 0; got {getattr(args, name)}")
    if not args.steer_gain > 0:
        parser.error(f"--steer-gain must be > 0; got {args.steer_gain}")
    if not 0 < args.throttle_scale <= 1:
        parser.error(f"--throttle-scale must be in (0, 1]; got {args.throttle_scale}")
    if not 0 <= args.map_steer <= 1:
        parser.error(f"--map-steer must be in [0, 1]; got {args.map_steer}")
    if not args.map_side_m >= 0:
        parser.error(f"--map-side-m must be >= 0 m; got {args.map_side_m}")
    if args.map_steer_follow_only and not args.map_steer:
        parser.error("--map-steer-follow-only needs --map-steer W > 0")
    if args.map_steer and (args.expert or args.expert_only):
        parser.error("--map-steer blends a policy's steering; got --expert or --expert-only")
    if args.arrive_frames < 1 or not args.arrive_past_m > 0:
        parser.error(
            "--arrive-frames must be >= 1 and --arrive-past-m > 0; got "
            f"{args.arrive_frames} and {args.arrive_past_m}"
        )
    n_rooms_of = {"train": args.train_rooms, "val": args.val_rooms, "test": args.test_rooms}
    route_splits = [split for split, n in n_rooms_of.items() if n > 0]  # 0: that split skipped
    if args.conditions and not args.test_rooms:
        parser.error("--conditions drives test rooms; got --test-rooms 0")
    if args.ensemble and (args.junctions or args.lane_control or args.untape_other_branch):
        parser.error("--ensemble drives routes only; got --junctions or --lane-control")
    if args.ensemble and len(args.runs) < 2:
        parser.error(f"--ensemble needs at least 2 runs; got {len(args.runs)}")
    if (args.junctions or args.lane_control) and not (args.junction_rooms or args.test_rooms):
        parser.error("--junctions and --lane-control need --junction-rooms (or --test-rooms) >= 1")

    from privnav.config import to_mapping
    from privnav.sim.rooms import room_ids
    from privnav.training.runs import load_run_config

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    done_file = out / "routes.jsonl"
    rows = _jsonl(done_file)
    done = {(r["driver"], r["room"], r["pair"], r["condition"]) for r in rows}
    jobs: list[tuple[str, str, str, str, str]] = []  # driver, label, hash, split, condition
    configs = {run: load_run_config(run) for run in args.runs}
    hashes = sorted({config.hash for config in configs.values()})
    if args.ensemble and len(hashes) > 1:
        parser.error(f"--ensemble needs runs of one hash; got {', '.join(hashes)}")
    # driver, label, hash: each run, or the ensemble's runs joined by "+"
    drivers = [(run, _label(run, config), config.hash) for run, config in configs.items()]
    if args.ensemble:
        _, label, hash = drivers[0]
        drivers = [("+".join(args.runs), f"{label} ensemble of {len(args.runs)}", hash)]
    for driver, label, hash in drivers:
        for split in route_splits if args.routes and not args.expert_only else ():
            jobs.append((driver, label, hash, split, "normal"))
    if args.expert or args.expert_only:
        for hash in dict.fromkeys(c.hash for c in configs.values()):
            for split in route_splits:
                jobs.append(
                    (f"expert:{hash}", f"expert + navigator ({hash})", hash, split, "normal")
                )
    if args.conditions:
        driver, label, hash = drivers[0]
        for condition in CONDITIONS:
            jobs.append((driver, label, hash, "test", condition))
    base = to_mapping(next(iter(configs.values())).env)
    from privnav.navigation.drivers import DriveOptions

    options = DriveOptions(
        max_steps=2500,
        odometry=args.odometry,
        navigator={"arrive_frames": args.arrive_frames, "arrive_past_m": args.arrive_past_m},
        symmetric=args.symmetric,
        steer_gain=args.steer_gain,
        throttle_scale=args.throttle_scale,
        map_steer=args.map_steer,
        map_steer_follow_only=args.map_steer_follow_only,
    )
    costs = []
    start_time = time.time()
    with done_file.open("a") as log:
        for driver, label, hash, split, condition in jobs:
            skip = {"test": args.test_skip, "val": args.val_skip}.get(split, 0)
            for room_id in room_ids(split, n_rooms_of[split], skip):
                room = {**base, "room": room_id}
                network_map = _map(hash, room, Path(args.maps), args.map_side_m)
                if len(costs) < 3:
                    costs.append(_navigator_cost(network_map, network_map.places[0].name))
                for k, (start, goal) in enumerate(_pairs(network_map, room_id, args.routes)):
                    if (driver, room_id, k, condition) in done:
                        continue
                    result = _drive(driver, network_map, room, start, goal, condition, options)
                    result.pop("trail")
                    row = {
                        "driver": driver,
                        "label": label,
                        "split": split,
                        "condition": condition,
                        "room": room_id,
                        "network": network_map.network,
                        "pair": k,
                        **({"map_steer": args.map_steer} if args.map_steer else {}),
                        **({"map_steer_follow_only": True} if args.map_steer_follow_only else {}),
                        **({"map_side_m": args.map_side_m} if args.map_side_m else {}),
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
    summary = summarise(rows, Path(args.maps))
    junction_file = out / "junctions.jsonl"
    trials = _jsonl(junction_file)
    split, n_rooms = args.junction_split, args.junction_rooms or args.test_rooms

    def try_rooms(path: Path, rows: list[dict[str, Any]], done: Any, trials_of: Any, tag: str):
        """Each run in each --junction-split room not ``done`` yet: ``trials_of(run, room, map,
        announce_m)``'s rows, appended to ``rows`` and to ``path`` (so an interrupted run
        resumes)."""
        with path.open("a") as log:
            for run, config in configs.items():
                for room_id in room_ids(split, n_rooms, args.junction_skip):
                    if done(run, room_id):
                        continue
                    room = {**base, "room": room_id}
                    network_map = _map(config.hash, room, Path(args.maps), args.map_side_m)
                    for trial in trials_of(run, room, network_map, config.env.announce_m):
                        row = {"driver": run, "label": _label(run, config) + tag, "split": split}
                        rows.append({**row, "room": room_id, **trial})
                        log.write(json.dumps(rows[-1]) + "\n")

    if args.junctions:
        masked = args.untape_other_branch
        tried = {(t["driver"], t["room"], "untaped" in t) for t in trials}
        try_rooms(
            junction_file,
            trials,
            lambda run, room_id: (run, room_id, masked) in tried,
            functools.partial(_junction_trials, untape_other=masked),
            " [other branch untaped]" if masked else "",
        )
    lane_file = out / "lane.jsonl"
    lane_rows = _jsonl(lane_file)
    if args.lane_control:
        tried_lane = {(t["driver"], t["room"]) for t in lane_rows}
        try_rooms(
            lane_file,
            lane_rows,
            lambda run, room_id: (run, room_id) in tried_lane,
            _lane_trials,
            "",
        )
    lane_summary = {}
    for label, split in dict.fromkeys((t["label"], t["split"]) for t in lane_rows):
        mine = [t for t in lane_rows if t["label"] == label and t["split"] == split]
        lane_summary[f"{label} | {split}"] = {
            "trials": len(mine),
            "lost": sum(t["lost"] for t in mine),
        }
    junction_summary: dict[str, Any] = {}

    def trial_key(t: dict[str, Any]) -> tuple[str, str]:
        return t["label"], t.get("split", "test")  # (earlier trials were all in test rooms)

    for key in dict.fromkeys(map(trial_key, trials)):
        mine = [t for t in trials if trial_key(t) == key]
        label = f"{key[0]} | {key[1]}"
        obeyed = [t["taken"] == t["intended"] for t in mine if t["taken"] is not None]
        junction_summary[label] = {
            "trials": len(mine),
            "branch_reached": len(obeyed),
            "obeyed": int(sum(obeyed)),
            "by_command": {
                c: [
                    int(
                        sum(
                            t["taken"] == t["intended"]
                            for t in mine
                            if t["command"] == c and t["taken"]
                        )
                    ),
                    sum(1 for t in mine if t["command"] == c and t["taken"]),
                ]
                for c in sorted({t["command"] for t in mine})
            },
        }
    report = {
        "summary": summary,
        "junction_trials": junction_summary,
        "lane_control": lane_summary,
        "navigator_ms_per_frame": [round(c, 3) for c in costs],
        "settings": vars(args),
    }
    (out / "navigation.json").write_text(json.dumps(report, indent=2) + "\n")
    md = table(summary)
    md += (
        f"\nNavigator (localisation + planning) per frame, one core, median over 300 frames of "
        f"three maps: {', '.join(f'{c:.2f}' for c in costs)} ms.\n"
    )
    if junction_summary:
        md += (
            "\nThe policy told each branch at every decision junction (label | rooms; starts 3 "
            "and 4 m before it, the env's command, no navigator): branch taken as told / "
            "branch reached (by command)\n\n"
        )
        for label, row in junction_summary.items():
            commands = ", ".join(f"{c} {a}/{b}" for c, (a, b) in row["by_command"].items())
            md += (
                f"- {label}: {row['obeyed']}/{row['branch_reached']} ({commands}); the lane lost "
                f"before the branch in {row['trials'] - row['branch_reached']} of {row['trials']}\n"
            )
    if lane_summary:
        md += (
            f"\nThe control (label | rooms): the lane lost within {LANE_TRIAL_M:.0f} m of a start "
            "on the centreline mid-edge, away from any junction\n\n"
        )
        for label, row in lane_summary.items():
            md += f"- {label}: {row['lost']} of {row['trials']}\n"
    (out / "navigation.md").write_text(md)
    print(md)


if __name__ == "__main__":
    main()
