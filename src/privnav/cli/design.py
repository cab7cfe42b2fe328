"""``privnav design``: search the camera's hash on the privacy-utility front."""

from __future__ import annotations

import argparse


def cmd_design(args: argparse.Namespace) -> None:
    from pathlib import Path

    from privnav.design import load_design, run_design
    from privnav.design.search import write_current_front

    overrides = list(args.set or [])
    if args.trials:
        overrides.append(f"trials={args.trials}")
    config = load_design(args.config, overrides)
    if args.front_only:
        root = Path(args.out) / config.name
        if not (root / "study.db").is_file():
            raise FileNotFoundError(f"{root} holds no design study (no study.db)")
        front = write_current_front(root, config)
        print(f"{front['completed']} candidates so far, {len(front['references'])} references")
    else:
        root = run_design(config, args.out, report=print)
    print(f"front: {root}/front.md, front.json, front.png")


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``design`` to the ``privnav`` parser (light imports only)."""
    p = sub.add_parser(
        "design",
        help="search hashes (feature, grid, band, segment, bin, AGC) for driving and privacy "
        "with Optuna; resumable; writes the Pareto front (needs privnav[design])",
    )
    p.add_argument("config", help="design YAML, e.g. configs/design.yaml")
    p.add_argument(
        "--out", default="runs/design", help="parent of the design folder (default: %(default)s)"
    )
    p.add_argument(
        "--trials",
        type=int,
        default=None,
        help="completed candidates to reach (default: the config's)",
    )
    p.add_argument(
        "--set", action="append", metavar="KEY=VALUE", help="override a field, e.g. parallel=1"
    )
    p.add_argument(
        "--front-only",
        action="store_true",
        help="write the front of the study as it stands (safe while a search runs); no new trials",
    )
    p.set_defaults(func=cmd_design)
