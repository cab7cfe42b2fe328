"""Reading an attack dataset (:mod:`privnav.privacy.dataset` writes them): its three splits of
frames and labels.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.privacy.dataset import SPLITS


@dataclasses.dataclass(frozen=True)
class Split:
    """One split of an attack dataset (see ``metadata.json`` ``columns``)."""

    frames: NDArray[np.uint8]
    person: NDArray[np.bool_]
    room: NDArray[np.int64]
    hidden: NDArray[np.uint8]
    pose: NDArray[np.float64]
    on_track: NDArray[np.bool_]
    target: NDArray[np.int64]
    word: NDArray[np.int64]
    screen: NDArray[np.int64]
    heading_error: NDArray[np.float64]
    frames_rgb: NDArray[np.uint8] | None = None
    """The RGB frames (a dataset made with ``colour``), else None."""
    hidden_rgb: NDArray[np.uint8] | None = None

    def camera(self, image_hash: Any, hidden: bool = False) -> NDArray[np.uint8]:
        """The frames ``image_hash`` reads: RGB for a colour hash, else grey (``hidden``: the
        frames without the person).

        Raises:
            ValueError: a colour hash and a dataset without RGB frames.
        """
        from privnav.hashes import make_hash
        from privnav.privacy.protocol import PERMUTED_SPEC

        if image_hash == PERMUTED_SPEC or not make_hash(image_hash).reads_colour:
            return self.hidden if hidden else self.frames
        rgb = self.hidden_rgb if hidden else self.frames_rgb
        if rgb is None:
            raise ValueError(
                f"{image_hash} reads colour (colour=1), but this attack dataset holds grey "
                "frames only; make one with `privnav privacy dataset --colour`"
            )
        return rgb


def load_dataset(
    folder: str | Path, frame_shape: tuple[int, int] | None = None
) -> dict[str, Split]:
    """The three splits of a dataset folder.

    Raises:
        FileNotFoundError: the folder holds no dataset (no ``metadata.json`` or a split missing).
        ValueError: the dataset was made for another frame size than ``frame_shape``.
    """
    folder = Path(folder)
    meta_path = folder / "metadata.json"
    if not meta_path.is_file():
        raise FileNotFoundError(
            f"{folder} holds no privnav attack dataset (no metadata.json); make one with `privnav privacy dataset`"
        )
    metadata = json.loads(meta_path.read_text())
    shape = tuple(metadata["frame_shape"])
    if frame_shape is not None and shape != tuple(frame_shape):
        raise ValueError(
            f"{folder}: the dataset has {shape[0]}x{shape[1]} frames; expected {frame_shape[0]}x{frame_shape[1]}"
        )
    splits = {}
    for split in SPLITS:
        path = folder / f"{split}.npz"
        if not path.is_file():
            raise FileNotFoundError(f"{folder} is missing {split}.npz")
        with np.load(path) as data:
            if "screen" not in data:
                raise ValueError(
                    f"{path} is an older attack dataset (no "
                    f"{'screen' if 'hidden' in data else 'paired person-hidden frames'}); "
                    "make a new one with `privnav privacy dataset`"
                )
            splits[split] = Split(
                frames=data["frames"],
                person=data["person"].astype(bool),
                room=data["room"],
                hidden=data["hidden"],
                pose=data["pose"],
                on_track=data["on_track"].astype(bool),
                target=data["target"],
                word=data["word"],
                screen=data["screen"],
                heading_error=data["heading_error"],
                frames_rgb=data["frames_rgb"] if "frames_rgb" in data else None,
                hidden_rgb=data["hidden_rgb"] if "hidden_rgb" in data else None,
            )
        if len(splits[split].frames) == 0:
            raise ValueError(f"{path} holds no frames")
    return splits


__all__ = ["Split", "load_dataset"]
