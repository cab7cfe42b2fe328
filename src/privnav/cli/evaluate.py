"""``privnav evaluate`` (a run: laps, a suite, waypoints) and ``privnav report``."""

from __future__ import annotations

import argparse
from pathlib import Path


def cmd_evaluate(args: argparse.Namespace) -> None:
    from privnav.driver import is_driver
    from privnav.evaluation.evaluate import evaluate_run

    if is_driver(args.run) and not args.suite:
        raise SystemExit(
            f"privnav evaluate: {args.run} is a driver; a lane driver is measured with --suite "
            "(heldout, validation or quick)"
        )
    if args.suite:
        from privnav.evaluation.suite import evaluate_suite

        result = evaluate_suite(args.run, args.suite, max_steps=args.max_steps)
        print(
            f"{'condition':16s} {'attempts':>8s}  {'success [95% CI]':22s} {'wheels inside [95% CI]':22s}"
        )
        for c in result["conditions"]:
            success, wheels = c["success"], c["wheels_inside"]
            print(
                f"{c['name']:16s} {c['n_attempts']:8d}  "
                f"{success['estimate']:.2f} [{success['low']:.2f}, {success['high']:.2f}]       "
                f"{wheels['estimate']:.2f} [{wheels['low']:.2f}, {wheels['high']:.2f}]"
            )
        print(
            f"wrote {args.run}/suite_{args.suite}.json and .png ({result['wall_time_s'] / 60:.1f} min)"
        )
        return

    if args.checkpoint is not None and (args.suite or args.waypoints):
        raise SystemExit(
            "privnav evaluate: --checkpoint drives the laps only, not --suite or --waypoints"
        )
    evaluation = evaluate_run(
        args.run, n_starts=args.starts, max_steps=args.max_steps, checkpoint=args.checkpoint
    )
    if isinstance(evaluation, dict):  # another env than privnav's room: episode returns
        print(
            f"mean return {evaluation['mean_return']:.1f} over {evaluation['n_episodes']} episodes"
        )
        print(f"wrote {args.run}/eval.json")
        return
    if args.waypoints:
        from privnav.waypoints.validation import evaluate_run_waypoints

        result = evaluate_run_waypoints(
            args.run, args.waypoints, n_starts=args.starts, max_steps=args.max_steps
        )
        for start in result["starts"]:
            said = ", ".join(
                f"{e['name']} at s={e['true_s_m']:.1f} m (true {e['waypoint_s_m']:.1f})"
                + ("" if e["correct"] else " WRONG")
                for e in start["announced"]
            )
            print(f"start {start['start']:.3f} waypoints: {said or 'none'}")
        print(
            f"{result['correct']}/{result['announcements']} announcements correct; "
            f"wrote {args.run}/waypoints.json and waypoints.png"
        )
    for r in evaluation.starts:
        lap = f"lap {r.lap_time_s:.1f} s" if r.lap_time_s else "no lap"
        print(
            f"start {r.start:.3f}: {r.end:10s} coverage {r.coverage:.2f}  max|cte| {r.max_abs_cte_m:.3f} m  {lap}"
        )
    verdict = "SUCCESS" if evaluation.success else "FAILURE"
    print(
        f"{verdict}: {evaluation.laps_completed}/{len(evaluation.starts)} laps, mean coverage {evaluation.mean_coverage:.2f}"
    )
    suffix = "" if args.checkpoint is None else f"_{args.checkpoint}"
    print(f"wrote {args.run}/eval{suffix}.json and {args.run}/validation{suffix}.png")


def cmd_report(args: argparse.Namespace) -> None:
    from privnav.experiments.report import write_report
    from privnav.training.runs import find_runs

    root = Path(args.experiment)
    print(f"wrote {write_report(root, find_runs(root), privacy=args.privacy, suite=args.suite)}")


def cmd_room_factors(args: argparse.Namespace) -> None:
    import json

    from privnav.evaluation.room_factors import factors_markdown, failure_factors

    files = [Path(run) / f"suite_{args.suite}.json" for run in args.runs]
    missing = [str(f) for f in files if not f.is_file()]
    if missing:
        raise FileNotFoundError(f"no suite result {', '.join(missing)}: run evaluate --suite first")
    result = failure_factors(files, args.condition)
    markdown = factors_markdown(result, args.title or ", ".join(Path(r).name for r in args.runs))
    if args.out:
        out = Path(args.out)
        if out.with_suffix(".json").exists():
            raise FileExistsError(f"{out.with_suffix('.json')} exists; choose another --out")
        out.parent.mkdir(parents=True, exist_ok=True)
        out.with_suffix(".json").write_text(json.dumps(result, indent=2) + "\n")
        out.with_suffix(".md").write_text(markdown)
    print(markdown)
    if args.out:
        print(f"wrote {out.with_suffix('.json')} and .md")


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    from privnav.evaluation.evaluate import MAX_STEPS, N_STARTS
    from privnav.evaluation.suite import SUITES

    p = sub.add_parser("evaluate", help="validate a run: one lap from K evenly spaced starts")
    p.add_argument(
        "run", help="run folder with model.zip, or a lane driver (privnav driver; with --suite)"
    )
    p.add_argument(
        "--starts", type=int, default=N_STARTS, help="number of starts (default: %(default)s)"
    )
    p.add_argument(
        "--max-steps",
        type=int,
        default=MAX_STEPS,
        help="time limit per start in steps, at 15 Hz (default: %(default)s)",
    )
    p.add_argument(
        "--suite",
        default=None,
        choices=list(SUITES),
        help="run an evaluation suite instead (held-out rooms, plain, mirrored, light, people): "
        "suite_<name>.json and .png",
    )
    p.add_argument(
        "--checkpoint",
        type=int,
        default=None,
        metavar="STEPS",
        help="drive the checkpoint checkpoints/model_STEPS_steps.zip instead of the run's model: "
        "eval_STEPS.json and validation_STEPS.png (eval.json is left as it is)",
    )
    p.add_argument(
        "--waypoints",
        default=None,
        metavar="MAP",
        help="also drive the validation laps with a waypoint recogniser on this map (from "
        "`privnav waypoints map`, same hash): waypoints.json and waypoints.png",
    )
    p.set_defaults(func=cmd_evaluate)

    p = sub.add_parser("report", help="(re)write report.md of an experiment folder")
    p.add_argument("experiment", help="experiment folder, e.g. runs/thesis")
    p.add_argument(
        "--privacy", default=None, help="privacy.json: also draw the privacy-utility plot"
    )
    p.add_argument(
        "--suite",
        default=None,
        choices=list(SUITES),
        help="add the tables of this evaluation suite",
    )
    p.set_defaults(func=cmd_report)

    p = sub.add_parser(
        "room-factors",
        help="which room properties (tape contrast, bends, lane, light) predict a policy's "
        "success in a suite's rooms",
    )
    p.add_argument("runs", nargs="+", help="run folders with suite_<SUITE>.json (seeds pooled)")
    p.add_argument(
        "--suite", default="heldout", choices=list(SUITES), help="the suite (default: %(default)s)"
    )
    p.add_argument(
        "--condition", default="test rooms", help="the suite condition (default: %(default)s)"
    )
    p.add_argument("--title", default=None, help="the table's title (default: the run names)")
    p.add_argument("--out", default=None, help="also write OUT.json and OUT.md (never overwritten)")
    p.set_defaults(func=cmd_room_factors)
