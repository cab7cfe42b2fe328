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


def cmd_driver(args: argparse.Namespace) -> None:
    from privnav.driver import load_driver, make_driver, recipe_for
    from privnav.training.runs import holds_run, load_run_config

    first = args.runs[0]
    task = load_run_config(first).task if holds_run(first) else "network"
    settings = recipe_for(task).override(
        symmetric=args.symmetric,
        steer_gain=args.steer_gain,
        map_steer=args.map_steer,
        map_side_m=args.side_m,
    )
    provenance: dict[str, Any] = {}
    for item in args.provenance or []:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ValueError(f"--provenance: expected KEY=VALUE; got {item!r}")
        provenance[key] = value
    card = Path(args.card).read_text() if args.card else None
    path = make_driver(args.runs, args.out, settings, provenance, card, args.half_precision)
    driver = load_driver(path)
    print(
        f"wrote {path}: {len(driver.members)} policies of {driver.hash} on "
        f"{driver.camera_height_px}x{driver.camera_width_px} frames; {driver.settings}"
    )


def cmd_navmap(args: argparse.Namespace) -> None:
    from privnav.config import to_mapping
    from privnav.driver import load_driver
    from privnav.navigation import build_network_map, save_network_map
    from privnav.training.runs import load_run_config

    if args.from_drive is not None or args.graph is not None:
        _navmap_from_drive(args)
        return
    if args.driver is None:
        raise ValueError("navmap: give a driver (or --from-drive RECORDING --graph GRAPH.yaml)")
    driver = load_driver(args.driver)
    config = load_run_config(driver.members[0])
    room = _room(args, to_mapping(config.env))
    if args.side_m is not None and not args.side_m >= 0:
        raise ValueError(f"--side-m must be >= 0 m; got {args.side_m}")
    sides = driver.settings.override(map_side_m=args.side_m).map_sides
    network_map = build_network_map(config.hash, room, side_m=sides)
    path = save_network_map(network_map, args.out)
    print(
        f"wrote {path}: {len(network_map.s_m)} frames of {config.hash} hashes (no frames"
        f"{f'; side passes at {list(sides)} m' if sides else ''}), edges "
        f"{', '.join(network_map.edge_names)}; places: "
        f"{', '.join(p.name for p in network_map.places)}"
    )


def _navmap_from_drive(args: argparse.Namespace) -> None:
    from privnav.navigation import save_network_map
    from privnav.navigation.teach import load_graph, map_from_drive

    if args.from_drive is None or args.graph is None:
        raise ValueError("navmap: --from-drive RECORDING and --graph GRAPH.yaml go together")
    network_map = map_from_drive(args.from_drive, load_graph(args.graph), args.passes or ())
    if args.driver is not None:
        from privnav.driver import load_driver

        driver = load_driver(args.driver)
        if driver.hash != network_map.hash:
            raise ValueError(
                f"the recording holds {network_map.hash!r} hashes; {args.driver} sees "
                f"{driver.hash!r}: record the drive with the driver's hash"
            )
    path = save_network_map(network_map, args.out)
    print(
        f"wrote {path}: {len(network_map.s_m)} frames of a taught drive ({network_map.hash}; "
        f"no frames; {len(network_map.side_m)} side passes), edges {', '.join(network_map.edge_names)}; places: "
        f"{', '.join(p.name for p in network_map.places) or 'none'}"
    )


def cmd_navigate(args: argparse.Namespace) -> None:
    from privnav.driver import load_driver
    from privnav.navigation import draw_route, load_network_map, navigate

    driver = load_driver(args.driver)
    settings = driver.settings.override(
        symmetric=args.symmetric, steer_gain=args.steer_gain, map_steer=args.map_steer
    )
    network_map = load_network_map(args.map)
    room = dict(network_map.room)
    if args.room is not None:
        room = {**{k: v for k, v in room.items() if k != "room"}, "room": int(args.room)}

    def say(step: int, decision: Any) -> None:
        print(
            f"  [{step / 15:6.1f} s] on {decision.edge} at {decision.s_m:4.1f} m: {decision.announcement}"
        )

    start = (args.from_edge, args.from_s) if args.from_edge else None
    runs = [*driver.members, *(args.ensemble or [])]
    how = [f"{len(runs)} policies averaged" if len(runs) > 1 else "one policy"]
    how += ["each with its mirror image"] if settings.symmetric else []
    how += [f"steering x {settings.steer_gain:g}"] if settings.steer_gain != 1.0 else []
    how += [f"map steering {settings.map_steer:g}"] if settings.map_steer else []
    print(f"to {args.to}: driving {driver.name} ({', '.join(how)}) on {network_map.hash}")
    result = navigate(
        runs,
        network_map,
        args.to,
        start=start,
        seed=args.seed,
        options=settings.drive_options(
            throttle_scale=args.throttle_scale, map_steer_follow_only=args.map_steer_follow_only
        ),
        on_decision=say,
        room=room,
    )
    verdict = "reached" if result["success"] else "NOT reached"
    print(
        f"{args.to} {verdict}: stopped {result['distance_to_goal_m']} m from it after "
        f"{result['time_s']} s via {' > '.join(result['driven'])} (planned "
        f"{' > '.join(result['intended'])}); max |cte| {result['max_abs_cte_m']} m, hit "
        f"{result['hit']}; localised within 0.5 m on {result['localisation_within_0.5m']:.0%} "
        "of frames"
    )
    out = Path(args.out) if args.out else Path("runs") / "navigate" / driver.name
    out.mkdir(parents=True, exist_ok=True)
    own = driver.settings  # the file name says what differs from the driver's own recipe
    stem = (
        f"to-{args.to.replace(' ', '_')}-seed{args.seed}"
        + (f"-ensemble{len(runs)}" if args.ensemble else "")
        + (f"-symmetric{int(settings.symmetric)}" if settings.symmetric != own.symmetric else "")
        + (f"-gain{settings.steer_gain:g}" if settings.steer_gain != own.steer_gain else "")
        + (f"-throttle{args.throttle_scale:g}" if args.throttle_scale != 1.0 else "")
        + (f"-mapsteer{settings.map_steer:g}" if settings.map_steer != own.map_steer else "")
        + ("-followonly" if settings.map_steer and args.map_steer_follow_only else "")
    )
    picture = draw_route(network_map, result, out / f"{stem}.png")
    (out / f"{stem}.json").write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {picture} and {out / f'{stem}.json'}")


def _driver_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """``privnav driver``."""
    from privnav.driver import LANE_RECIPE, RECIPE

    p = sub.add_parser(
        "driver",
        help="bundle trained runs and the settings they drive by into one driver folder",
    )
    p.add_argument(
        "runs",
        nargs="+",
        metavar="RUN",
        help="finished runs of one task: network (for navmap and navigate) or loop (a lane "
        "driver, for evaluate --suite)",
    )
    p.add_argument("--out", required=True, help="the driver folder (never overwritten)")
    p.add_argument(
        "--symmetric",
        action=argparse.BooleanOptionalAction,
        default=None,
        help=f"each policy averaged with its mirror image (default: {RECIPE.symmetric}; "
        f"lane: {LANE_RECIPE.symmetric})",
    )
    p.add_argument(
        "--steer-gain",
        type=float,
        default=None,
        help=f"steering gain (default: {RECIPE.steer_gain}; lane: {LANE_RECIPE.steer_gain})",
    )
    p.add_argument(
        "--map-steer",
        type=float,
        default=None,
        metavar="W",
        help=f"weight of the map's steering (default: {RECIPE.map_steer}; lane: no map)",
    )
    p.add_argument(
        "--side-m",
        type=float,
        default=None,
        metavar="M",
        help=f"side passes of the maps it drives on, m (default: {RECIPE.map_side_m}; lane: no "
        "map)",
    )
    p.add_argument("--card", default=None, help="a Markdown model card to ship with it")
    p.add_argument(
        "--half-precision",
        action="store_true",
        help="store the weights as float16: less than half the size, actions within ~1e-3",
    )
    p.add_argument(
        "--provenance",
        action="append",
        metavar="KEY=VALUE",
        help="what the settings were chosen on, the config, figures (repeatable)",
    )
    p.set_defaults(func=cmd_driver)


def _navmap_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """``privnav navmap``."""
    from privnav.driver import RECIPE
    from privnav.sim.network import NETWORKS

    p = sub.add_parser(
        "navmap",
        help="drive every edge of a road network once and store its hashes as a map (or make "
        "the map from a person's recorded drive)",
    )
    p.add_argument(
        "driver",
        nargs="?",
        help="a driver (privnav driver; e.g. the shipped one under models/) or a run trained "
        "with task: network: its hash and room settings (with --from-drive: checked against "
        "the recording's hash)",
    )
    p.add_argument("--out", required=True, help="map file (.npz; never overwritten)")
    p.add_argument(
        "--from-drive",
        metavar="RECORDING",
        default=None,
        help="make the map from a person's recorded drive (privnav.deploy.MapRecorder) instead "
        "of the simulator's: no ground truth; needs --graph",
    )
    p.add_argument(
        "--graph",
        metavar="GRAPH.yaml",
        default=None,
        help="with --from-drive: the taught speed, each edge's successors and commands, and "
        "the edges in the order driven (privnav.navigation.teach)",
    )
    p.add_argument(
        "--pass",
        dest="passes",
        metavar="RECORDING",
        action="append",
        default=None,
        help="with --from-drive: another recording of the same drive (repeatable), kept as a "
        "side pass: the place's template is the mean over the passes",
    )
    p.add_argument(
        "--side-m",
        type=float,
        default=None,
        metavar="M",
        help="drive every edge again M m left and right of the centreline and keep those "
        "hashes too: the navigator matches each place's mean over its passes, and finds a car off "
        f"the centreline; 0: the centreline alone (default: the driver's, {RECIPE.map_side_m} "
        "for the recipe)",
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


def _navigate_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """``privnav navigate``."""
    from privnav.driver import RECIPE

    p = sub.add_parser(
        "navigate", help="drive a command-conditioned run to a named place, from hashes only"
    )
    p.add_argument(
        "driver",
        help="a driver (privnav driver; e.g. the shipped one under models/), which drives by its "
        "own settings, or a run trained with task: network, which drives by the recipe's",
    )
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
        action=argparse.BooleanOptionalAction,
        default=None,
        help="drive with each policy averaged with its own mirror image (the hash's cells and "
        "left/right swapped, the steering negated back): twice the policy's cost a frame "
        f"(default: the driver's, {RECIPE.symmetric} for the recipe)",
    )
    p.add_argument(
        "--ensemble",
        nargs="+",
        default=None,
        metavar="RUN",
        help="more runs of the same hash that drive with the driver's as one: their actions "
        "averaged each frame (each run's cost a frame)",
    )
    p.add_argument(
        "--steer-gain",
        type=float,
        default=None,
        help="multiply the driver's steering by this, clipped to [-1, 1] (default: the "
        f"driver's, {RECIPE.steer_gain} for the recipe)",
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
        default=None,
        metavar="W",
        help="blend the driver's steering with the map's where the navigator believes the car "
        "is, toward the commanded branch before a junction: (1 - W) * driver + W * map, W in "
        f"[0, 1]; 0: the policy alone (default: the driver's, {RECIPE.map_steer} for the recipe)",
    )
    p.add_argument(
        "--map-steer-follow-only",
        action="store_true",
        help="the map's steering only while the command is follow: at a junction whose branch "
        "is commanded the policy steers alone",
    )
    p.add_argument(
        "--out",
        default=None,
        help="folder for the route's picture and JSON (default: runs/navigate/<driver's name>)",
    )
    p.set_defaults(func=cmd_navigate)


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    _driver_parser(sub)
    _navmap_parser(sub)
    _navigate_parser(sub)
