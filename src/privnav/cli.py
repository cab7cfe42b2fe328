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


def cmd_demo(args: argparse.Namespace) -> None:
    out = Path(args.out)
    sample = str(sample_image_path())
    cmd_show_hash(
        argparse.Namespace(
            image=sample,
            hash="hvline:regions=2",
            output=str(out / "sample_hvline.png"),
            gamma=0.3,
            bins="1,4,16",
        )
    )
    cmd_show_hash(
        argparse.Namespace(
            image=sample,
            hash="random-lines",
            output=str(out / "sample_random_lines.png"),
            gamma=0.3,
            bins="",
        )
    )
    cmd_show_track(
        argparse.Namespace(
            output=str(out / "track"), preset="default", seed=0, hash=["hvline:regions=2"]
        )
    )
    print(f"demo pictures are in {out}/")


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

    p = sub.add_parser("demo", help="the README's main job")
    p.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    p.set_defaults(func=cmd_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "hash", "") is None:
        args.hash = ["hline", "hvline:regions=4"]
    try:
        args.func(args)
    except (ValueError, TypeError) as error:
        print(f"privnav {args.command}: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
