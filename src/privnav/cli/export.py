"""``privnav export``: a run's policy as ONNX for the car."""

from __future__ import annotations

import argparse


def cmd_export(args: argparse.Namespace) -> None:
    from privnav.deploy import export_onnx, read_metadata

    path = export_onnx(args.run, args.output, checkpoint=args.checkpoint)
    meta = read_metadata(path)
    print(
        f"wrote {path}: {meta['hash']} on {meta['camera_height_px']}x{meta['camera_width_px']} "
        "frames -> (steering, throttle)"
    )


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    p = sub.add_parser(
        "export", help="write a run's policy as ONNX (needs: pip install 'privnav[deploy]')"
    )
    p.add_argument("run", help="run folder with model.zip")
    p.add_argument("-o", "--output", default="policy.onnx", help="ONNX file (default: %(default)s)")
    p.add_argument("--checkpoint", default=None, help="a checkpoint zip of the run instead")
    p.set_defaults(func=cmd_export)
