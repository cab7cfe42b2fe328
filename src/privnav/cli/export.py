"""``privnav export``: a run's policy as ONNX for the car."""

from __future__ import annotations

import argparse


def cmd_export(args: argparse.Namespace) -> None:
    from privnav.deploy import export_onnx, read_metadata

    path = export_onnx(
        args.run,
        args.output,
        checkpoint=args.checkpoint,
        ensemble=args.ensemble or (),
        symmetric=args.symmetric,
        steer_gain=args.steer_gain,
    )
    meta = read_metadata(path)
    driver = meta["driver"]
    how = f"{len(driver['runs'])} policies averaged" if len(driver["runs"]) > 1 else "the policy"
    print(
        f"wrote {path}: {meta['hash']} on {meta['camera_height_px']}x{meta['camera_width_px']} "
        f"frames -> (steering, throttle), {how}"
        + (", each with its mirror image" if driver["symmetric"] else "")
        + (f", steering x {driver['steer_gain']:g}" if driver["steer_gain"] != 1.0 else "")
    )


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    p = sub.add_parser(
        "export", help="write a run's policy as ONNX (needs: pip install 'privnav[deploy]')"
    )
    p.add_argument("run", help="run folder with model.zip")
    p.add_argument("-o", "--output", default="policy.onnx", help="ONNX file (default: %(default)s)")
    p.add_argument("--checkpoint", default=None, help="a checkpoint zip of the run instead")
    p.add_argument(
        "--ensemble",
        nargs="+",
        default=None,
        metavar="RUN",
        help="more runs of the same hash: the graph averages their actions with RUN's "
        "(privnav navigate --ensemble)",
    )
    p.add_argument(
        "--symmetric",
        action="store_true",
        help="each policy averaged with its own mirror image inside the graph (privnav "
        "navigate --symmetric)",
    )
    p.add_argument(
        "--steer-gain",
        type=float,
        default=1.0,
        help="the steering multiplied by this and clipped to [-1, 1] inside the graph (privnav "
        "navigate --steer-gain; default: %(default)s)",
    )
    p.set_defaults(func=cmd_export)
