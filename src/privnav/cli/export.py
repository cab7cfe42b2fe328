"""``privnav export``: a run's policy as ONNX for the car."""

from __future__ import annotations

import argparse


def cmd_export(args: argparse.Namespace) -> None:
    from privnav.deploy import export_driver, read_metadata
    from privnav.driver import DriverSettings, is_driver, load_driver

    # a driver exports by its own settings; a plain run as trained (flags override either)
    driver = load_driver(args.run)
    own = driver.settings if is_driver(args.run) else DriverSettings(False, 1.0, 0.0, 0.0)
    settings = own.override(symmetric=args.symmetric, steer_gain=args.steer_gain)
    path = export_driver(driver, args.output, settings, args.checkpoint, args.ensemble or ())
    meta = read_metadata(path)
    driver = meta["driver"]
    how = f"{len(driver['runs'])} policies averaged" if len(driver["runs"]) > 1 else "the policy"
    print(
        f"wrote {path}: {meta['hash']} on {meta['camera_height_px']}x{meta['camera_width_px']} "
        f"frames -> (steering, throttle), {how}"
        + (", each with its mirror image" if driver["symmetric"] else "")
        + (f", steering x {driver['steer_gain']:g}" if driver["steer_gain"] != 1.0 else "")
        + (f"; blend the map's steering at {driver['map_steer']:g}" if driver["map_steer"] else "")
    )


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    p = sub.add_parser(
        "export", help="write a run's policy as ONNX (needs: pip install 'privnav[deploy]')"
    )
    p.add_argument(
        "run",
        help="a driver (privnav driver; exported by its own settings) or a run folder with "
        "model.zip (exported as trained)",
    )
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
        action=argparse.BooleanOptionalAction,
        default=None,
        help="each policy averaged with its own mirror image inside the graph (privnav "
        "navigate --symmetric; default: the driver's, off for a run)",
    )
    p.add_argument(
        "--steer-gain",
        type=float,
        default=None,
        help="the steering multiplied by this and clipped to [-1, 1] inside the graph (privnav "
        "navigate --steer-gain; default: the driver's, 1 for a run)",
    )
    p.set_defaults(func=cmd_export)
