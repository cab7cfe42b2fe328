"""Picture files: a hash drawn beside its image, and the room (map, top view, frames and hashes).

These write PNGs for people to look at. :func:`track_pictures` renders camera frames on purpose
(a debug view, next to what the hash keeps); nothing else in privnav writes frames to images.
"""

from __future__ import annotations

from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.figures.plots import DEFAULT_GAMMA

TRACK_PICTURE_HASHES = ("hline", "hvline:regions=4")
"""Hashes drawn beside the camera frames by default."""


def sample_image_path() -> Path:
    """The bundled sample frame (a 256×256 camera view of the default room)."""
    return Path(str(resources.files("privnav") / "data" / "sample.png"))


def load_image(path: str | Path) -> NDArray[np.uint8]:
    """An image file as uint8 RGB ``(H, W, 3)``.

    Raises:
        FileNotFoundError: no such file.
        ValueError: the file is not an image Pillow can read.
    """
    from PIL import Image

    try:
        with Image.open(path) as image:
            return np.asarray(image.convert("RGB"))
    except FileNotFoundError:
        raise FileNotFoundError(f"image not found: {path}") from None
    except OSError as error:
        raise ValueError(f"cannot read {path} as an image ({error})") from None


def _save(fig: Any, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    return path


def hash_pictures(
    image: str | Path,
    spec: str,
    output: str | Path,
    bins: Sequence[int] = (),
    gamma: float = DEFAULT_GAMMA,
) -> list[Path]:
    """Draw ``image`` beside its hash; with ``bins``, also the first channel at each bin size.

    Returns:
        The files written: ``output`` and, with ``bins``, ``<output stem>_bins<suffix>``.
    """
    from privnav.figures.plots import bin_comparison_figure, hash_figure
    from privnav.hashes import make_hash

    pixels = load_image(image)
    out = Path(output)
    h = make_hash(spec)
    written = [_save(hash_figure(pixels, h, gamma=gamma), out)]
    if bins:
        written.append(
            _save(
                bin_comparison_figure(pixels, h.spec, list(bins), gamma=gamma),
                out.with_name(out.stem + "_bins" + out.suffix),
            )
        )
    return written


def track_pictures(
    output: str | Path,
    preset: str = "default",
    seed: int = 0,
    hashes: Sequence[str] = TRACK_PICTURE_HASHES,
) -> list[Path]:
    """The room's map, its top view, and camera frames at four points beside each hash.

    Returns:
        The files written: ``map.png``, ``top_view.png``, ``frames_<hash name>.png`` each.
    """
    from PIL import Image

    from privnav.figures.plots import frames_and_hashes_figure, map_figure
    from privnav.hashes import rgb_to_grey
    from privnav.sim import make_scene, map_geometry
    from privnav.sim.world import RoomSim

    out = Path(output)
    out.mkdir(parents=True, exist_ok=True)
    scene = make_scene(preset, {"seed": seed})
    geometry = map_geometry(scene)
    written = [
        _save(
            map_figure(
                geometry,
                title=f"{preset} room, seed {seed}: track "
                f"{geometry.track_length_m:.1f} m, lane {geometry.lane_width_m:.2f} m",
            ),
            out / "map.png",
        )
    ]
    sim = RoomSim(scene)
    try:
        Image.fromarray(sim.render_top()).save(out / "top_view.png")
        written.append(out / "top_view.png")
        fractions = [0.0, 0.25, 0.5, 0.75]
        frames = []
        for fraction in fractions:
            sim.set_car_pose(*sim.track.pose_at(fraction * sim.track.length_m))
            frames.append(rgb_to_grey(sim.render_camera()))  # the debug view, on purpose
    finally:
        sim.close()
    titles = [f"s = {f:.2f} of the loop" for f in fractions]
    for spec in hashes:
        name = spec.split(":")[0]
        figure = frames_and_hashes_figure(frames, spec, titles)
        written.append(_save(figure, out / f"frames_{name}.png"))
    return written
