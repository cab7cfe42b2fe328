"""The thesis hashes: k×k patches and k×1 line segments, globally or per region."""

from __future__ import annotations

import dataclasses
from typing import ClassVar

from privnav.hashes.histogram import TiledHash


@dataclasses.dataclass(frozen=True)
class PatchHash(TiledHash):
    """Min/max of every non-overlapping ``k × k`` block.

    Input: uint8 grey ``(H, W)``. Output of ``counts``: ``(regions, L, L)``.
    Keeps: the distribution of local contrast (flat blocks on the diagonal, edges far from it).
    Destroys: block positions. Invariant: any permutation of whole blocks (flips, 180° rotation
    when ``k`` divides both sides). Source: Taras et al.; thesis §4.2.

    >>> import numpy as np
    >>> PatchHash(segment=2, bin=128).counts(np.array([[0, 0], [0, 255]], np.uint8)).tolist()
    [[[0, 1], [0, 0]]]
    """

    name: ClassVar[str] = "patch"
    directions: ClassVar[tuple[str, ...]] = ("patch",)


@dataclasses.dataclass(frozen=True)
class HLineHash(TiledHash):
    """Min/max of every horizontal ``k × 1`` segment along the rows.

    Input: uint8 grey ``(H, W)``. Output of ``counts``: ``(regions, L, L)``.
    Keeps: how strong vertical edges are (they cut horizontal segments). Destroys: where they
    are. Invariant: flips of the image when ``k`` divides the width. Source: thesis §4.2 (k=16,
    b=4).
    """

    name: ClassVar[str] = "hline"
    directions: ClassVar[tuple[str, ...]] = ("h",)


@dataclasses.dataclass(frozen=True)
class VLineHash(TiledHash):
    """Min/max of every vertical ``1 × k`` segment along the columns.

    Input: uint8 grey ``(H, W)``. Output of ``counts``: ``(regions, L, L)``.
    Keeps: how strong horizontal edges are. Destroys: where they are. Source: thesis §4.2.
    """

    name: ClassVar[str] = "vline"
    directions: ClassVar[tuple[str, ...]] = ("v",)


@dataclasses.dataclass(frozen=True)
class HVLineHash(TiledHash):
    """Horizontal and vertical line hashes as two channels per region (h first, then v).

    Output of ``counts``: ``(2 · regions, L, L)``, region-major: ``hvline:regions=4`` has 8
    channels. With regions 2 or 4 it keeps which half/quadrant an edge is in: more useful for
    steering, and more leakage. Source: thesis §4.2 (multi-channel and region-based hashes).
    """

    name: ClassVar[str] = "hvline"
    directions: ClassVar[tuple[str, ...]] = ("h", "v")
