"""``privnav privacy dataset`` and ``privnav privacy run``: what an attacker rebuilds from hashes."""

from __future__ import annotations

import argparse
from pathlib import Path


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
        colour=args.colour,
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


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    from privnav.config import field_defaults
    from privnav.privacy import AttackConfig, DatasetConfig

    dataset = field_defaults(
        DatasetConfig,
        "rooms",
        "frames_per_room",
        "seed",
        "height_px",
        "width_px",
        "camera_height_m",
        "camera_tilt_deg",
    )
    attack = field_defaults(AttackConfig, "epochs", "detector_epochs")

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
    p.add_argument(
        "--colour",
        action="store_true",
        help="also keep the RGB frames, to attack colour hashes (colour=1); 4x the size",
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
