"""The ``privnav`` command: parses arguments and calls the library. Nothing imports this module."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any


def _defaults(cls: type, *names: str) -> dict[str, Any]:
    """Field defaults of a dataclass, for help texts (one source of defaults: the dataclass)."""
    import dataclasses

    fields = {f.name: f for f in dataclasses.fields(cls)}
    out = {}
    for name in names:
        field = fields[name]
        if field.default is not dataclasses.MISSING:
            out[name] = field.default
        elif field.default_factory is not dataclasses.MISSING:
            out[name] = field.default_factory()
    return out


def cmd_show_hash(args: argparse.Namespace) -> None:
    from privnav.pictures import hash_pictures

    bins = [int(b) for b in args.bins.split(",")] if args.bins else []
    for path in hash_pictures(args.image, args.hash, args.output, bins, gamma=args.gamma):
        print(f"wrote {path}")


def cmd_show_track(args: argparse.Namespace) -> None:
    from privnav.pictures import TRACK_PICTURE_HASHES, track_pictures

    hashes = args.hash or TRACK_PICTURE_HASHES
    for path in track_pictures(args.output, args.preset, args.seed, hashes):
        print(f"wrote {path}")


def cmd_train(args: argparse.Namespace) -> None:
    from privnav.runs import default_run_name, load_run_config
    from privnav.train import train
    from privnav.train_config import load_train_config

    if args.resume:
        if not args.out:
            raise ValueError("--resume needs --out RUN_FOLDER (the run to continue)")
        config = load_run_config(args.out)
    else:
        env_kwargs = json.loads(args.env_kwargs) if args.env_kwargs else None
        config = load_train_config(
            args.config,
            args.set or [],
            hash=args.hash,
            total_steps=args.steps,
            seed=args.seed,
            env_id=args.env,
            env_kwargs=env_kwargs,
            algo=args.algo,
            init_from=args.init_from,
            rooms=args.rooms,
            val_rooms=args.val_rooms,
        )
    out = Path(args.out) if args.out else default_run_name(config)
    print(f"training {config.hash} ({config.algo}) for {config.total_steps} steps into {out}")
    run_dir = train(
        config,
        out,
        resume=args.resume,
        progress_bar=not args.no_progress,
        command=" ".join(sys.argv),
    )
    from privnav.runs import result_model_path

    print(f"done: {result_model_path(run_dir)}")


def cmd_evaluate(args: argparse.Namespace) -> None:
    from privnav.evaluate import evaluate_run

    if args.suite:
        from privnav.suite import evaluate_suite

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

    evaluation = evaluate_run(args.run, n_starts=args.starts, max_steps=args.max_steps)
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
    print(f"wrote {args.run}/eval.json and {args.run}/validation.png")


def cmd_experiment(args: argparse.Namespace) -> None:
    from privnav.experiment import load_experiment, run_experiment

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


def cmd_report(args: argparse.Namespace) -> None:
    from privnav.report import write_report
    from privnav.runs import find_runs

    root = Path(args.experiment)
    print(f"wrote {write_report(root, find_runs(root), privacy=args.privacy, suite=args.suite)}")


def cmd_privacy_dataset(args: argparse.Namespace) -> None:
    from privnav.privacy import DatasetConfig, generate_dataset

    config = DatasetConfig(
        rooms=tuple(int(r) for r in args.rooms.split(",")),  # type: ignore[arg-type]
        frames_per_room=args.frames,
        seed=args.seed,
        height_px=args.height,
        width_px=args.width,
        camera_height_m=args.camera_height,
        camera_tilt_deg=args.camera_tilt,
    )
    out = generate_dataset(args.out, config, progress=not args.no_progress)
    print(f"wrote {out}/{{train,val,test}}.npz and metadata.json (raw frames: for attacks only)")


def cmd_privacy_run(args: argparse.Namespace) -> None:
    from privnav.privacy import DEFAULT_HASHES, AttackConfig, measure_privacy

    table = measure_privacy(
        args.data,
        args.out,
        hashes=tuple(args.hash) if args.hash else DEFAULT_HASHES,
        seeds=tuple(int(s) for s in args.seeds.split(",")),
        config=AttackConfig(epochs=args.epochs, detector_epochs=args.detector_epochs),
    )
    print((Path(args.out) / "privacy.md").read_text())
    print(
        f"wrote {args.out}/privacy.json, privacy.md, reconstructions.png ({table['wall_time_s'] / 60:.1f} min)"
    )


def cmd_export(args: argparse.Namespace) -> None:
    from privnav.deploy import export_onnx, read_metadata

    path = export_onnx(args.run, args.output, checkpoint=args.checkpoint)
    meta = read_metadata(path)
    print(
        f"wrote {path}: {meta['hash']} on {meta['camera_height_px']}x{meta['camera_width_px']} "
        "frames -> (steering, throttle)"
    )


def _room(args: argparse.Namespace) -> dict[str, Any]:
    return {"preset": args.preset} if args.preset != "default" else {}


def cmd_waypoints_map(args: argparse.Namespace) -> None:
    from privnav.waypoints import DriveSpec, save_map
    from privnav.waypoints.evaluate import build_map

    hash, room = args.hash, _room(args)
    if args.run:  # the run's own camera hash and room, so its validation laps can use the map
        from privnav.config import to_mapping
        from privnav.runs import load_run_config

        config = load_run_config(args.run)
        hash, room = config.hash, to_mapping(config.env)
    place_map = build_map(
        hash, room, DriveSpec(throttle=args.throttle), waypoints_file=args.waypoints
    )
    path = save_map(place_map, args.out)
    print(
        f"wrote {path}: {len(place_map.s_m)} places ({place_map.hash}; no frames), "
        f"{len(place_map.waypoints)} waypoints: {', '.join(w.name for w in place_map.waypoints)}"
    )


def cmd_waypoints_eval(args: argparse.Namespace) -> None:
    from privnav.waypoints import MATCHERS, load_map
    from privnav.waypoints.evaluate import evaluate_into

    result = evaluate_into(load_map(args.map), args.out, args.matcher or MATCHERS)
    for condition in result["conditions"]:
        for matcher, scores in condition["matchers"].items():
            print(
                f"{condition['name']:>16} {matcher:>8}: recall@1 (0.5 m) {scores['recall@1_0.5m']:.3f}, "
                f"waypoints {scores['waypoints_detected']}"
            )
    print(f"wrote {args.out}/waypoints.json, waypoints.md and figures")


def cmd_waypoints_table(args: argparse.Namespace) -> None:
    from privnav.waypoints.evaluate import waypoint_table

    table = waypoint_table(
        args.hash or ["hline"],
        args.out,
        _room(args),
        n_other_rooms=args.other_rooms,
        embedding=args.embedding or (),
    )
    print(f"wrote {args.out}/waypoints.md ({table['wall_time_s'] / 60:.1f} min)")


def cmd_demo(args: argparse.Namespace) -> None:
    from privnav.demo import run_demo

    root = run_demo(args.out, args.config, args.steps)
    print(
        f"\ndemo done. Look at:\n  {root}/report.md (results table and figures)\n  {Path(args.out) / 'pictures'}/ (hashes and the room)"
    )


def build_parser() -> argparse.ArgumentParser:
    from privnav.demo import DEMO_CONFIG
    from privnav.evaluate import MAX_STEPS, N_STARTS
    from privnav.experiment import BACKENDS
    from privnav.pictures import TRACK_PICTURE_HASHES
    from privnav.plots import DEFAULT_GAMMA
    from privnav.privacy import AttackConfig, DatasetConfig
    from privnav.sim import PRESETS
    from privnav.suite import SUITES
    from privnav.train_config import TrainConfig
    from privnav.waypoints import MATCHERS

    train_defaults = _defaults(TrainConfig, "hash", "total_steps", "seed", "algo")
    dataset = _defaults(
        DatasetConfig,
        "rooms",
        "frames_per_room",
        "seed",
        "height_px",
        "width_px",
        "camera_height_m",
        "camera_tilt_deg",
    )
    attack = _defaults(AttackConfig, "epochs", "detector_epochs")

    parser = argparse.ArgumentParser(
        prog="privnav", description="Privacy-preserving visual robot navigation."
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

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

    p = sub.add_parser(
        "train", help="train a policy (PPO or DAgger) from a hash (or raw frames) on the room loop"
    )
    p.add_argument(
        "--algo",
        choices=("ppo", "dagger"),
        default=None,
        help="trainer: ppo (the reward) or dagger (imitate the privileged expert) "
        f"(default: the config's, {train_defaults['algo']})",
    )
    p.add_argument(
        "--init-from",
        default=None,
        metavar="RUN",
        help="start from the policy weights of this run folder (e.g. a DAgger run, to fine-tune "
        "with PPO); same hash and features",
    )
    p.add_argument(
        "--rooms",
        type=int,
        default=None,
        help="train in this many rooms of the train split (a room per episode; default: the "
        "config's, 0 = its one room)",
    )
    p.add_argument(
        "--val-rooms",
        type=int,
        default=None,
        help="keep best_model.zip by validation on this many validation-split rooms every "
        "val_every steps (default: the config's, 0 = none)",
    )
    p.add_argument(
        "--hash",
        default=None,
        help=f"hash spec, or 'none' for raw frames (default: the config's, {train_defaults['hash']})",
    )
    p.add_argument(
        "--steps",
        type=int,
        default=None,
        help=f"training steps (default: {train_defaults['total_steps']})",
    )
    p.add_argument(
        "--seed", type=int, default=None, help=f"seed (default: {train_defaults['seed']})"
    )
    p.add_argument(
        "--env",
        default=None,
        help="any registered Gymnasium image env instead of privnav's room, e.g. CarRacing-v3 "
        "(its frames go through HashObservation)",
    )
    p.add_argument(
        "--env-kwargs",
        default=None,
        help="JSON keyword arguments of gym.make for --env, e.g. '{\"continuous\": true}'",
    )
    p.add_argument(
        "--config", default=None, help="YAML with TrainConfig fields (ppo: {...}, env: {...})"
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a config field, e.g. ppo.batch_size=256 (repeatable)",
    )
    p.add_argument(
        "--out",
        default=None,
        help="run folder (default: runs/<hash>-s<seed>-<time>); never overwritten",
    )
    p.add_argument(
        "--resume", action="store_true", help="continue the run in --out from its last checkpoint"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_train)

    p = sub.add_parser("evaluate", help="validate a run: one lap from K evenly spaced starts")
    p.add_argument("run", help="run folder with model.zip")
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
        "--waypoints",
        default=None,
        metavar="MAP",
        help="also drive the validation laps with a waypoint recogniser on this map (from "
        "`privnav waypoints map`, same hash): waypoints.json and waypoints.png",
    )
    p.set_defaults(func=cmd_evaluate)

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

    privacy = sub.add_parser("privacy", help="measure what an attacker can rebuild from each hash")
    psub = privacy.add_subparsers(dest="privacy_command", required=True, metavar="STEP")
    p = psub.add_parser(
        "dataset", help="render raw frames of many rooms, split by room (attack data only)"
    )
    p.add_argument("--out", required=True, help="dataset folder (never overwritten)")
    p.add_argument(
        "--rooms",
        default=",".join(str(r) for r in dataset["rooms"]),
        help="rooms in train,val,test (default: %(default)s)",
    )
    p.add_argument(
        "--frames",
        type=int,
        default=dataset["frames_per_room"],
        help="frames per room (default: %(default)s)",
    )
    p.add_argument(
        "--seed",
        type=int,
        default=dataset["seed"],
        help="seed of the rooms and poses (default: %(default)s)",
    )
    p.add_argument(
        "--height",
        type=int,
        default=dataset["height_px"],
        help="frame height (default: %(default)s)",
    )
    p.add_argument(
        "--width", type=int, default=dataset["width_px"], help="frame width (default: %(default)s)"
    )
    p.add_argument(
        "--camera-height",
        type=float,
        default=dataset["camera_height_m"],
        help="lens height in m; ~1.3 is chest height, where faces come into view (default: %(default)s)",
    )
    p.add_argument(
        "--camera-tilt",
        type=float,
        default=dataset["camera_tilt_deg"],
        help="downward pitch in degrees (default: %(default)s)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_privacy_dataset)
    p = psub.add_parser("run", help="attack every hash; write privacy.json and privacy.md")
    p.add_argument("--data", required=True, help="dataset folder from `privnav privacy dataset`")
    p.add_argument("--out", required=True, help="output folder (must not hold privacy.json)")
    p.add_argument(
        "--hash",
        action="append",
        default=None,
        help="hash spec to attack (repeatable; default: the six thesis hashes, random lines and circles)",
    )
    p.add_argument("--seeds", default="0,1,2", help="attack seeds (default: %(default)s)")
    p.add_argument(
        "--epochs",
        type=int,
        default=attack["epochs"],
        help="epochs of each inversion attack (default: %(default)s)",
    )
    p.add_argument(
        "--detector-epochs",
        type=int,
        default=attack["detector_epochs"],
        help="epochs of each person detector (default: %(default)s)",
    )
    p.set_defaults(func=cmd_privacy_run)

    waypoints = sub.add_parser(
        "waypoints", help="semantic waypoints: a private map of hashes, place recognition"
    )
    wsub = waypoints.add_subparsers(dest="waypoints_command", required=True, metavar="STEP")
    p = wsub.add_parser("map", help="drive one expert lap; store its hashes as a map (no frames)")
    p.add_argument("--hash", default="hline", help="hash spec (default: %(default)s)")
    p.add_argument(
        "--run",
        default=None,
        help="take the hash and the room from this run folder (for `evaluate --waypoints`)",
    )
    p.add_argument("--out", required=True, help="map file (.npz; never overwritten)")
    p.add_argument(
        "--preset", default="default", choices=list(PRESETS), help="room (default: %(default)s)"
    )
    p.add_argument(
        "--waypoints",
        default=None,
        help="YAML list of {name, s_m}: your own waypoints (default: derived from the room)",
    )
    p.add_argument(
        "--throttle", type=float, default=0.6, help="expert throttle (default: %(default)s)"
    )
    p.set_defaults(func=cmd_waypoints_map)
    p = wsub.add_parser(
        "eval", help="drive query laps (other starts, lines, speeds, light, people); score"
    )
    p.add_argument("map", help="map file from `privnav waypoints map`")
    p.add_argument("--out", required=True, help="output folder (must not hold waypoints.json)")
    p.add_argument(
        "--matcher",
        action="append",
        choices=list(MATCHERS),
        help="matcher (repeatable; default: all)",
    )
    p.set_defaults(func=cmd_waypoints_eval)
    p = wsub.add_parser(
        "table", help="map and evaluate several hashes and the 16x16 thumbnail baseline"
    )
    p.add_argument(
        "--hash", action="append", default=None, help="hash spec (repeatable; default: hline)"
    )
    p.add_argument("--out", required=True, help="output folder (must not hold waypoints.json)")
    p.add_argument(
        "--preset", default="default", choices=list(PRESETS), help="room (default: %(default)s)"
    )
    p.add_argument(
        "--other-rooms",
        type=int,
        default=5,
        help="test rooms each mapped and queried as well (default: %(default)s)",
    )
    p.add_argument(
        "--embedding",
        action="append",
        default=None,
        help="hash also matched through a learned embedding trained on training rooms (repeatable)",
    )
    p.set_defaults(func=cmd_waypoints_table)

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
        "export", help="write a run's policy as ONNX (needs: pip install 'privnav[deploy]')"
    )
    p.add_argument("run", help="run folder with model.zip")
    p.add_argument("-o", "--output", default="policy.onnx", help="ONNX file (default: %(default)s)")
    p.add_argument("--checkpoint", default=None, help="a checkpoint zip of the run instead")
    p.set_defaults(func=cmd_export)

    p = sub.add_parser(
        "demo",
        help="the README's main job: pictures, a short hline training, its validation and report",
    )
    p.add_argument("--out", default="runs/demo", help="output folder (default: %(default)s)")
    p.add_argument(
        "--config", default=DEMO_CONFIG, help="the experiment to run (default: %(default)s)"
    )
    p.add_argument("--steps", type=int, default=None, help="training steps (default: the config's)")
    p.set_defaults(func=cmd_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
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


if __name__ == "__main__":
    sys.exit(main())
