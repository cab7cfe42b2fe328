"""``privnav experiment`` (a sweep of runs, then its report) and ``privnav demo``."""

from __future__ import annotations

import argparse
import time
from pathlib import Path


def cmd_experiment(args: argparse.Namespace) -> None:
    from privnav.experiments.experiment import load_experiment, run_experiment

    overrides = list(args.set or [])
    if args.seeds:
        overrides.append(f"seeds=[{args.seeds}]")
    root = run_experiment(
        load_experiment(args.config, overrides),
        args.out,
        report=print,
        backend=args.backend,
        address=args.address,
    )
    print(f"report: {root}/report.md")


def cmd_demo(args: argparse.Namespace) -> None:
    from privnav.experiments.demo import run_demo

    started = time.time()
    root = run_demo(args.out, args.config, args.steps, driver=args.driver)
    print(
        f"\ndemo done in {time.time() - started:.0f} s. Look at:\n  {root}/report.md (the "
        f"routes driven, the thesis run's table and figures)\n  {root / 'navigation'}/ (the "
        f"route pictures and the map of hashes)\n  {Path(args.out) / 'pictures'}/ (hashes and "
        "the room)"
    )


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    from privnav.experiments.demo import DEMO_CONFIG
    from privnav.experiments.experiment import BACKENDS

    p = sub.add_parser(
        "experiment", help="train and evaluate every run of an experiment YAML, then report"
    )
    p.add_argument("config", help="experiment YAML, e.g. configs/thesis.yaml")
    p.add_argument(
        "--out",
        default="runs",
        help="parent folder of the experiment folder (default: %(default)s)",
    )
    p.add_argument(
        "--seeds", default=None, help="comma-separated seeds, e.g. 0,1,2 (default: the config's)"
    )
    p.add_argument(
        "--set", action="append", metavar="KEY=VALUE", help="override a field, e.g. steps=20000"
    )
    p.add_argument(
        "--backend",
        choices=BACKENDS,
        default="local",
        help="where runs execute: a process pool here, or Ray Tune trials (needs privnav[ray]) "
        "(default: %(default)s)",
    )
    p.add_argument(
        "--address",
        default=None,
        help="with --backend ray: an existing Ray cluster (auto, ray://HOST:10001); "
        "default: start a local Ray instance",
    )
    p.set_defaults(func=cmd_experiment)

    p = sub.add_parser(
        "demo",
        help="the README's main job: the shipped driver maps a room it never saw and drives to "
        "two named places; beside it, the start of a PPO hline training, its validation; one "
        "report",
    )
    p.add_argument("--out", default="runs/demo", help="output folder (default: %(default)s)")
    p.add_argument(
        "--config",
        default=DEMO_CONFIG,
        help="the thesis run's experiment (default: %(default)s)",
    )
    p.add_argument(
        "--driver",
        default=None,
        help="the driver that navigates (default: the shipped one, models/colour-grid)",
    )
    p.add_argument(
        "--steps",
        type=int,
        default=None,
        help="the thesis run's training steps (default: the config's)",
    )
    p.set_defaults(func=cmd_demo)
