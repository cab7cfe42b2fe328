"""``privnav reproduce``: drive a shipped result's protocol again and print its table."""

from __future__ import annotations

import argparse
import time
from pathlib import Path


def cmd_reproduce(args: argparse.Namespace) -> None:
    from privnav.driver import checkout_path
    from privnav.routes import TEST_ROOMS, drive_protocol, summarise, table

    if not 1 <= args.rooms <= TEST_ROOMS[1]:
        raise ValueError(f"--rooms must be in 1..{TEST_ROOMS[1]}; got {args.rooms}")
    out = Path(args.out)
    first = 2000000 + TEST_ROOMS[0]
    print(
        f"navigation: {args.driver} to named places, {args.routes} routes in each of test rooms "
        f"{first}-{first + args.rooms - 1} (never trained, tuned or chosen on), {args.jobs} "
        f"at a time; rows in {out / 'routes.jsonl'} (resumes)",
        flush=True,
    )
    start = time.time()
    rows = drive_protocol(
        checkout_path(args.driver),
        out,
        n_rooms=args.rooms,
        routes=args.routes,
        jobs=args.jobs,
        maps=args.maps,
        report=lambda line: print(f"  {line}", flush=True),
    )
    md = table(summarise(rows, Path(args.maps) if args.maps else out / "maps"))
    (out / "navigation.md").write_text(md)
    print(md)
    print(f"wrote {out / 'navigation.md'} ({time.time() - start:.0f} s)")


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    from privnav.driver import SHIPPED_DRIVER

    p = sub.add_parser(
        "reproduce",
        help="drive the shipped driver through the README's navigation test protocol and "
        "print its table",
    )
    p.add_argument("result", choices=("navigation",), help="which result to reproduce")
    p.add_argument(
        "--driver",
        default=SHIPPED_DRIVER,
        help="a driver folder or network run (default: %(default)s, the shipped one)",
    )
    p.add_argument(
        "--rooms",
        type=int,
        default=48,
        help="test rooms, from the first of the protocol's 48 (default: %(default)s, the "
        "README's figure; 8 take about a sixth of the time)",
    )
    p.add_argument("--routes", type=int, default=4, help="routes a room (default: %(default)s)")
    p.add_argument(
        "--jobs", type=int, default=2, help="rooms driven at once (default: %(default)s)"
    )
    p.add_argument(
        "--out",
        default="runs/reproduce/navigation",
        help="folder of the rows, maps and table (default: %(default)s; resumes)",
    )
    p.add_argument("--maps", default=None, help="map cache (default: OUT/maps)")
    p.set_defaults(func=cmd_reproduce)
