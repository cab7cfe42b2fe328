"""``privnav navmap`` and ``privnav navigate``: a map of a road network, and a drive to a place."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any


def _room(args: argparse.Namespace, env_fields: dict[str, Any]) -> dict[str, Any]:
    room = dict(env_fields)
    if args.room is not None:
        room["room"] = int(args.room)
    elif args.network:
        scene = dict(room.get("scene") or {})
        scene["track"] = {**dict(scene.get("track") or {}), "network": args.network}
        room["scene"] = scene
    return room


def cmd_navmap(args: argparse.Namespace) -> None:
    from privnav.config import to_mapping
    from privnav.navigation import build_network_map, save_network_map
    from privnav.runs import load_run_config

    config = load_run_config(args.run)
    room = _room(args, to_mapping(config.env))
    if not args.side_m >= 0:
        raise ValueError(f"--side-m must be >= 0 m; got {args.side_m}")
    sides = (-args.side_m, args.side_m) if args.side_m else ()
    network_map = build_network_map(config.hash, room, side_m=sides)
    path = save_network_map(network_map, args.out)
    print(
        f"wrote {path}: {len(network_map.s_m)} frames of {config.hash} hashes (no frames"
        f"{f'; side passes at {list(sides)} m' if sides else ''}), edges "
        f"{', '.join(network_map.edge_names)}; places: "
        f"{', '.join(p.name for p in network_map.places)}"
    )


def cmd_navigate(args: argparse.Namespace) -> None:
    from privnav.navigation import draw_route, load_network_map, navigate

    network_map = load_network_map(args.map)
    room = dict(network_map.room)
    if args.room is not None:
        room = {**{k: v for k, v in room.items() if k != "room"}, "room": int(args.room)}

    def say(step: int, decision: Any) -> None:
        print(
            f"  [{step / 15:6.1f} s] on {decision.edge} at {decision.s_m:4.1f} m: {decision.announcement}"
        )

    start = (args.from_edge, args.from_s) if args.from_edge else None
    runs = [args.run, *(args.ensemble or [])]
    print(f"to {args.to}: driving {' + '.join(runs)} on {network_map.hash}")
    result = navigate(
        runs,
        network_map,
        args.to,
        start=start,
        seed=args.seed,
        on_decision=say,
        room=room,
        symmetric=args.symmetric,
        steer_gain=args.steer_gain,
        throttle_scale=args.throttle_scale,
        map_steer=args.map_steer,
        map_steer_follow_only=args.map_steer_follow_only,
    )
    verdict = "reached" if result["success"] else "NOT reached"
    print(
        f"{args.to} {verdict}: stopped {result['distance_to_goal_m']} m from it after "
        f"{result['time_s']} s via {' > '.join(result['driven'])} (planned "
        f"{' > '.join(result['intended'])}); max |cte| {result['max_abs_cte_m']} m, hit "
        f"{result['hit']}; localised within 0.5 m on {result['localisation_within_0.5m']:.0%} "
        "of frames"
    )
    out = Path(args.out) if args.out else Path(args.run) / "navigate"
    out.mkdir(parents=True, exist_ok=True)
    stem = (
        f"to-{args.to.replace(' ', '_')}-seed{args.seed}"
        + (f"-ensemble{len(runs)}" if len(runs) > 1 else "")
        + ("-symmetric" if args.symmetric else "")
        + (f"-gain{args.steer_gain:g}" if args.steer_gain != 1.0 else "")
        + (f"-throttle{args.throttle_scale:g}" if args.throttle_scale != 1.0 else "")
        + (f"-mapsteer{args.map_steer:g}" if args.map_steer else "")
        + ("-followonly" if args.map_steer and args.map_steer_follow_only else "")
    )
    picture = draw_route(network_map, result, out / f"{stem}.png")
    (out / f"{stem}.json").write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {picture} and {out / f'{stem}.json'}")


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    from privnav.sim.network import NETWORKS

    p = sub.add_parser(
        "navmap", help="drive every edge of a road network once; store its hashes as a map"
    )
    p.add_argument("run", help="a run trained with task: network (its hash and room settings)")
    p.add_argument("--out", required=True, help="map file (.npz; never overwritten)")
    p.add_argument(
        "--side-m",
        type=float,
        default=0.0,
        metavar="M",
        help="drive every edge again M m left and right of the centreline and keep those "
        "hashes too: the navigator matches each place's mean over its passes, and finds a car off "
        "the centreline (default: %(default)s, the centreline alone)",
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument("--room", type=int, default=None, help="a room id of a split (e.g. 2000000)")
    where.add_argument(
        "--network",
        choices=[n for n in NETWORKS if n != "loop"],
        default=None,
        help="the run's own room with this network taped in it",
    )
    p.set_defaults(func=cmd_navmap)
    p = sub.add_parser(
        "navigate", help="drive a command-conditioned run to a named place, from hashes only"
    )
    p.add_argument("run", help="a run trained with task: network")
    p.add_argument("--map", required=True, help="the room's map from `privnav navmap`")
    p.add_argument("--to", required=True, help="a place on the map (e.g. sofa, dock)")
    p.add_argument("--from-edge", default=None, help="start edge (default: a seeded random one)")
    p.add_argument("--from-s", type=float, default=0.5, help="start metres along it")
    p.add_argument("--seed", type=int, default=0, help="seed of the random start")
    p.add_argument(
        "--room", type=int, default=None, help="the room the car is in (default: the map's)"
    )
    p.add_argument(
        "--symmetric",
        action="store_true",
        help="drive with the policy averaged with its own mirror image (the hash's cells and "
        "left/right swapped, the steering negated back): twice the policy's cost a frame",
    )
    p.add_argument(
        "--ensemble",
        nargs="+",
        default=None,
        metavar="RUN",
        help="more runs of the same hash that drive with RUN as one: their actions averaged "
        "each frame (each run's cost a frame)",
    )
    p.add_argument(
        "--steer-gain",
        type=float,
        default=1.0,
        help="multiply the driver's steering by this, clipped to [-1, 1] (default: %(default)s)",
    )
    p.add_argument(
        "--throttle-scale",
        type=float,
        default=1.0,
        help="multiply the driver's throttle by this, in (0, 1]: the car slower than it was "
        "trained to drive (default: %(default)s)",
    )
    p.add_argument(
        "--map-steer",
        type=float,
        default=0.0,
        metavar="W",
        help="blend the driver's steering with the mapping expert's where the navigator "
        "believes the car is: (1 - W) * driver + W * map, W in [0, 1]; the map must hold "
        "steering (maps made from stop 48 on; from stop 49 on they also steer toward the "
        "commanded branch before a junction) (default: %(default)s)",
    )
    p.add_argument(
        "--map-steer-follow-only",
        action="store_true",
        help="the map's steering only while the command is follow: at a junction whose branch "
        "is commanded the policy steers alone",
    )
    p.add_argument("--out", default=None, help="folder for the route's picture and JSON")
    p.set_defaults(func=cmd_navigate)
