"""``privnav show-hash`` and ``privnav show-track``: pictures of hashes and of the room."""

from __future__ import annotations

import argparse


def cmd_show_hash(args: argparse.Namespace) -> None:
    from privnav.figures.pictures import hash_pictures

    bins = [int(b) for b in args.bins.split(",")] if args.bins else []
    for path in hash_pictures(args.image, args.hash, args.output, bins, gamma=args.gamma):
        print(f"wrote {path}")


def cmd_show_track(args: argparse.Namespace) -> None:
    from privnav.figures.pictures import TRACK_PICTURE_HASHES, track_pictures

    hashes = args.hash or TRACK_PICTURE_HASHES
    for path in track_pictures(args.output, args.preset, args.seed, hashes):
        print(f"wrote {path}")


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    from privnav.figures.pictures import TRACK_PICTURE_HASHES
    from privnav.figures.plots import DEFAULT_GAMMA
    from privnav.sim import PRESETS

    p = sub.add_parser("show-hash", help="draw the hash of an image (channels in a grid)")
    p.add_argument("image", help="a PNG or JPEG image; RGB is converted to grey (ITU-R 601)")
    p.add_argument(
        "--hash",
        default="hline",
        help="hash spec, e.g. 'hvline:regions=4,bin=4' (default: %(default)s)",
    )
    p.add_argument("-o", "--output", default="hash.png", help="output PNG (default: %(default)s)")
    p.add_argument(
        "--bins",
        default="",
        help="also draw a bin-size comparison, e.g. '1,4,16' (written to OUTPUT_bins.png)",
    )
    p.add_argument(
        "--gamma",
        type=float,
        default=DEFAULT_GAMMA,
        help="display gamma for the counts (default: %(default)s)",
    )
    p.set_defaults(func=cmd_show_hash)

    p = sub.add_parser(
        "show-track", help="draw the room's map, its top view and camera frames beside their hashes"
    )
    p.add_argument("-o", "--output", default="track", help="output folder (default: %(default)s)")
    p.add_argument(
        "--preset",
        default="default",
        choices=list(PRESETS),
        help="room preset (default: %(default)s)",
    )
    p.add_argument("--seed", type=int, default=0, help="room seed (default: %(default)s)")
    p.add_argument(
        "--hash",
        action="append",
        default=None,
        help=f"hash spec to draw beside the frames (repeatable; default: {', '.join(TRACK_PICTURE_HASHES)})",
    )
    p.set_defaults(func=cmd_show_track)
