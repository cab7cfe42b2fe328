"""Can a hash tell left from right? Mirror tests on frames."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.hashes.base import ImageHash


def mirror_identical_fraction(
    image_hash: ImageHash | str | Mapping[str, Any], greys: NDArray[np.uint8]
) -> float:
    """Fraction of frames whose encoding equals that of their left-right mirror image.

    1.0 means the hash cannot tell a scene from its mirror: a policy on it cannot read the turn
    direction from the lane and must find it in room-specific content. Raw frames give 0 unless
    the frames are symmetric.

    Args:
        image_hash: a hash or its spec.
        greys: uint8 ``(B, H, W)`` frames, or RGB ``(B, H, W, 3)`` (a grey hash takes their
            luma; a colour hash needs them).

    >>> import numpy as np
    >>> frames = np.random.default_rng(0).integers(0, 256, (4, 120, 160), dtype=np.uint8)
    >>> mirror_identical_fraction("hline", frames), mirror_identical_fraction("hvline:regions=2", frames)
    (1.0, 0.0)
    """
    from privnav.hashes import make_hash

    h = make_hash(image_hash)
    plain = h.encode_batch(greys)
    mirrored = h.encode_batch(np.ascontiguousarray(greys[:, :, ::-1]))
    same = np.all(plain.reshape(len(greys), -1) == mirrored.reshape(len(greys), -1), axis=1)
    return float(np.mean(same))


def mirror_channels(image_hash: ImageHash | str | Mapping[str, Any] | None) -> NDArray[np.intp]:
    """The channel order that mirrors a grid hash left to right: ``encode(frame)[perm]`` is
    (nearly) ``encode(frame[:, ::-1])``.

    A line or patch histogram forgets where in its cell a feature lies, so mirroring the frame
    moves each cell's histogram to the mirrored cell (column ``c`` to ``cols - 1 - c``; the row,
    the feature kind and the colour plane stay). It is exact where cells and segments tile the
    frame symmetrically and close otherwise (a cell a pixel wider than its mirror counts a few
    more features): the training-time mirror of ``dagger.mirror``, never a camera output.

    Raises:
        ValueError: the hash has no grid of cells (random lines or circles, the raw frame: its
            mirror is a flip of the frame, not a channel order).

    >>> mirror_channels("hvline:regions=2").tolist()  # (left h, left v, right h, right v)
    [2, 3, 0, 1]
    """
    planes, rows, cols, kinds = cell_layout(image_hash, "mirror_channels")
    plane, row, col, kind = np.meshgrid(
        np.arange(planes), np.arange(rows), np.arange(cols), np.arange(kinds), indexing="ij"
    )
    mirrored = ((plane * rows + row) * cols + (cols - 1 - col)) * kinds + kind
    return mirrored.ravel().astype(np.intp)


def cell_layout(
    image_hash: ImageHash | str | Mapping[str, Any] | None, caller: str = "cell_layout"
) -> tuple[int, int, int, int]:
    """How a grid hash's channels are laid out: ``(planes, rows, cols, kinds)``, channel
    ``((plane * rows + row) * cols + col) * kinds + kind`` (colour planes outermost, then the
    cells row by row, then the feature kinds, e.g. h and v, of each cell).

    Raises:
        ValueError: the hash has no grid of cells (``caller`` names who asked).

    >>> cell_layout("hvline:grid_rows=3,grid_cols=7,band_top_pct=40,colour=1")
    (3, 3, 7, 2)
    """
    from privnav.hashes import make_hash
    from privnav.hashes.tiled import TiledHash

    h = make_hash(image_hash)
    if not isinstance(h, TiledHash):
        raise ValueError(
            f"{caller}: needs a hash of line segments or patches on a grid of cells "
            f"(patch, hline, vline, hvline); got {type(h).__name__}"
        )
    rows, cols = h.grid
    return h.n_planes, rows, cols, len(h.directions)
