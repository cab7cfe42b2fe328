"""``privnav waypoints map | eval | table``: a private map of hashes and place recognition."""

from __future__ import annotations

import argparse
from typing import Any


def _room(args: argparse.Namespace) -> dict[str, Any]:
    return {"preset": args.preset} if args.preset != "default" else {}


def cmd_waypoints_map(args: argparse.Namespace) -> None:
    from privnav.waypoints import DriveSpec, save_map
    from privnav.waypoints.evaluate import build_map

    hash, room = args.hash, _room(args)
    if args.run:  # the run's own camera hash and room, so its validation laps can use the map
        from privnav.config import to_mapping
        from privnav.training.runs import load_run_config

        config = load_run_config(args.run)
        hash, room = config.hash, to_mapping(config.env)
    place_map = build_map(
        hash, room, DriveSpec(throttle=args.throttle), waypoints_file=args.waypoints
    )
    path = save_map(place_map, args.out)
    print(
        f"wrote {path}: {len(place_map.s_m)} places ({place_map.hash}; no frames), "
        f"{len(place_map.waypoints)} waypoints: {', '.join(w.name for w in place_map.waypoints)}"
    )


def cmd_waypoints_eval(args: argparse.Namespace) -> None:
    from privnav.waypoints import MATCHERS, load_map
    from privnav.waypoints.evaluate import evaluate_into

    result = evaluate_into(load_map(args.map), args.out, args.matcher or MATCHERS)
    for condition in result["conditions"]:
        for matcher, scores in condition["matchers"].items():
            print(
                f"{condition['name']:>16} {matcher:>8}: recall@1 (0.5 m) {scores['recall@1_0.5m']:.3f}, "
                f"waypoints {scores['waypoints_detected']}"
            )
    print(f"wrote {args.out}/waypoints.json, waypoints.md and figures")


def cmd_waypoints_table(args: argparse.Namespace) -> None:
    from privnav.waypoints.evaluate import waypoint_table

    table = waypoint_table(
        args.hash or ["hline"],
        args.out,
        _room(args),
        n_other_rooms=args.other_rooms,
        embedding=args.embedding or (),
    )
    print(f"wrote {args.out}/waypoints.md ({table['wall_time_s'] / 60:.1f} min)")


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    from privnav.sim import PRESETS
    from privnav.waypoints.matchers import MATCHERS

    waypoints = sub.add_parser(
        "waypoints", help="semantic waypoints: a private map of hashes, place recognition"
    )
    wsub = waypoints.add_subparsers(dest="waypoints_command", required=True, metavar="STEP")
    p = wsub.add_parser("map", help="drive one expert lap; store its hashes as a map (no frames)")
    p.add_argument("--hash", default="hline", help="hash spec (default: %(default)s)")
    p.add_argument(
        "--run",
        default=None,
        help="take the hash and the room from this run folder (for `evaluate --waypoints`)",
    )
    p.add_argument("--out", required=True, help="map file (.npz; never overwritten)")
    p.add_argument(
        "--preset", default="default", choices=list(PRESETS), help="room (default: %(default)s)"
    )
    p.add_argument(
        "--waypoints",
        default=None,
        help="YAML list of {name, s_m}: your own waypoints (default: derived from the room)",
    )
    p.add_argument(
        "--throttle", type=float, default=0.6, help="expert throttle (default: %(default)s)"
    )
    p.set_defaults(func=cmd_waypoints_map)
    p = wsub.add_parser(
        "eval", help="drive query laps (other starts, lines, speeds, light, people); score"
    )
    p.add_argument("map", help="map file from `privnav waypoints map`")
    p.add_argument("--out", required=True, help="output folder (must not hold waypoints.json)")
    p.add_argument(
        "--matcher",
        action="append",
        choices=list(MATCHERS),
        help="matcher (repeatable; default: all)",
    )
    p.set_defaults(func=cmd_waypoints_eval)
    p = wsub.add_parser(
        "table", help="map and evaluate several hashes and the 16x16 thumbnail baseline"
    )
    p.add_argument(
        "--hash", action="append", default=None, help="hash spec (repeatable; default: hline)"
    )
    p.add_argument("--out", required=True, help="output folder (must not hold waypoints.json)")
    p.add_argument(
        "--preset", default="default", choices=list(PRESETS), help="room (default: %(default)s)"
    )
    p.add_argument(
        "--other-rooms",
        type=int,
        default=5,
        help="test rooms each mapped and queried as well (default: %(default)s)",
    )
    p.add_argument(
        "--embedding",
        action="append",
        default=None,
        help="hash also matched through a learned embedding trained on training rooms (repeatable)",
    )
    p.set_defaults(func=cmd_waypoints_table)
