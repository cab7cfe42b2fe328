"""The ``privnav`` command: parses arguments and calls the library. Nothing imports this package.

One module per command group (``show``, ``train``, ``evaluate``, ``experiment``, ``design``,
``privacy``, ``waypoints``, ``navigate``, ``export``, ``sim_server``, ``reproduce``), each with ``add_parsers(sub)`` and one ``cmd_*`` function per
command. Building the parser imports only configs and constants (no torch, Stable-Baselines3,
MuJoCo or the privacy attacks), so ``privnav --help`` answers at once; each ``cmd_*`` imports
the library code it calls.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from privnav.cli import (
    design,
    evaluate,
    experiment,
    export,
    navigate,
    privacy,
    reproduce,
    show,
    sim_server,
    train,
    waypoints,
)

GROUPS = (
    show, train, evaluate, experiment, design, privacy, waypoints, navigate, export, sim_server,
    reproduce,
)  # fmt: skip
"""The command modules, in the order ``privnav --help`` lists their commands."""


def build_parser() -> argparse.ArgumentParser:
    """The ``privnav`` parser with every subcommand."""
    parser = argparse.ArgumentParser(
        prog="privnav", description="Privacy-preserving visual robot navigation."
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for group in GROUPS:
        group.add_parsers(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``privnav`` with ``argv`` (default: the command line); returns the exit status."""
    import logging

    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.INFO, format="%(asctime)s %(name)s: %(message)s", datefmt="%H:%M:%S"
    )
    logging.getLogger("OpenGL").setLevel(logging.WARNING)
    try:
        args.func(args)
    except (ValueError, TypeError, FileExistsError, FileNotFoundError, ImportError) as error:
        print(f"privnav {args.command}: {error}", file=sys.stderr)
        return 2
    return 0


__all__ = ["build_parser", "main"]
