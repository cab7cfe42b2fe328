"""The ``privnav`` command: parses arguments and calls the library. Nothing imports this module."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from importlib import resources
from pathlib import Path

import numpy as np


def _load_image(path: str) -> np.ndarray:
    from PIL import Image

    try:
        with Image.open(path) as image:
            return np.asarray(image.convert("RGB"))
    except FileNotFoundError:
        raise SystemExit(f"privnav: image not found: {path}") from None
    except OSError as error:
        raise SystemExit(f"privnav: cannot read {path} as an image ({error})") from None


def sample_image_path() -> Path:
    """The bundled sample frame (a 256×256 camera view of the default room)."""
    return Path(str(resources.files("privnav") / "data" / "sample.png"))


def _save(fig, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


def cmd_show_hash(args: argparse.Namespace) -> None:
    from privnav.hashes import make_hash
    from privnav.plots import bin_comparison_figure, hash_figure

    image = _load_image(args.image)
    out = Path(args.output)
    h = make_hash(args.hash)
    _save(hash_figure(image, h, gamma=args.gamma), out)
    if args.bins:
        bins = [int(b) for b in args.bins.split(",")]
        _save(
            bin_comparison_figure(image, h.spec, bins, gamma=args.gamma),
            out.with_name(out.stem + "_bins" + out.suffix),
        )


def cmd_show_track(args: argparse.Namespace) -> None:
    from PIL import Image

    from privnav.hashes import rgb_to_grey
    from privnav.plots import frames_and_hashes_figure, map_figure
    from privnav.sim import RoomSim, make_scene

    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    sim = RoomSim(make_scene(args.preset, {"seed": args.seed}))
    geometry = sim.map_geometry()
    _save(
        map_figure(
            geometry,
            title=f"{args.preset} room, seed {args.seed}: track "
            f"{geometry.track_length_m:.1f} m, lane {geometry.lane_width_m:.2f} m",
        ),
        out / "map.png",
    )
    Image.fromarray(sim.render_top()).save(out / "top_view.png")
    print(f"wrote {out / 'top_view.png'}")
    fractions = [0.0, 0.25, 0.5, 0.75]
    frames = []
    for fraction in fractions:
        sim.set_car_pose(*sim.track.pose_at(fraction * sim.track.length_m))
        # A debug figure: camera frames are drawn on purpose here, next to what the hash keeps.
        frames.append(rgb_to_grey(sim.render_camera()))
    titles = [f"s = {f:.2f} of the loop" for f in fractions]
    for spec in args.hash:
        name = spec.split(":")[0]
        _save(frames_and_hashes_figure(frames, spec, titles), out / f"frames_{name}.png")
    sim.close()


def _train_config(args: argparse.Namespace):
    from privnav.config import apply_overrides, from_mapping, load_yaml
    from privnav.train import TrainConfig

    data = load_yaml(args.config) if args.config else {}
    if args.hash is not None:
        data["hash"] = args.hash
    if args.steps is not None:
        data["total_steps"] = args.steps
    if args.seed is not None:
        data["seed"] = args.seed
    data = apply_overrides(data, args.set or [])
    return from_mapping(TrainConfig, data, args.config or "TrainConfig")


def _default_run_name(config) -> str:
    import time

    name = config.hash_spec.split(":")[0] if config.hash_spec != "none" else "raw"
    return f"runs/{name}-s{config.seed}-{time.strftime('%Y%m%d-%H%M%S')}"


def cmd_train(args: argparse.Namespace) -> None:
    from privnav.train import load_run_config, train

    if args.resume:
        if not args.out:
            raise ValueError("--resume needs --out RUN_FOLDER (the run to continue)")
        config = load_run_config(args.out)
    else:
        config = _train_config(args)
    out = args.out or _default_run_name(config)
    print(f"training {config.hash_spec} for {config.total_steps} steps into {out}")
    run_dir = train(
        config,
        out,
        resume=args.resume,
        progress_bar=not args.no_progress,
        command=" ".join(sys.argv),
    )
    print(f"done: {run_dir}/model.zip")


def cmd_evaluate(args: argparse.Namespace) -> None:
    from privnav.evaluate import evaluate_run

    evaluation = evaluate_run(args.run, n_starts=args.starts, max_steps=args.max_steps)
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
    config = load_experiment(args.config, overrides)
    root = run_experiment(config, args.out)
    print(f"report: {root}/report.md")


def cmd_report(args: argparse.Namespace) -> None:
    from privnav.report import write_report

    root = Path(args.experiment)
    if not root.is_dir():
        raise FileNotFoundError(f"no experiment folder {root}")
    runs = sorted(p for p in root.iterdir() if (p / "config.yaml").is_file())
    if not runs:
        raise ValueError(f"{root} holds no runs")
    print(f"wrote {write_report(root, runs, privacy=args.privacy)}")


def cmd_privacy_dataset(args: argparse.Namespace) -> None:
    from privnav.privacy import DatasetConfig, generate_dataset

    rooms = tuple(int(r) for r in args.rooms.split(","))
    config = DatasetConfig(
        rooms=rooms,  # type: ignore[arg-type]
        frames_per_room=args.frames,
        seed=args.seed,
        height_px=args.height,
        width_px=args.width,
    )
    out = generate_dataset(args.out, config, progress=not args.no_progress)
    print(f"wrote {out}/{{train,val,test}}.npz and metadata.json (raw frames: for attacks only)")


def cmd_privacy_run(args: argparse.Namespace) -> None:
    from privnav.privacy import DEFAULT_HASHES, AttackConfig, measure_privacy

    hashes = (
        tuple(h.strip() for h in args.hashes.split(";") if h.strip())
        if args.hashes
        else DEFAULT_HASHES
    )
    seeds = tuple(int(s) for s in args.seeds.split(","))
    config = AttackConfig(epochs=args.epochs, detector_epochs=args.detector_epochs)
    table = measure_privacy(
        args.data,
        args.out,
        hashes=hashes,
        seeds=seeds,
        config=config,
        same_room=not args.no_same_room,
    )
    print((Path(args.out) / "privacy.md").read_text())
    print(
        f"wrote {args.out}/privacy.json, privacy.md, reconstructions.png ({table['wall_time_s'] / 60:.1f} min)"
    )


def cmd_demo(args: argparse.Namespace) -> None:
    """The main job: pictures of the hashes and the room, then configs/demo.yaml end to end."""
    from privnav.experiment import load_experiment, run_experiment

    out = Path(args.out)
    sample = str(sample_image_path())
    pictures = out / "pictures"
    cmd_show_hash(
        argparse.Namespace(
            image=sample,
            hash="hvline:regions=2",
            output=str(pictures / "sample_hvline.png"),
            gamma=0.3,
            bins="1,4,16",
        )
    )
    cmd_show_hash(
        argparse.Namespace(
            image=sample,
            hash="random-lines",
            output=str(pictures / "sample_random_lines.png"),
            gamma=0.3,
            bins="",
        )
    )
    cmd_show_track(
        argparse.Namespace(output=str(pictures / "track"), preset="default", seed=0, hash=["hline"])
    )
    config = load_experiment(args.config, [f"steps={args.steps}"] if args.steps else [])
    root = run_experiment(config, out.parent if out.name == config.name else out)
    print(
        f"\ndemo done. Look at:\n  {root}/report.md (results table and figures)\n  {pictures}/ (hashes and the room)"
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="privnav", description="Privacy-preserving visual robot navigation."
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("show-hash", help="draw the hash of an image (channels in a grid)")
    p.add_argument("image", help="a PNG or JPEG image; RGB is converted to grey (ITU-R 601)")
    p.add_argument(
        "--hash", default="hline", help="hash spec, e.g. 'hvline:regions=4,bin=4' (default: hline)"
    )
    p.add_argument("-o", "--output", default="hash.png", help="output PNG (default: hash.png)")
    p.add_argument(
        "--bins",
        default="",
        help="also draw a bin-size comparison, e.g. '1,4,16' (written to OUTPUT_bins.png)",
    )
    p.add_argument(
        "--gamma", type=float, default=0.3, help="display gamma for the counts (default: 0.3)"
    )
    p.set_defaults(func=cmd_show_hash)

    p = sub.add_parser(
        "show-track", help="draw the room's map, its top view and camera frames beside their hashes"
    )
    p.add_argument("-o", "--output", default="track", help="output folder (default: track)")
    p.add_argument(
        "--preset", default="default", help="room preset: default, plain, cluttered, empty"
    )
    p.add_argument("--seed", type=int, default=0, help="room seed (default: 0)")
    p.add_argument(
        "--hash",
        action="append",
        default=None,
        help="hash spec to draw beside the frames (repeatable)",
    )
    p.set_defaults(func=cmd_show_track)

    p = sub.add_parser("train", help="train PPO from a hash (or raw frames) on the room loop")
    p.add_argument(
        "--hash",
        default=None,
        help="hash spec, or 'none' for raw frames (default: the config's, hline)",
    )
    p.add_argument("--steps", type=int, default=None, help="training steps (default: 75000)")
    p.add_argument("--seed", type=int, default=None, help="seed (default: 0)")
    p.add_argument(
        "--config", default=None, help="YAML with TrainConfig fields (ppo: {...}, env: {...})"
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a config field, e.g. ppo.batch_size=256",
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
    p.add_argument("--starts", type=int, default=8, help="number of starts (default: 8)")
    p.add_argument(
        "--max-steps",
        type=int,
        default=1500,
        help="time limit per start in steps (default: 1500 = 100 s)",
    )
    p.set_defaults(func=cmd_evaluate)

    p = sub.add_parser(
        "experiment", help="train and evaluate every run of an experiment YAML, then report"
    )
    p.add_argument("config", help="experiment YAML, e.g. configs/thesis.yaml")
    p.add_argument(
        "--out", default="runs", help="parent folder of the experiment folder (default: runs)"
    )
    p.add_argument(
        "--seeds", default=None, help="comma-separated seeds, e.g. 0,1,2 (default: the config's)"
    )
    p.add_argument(
        "--set", action="append", metavar="KEY=VALUE", help="override a field, e.g. steps=20000"
    )
    p.set_defaults(func=cmd_experiment)

    privacy = sub.add_parser("privacy", help="measure what an attacker can rebuild from each hash")
    psub = privacy.add_subparsers(dest="privacy_command", required=True, metavar="STEP")
    p = psub.add_parser(
        "dataset", help="render raw frames of many rooms, split by room (attack data only)"
    )
    p.add_argument("--out", required=True, help="dataset folder (never overwritten)")
    p.add_argument("--rooms", default="24,4,6", help="rooms in train,val,test (default: 24,4,6)")
    p.add_argument("--frames", type=int, default=200, help="frames per room (default: 200)")
    p.add_argument("--seed", type=int, default=0, help="seed of the rooms and poses (default: 0)")
    p.add_argument("--height", type=int, default=120, help="frame height (default: 120)")
    p.add_argument("--width", type=int, default=160, help="frame width (default: 160)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_privacy_dataset)
    p = psub.add_parser("run", help="attack every hash; write privacy.json and privacy.md")
    p.add_argument("--data", required=True, help="dataset folder from `privnav privacy dataset`")
    p.add_argument("--out", required=True, help="output folder (must not hold privacy.json)")
    p.add_argument(
        "--hashes",
        default=None,
        help="';'-separated hash specs (default: the six thesis hashes and random-lines:lines=256)",
    )
    p.add_argument("--seeds", default="0,1,2", help="attack seeds (default: 0,1,2)")
    p.add_argument(
        "--epochs", type=int, default=12, help="epochs of each inversion attack (default: 12)"
    )
    p.add_argument(
        "--detector-epochs", type=int, default=8, help="epochs of each person detector (default: 8)"
    )
    p.add_argument("--no-same-room", action="store_true", help="skip the same-room upper bound")
    p.set_defaults(func=cmd_privacy_run)

    p = sub.add_parser("report", help="(re)write report.md of an experiment folder")
    p.add_argument("experiment", help="experiment folder, e.g. runs/thesis")
    p.add_argument(
        "--privacy", default=None, help="privacy.json: also draw the privacy-utility plot"
    )
    p.set_defaults(func=cmd_report)

    p = sub.add_parser(
        "demo",
        help="the README's main job: pictures, a short hline training, its validation and report",
    )
    p.add_argument("--out", default="runs/demo", help="output folder (default: runs/demo)")
    p.add_argument(
        "--config",
        default="configs/demo.yaml",
        help="the experiment to run (default: configs/demo.yaml)",
    )
    p.add_argument(
        "--steps", type=int, default=None, help="training steps (default: the config's, 40000)"
    )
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
    if args.command == "show-track" and args.hash is None:
        args.hash = ["hline", "hvline:regions=4"]
    try:
        args.func(args)
    except (ValueError, TypeError, FileExistsError, FileNotFoundError) as error:
        print(f"privnav {args.command}: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
