"""The thesis hashes: k×k patches and k×1 line segments, globally, per region or per grid cell.

:class:`TiledHash` is their shared machinery (features that tile each region without overlap,
reduced one direction at a time); the concrete hashes only name their directions.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from privnav.hashes.histogram import Extrema, HistogramHash


def _reduce_cols(x: NDArray[np.uint8], k: int, op: np.ufunc) -> NDArray[np.uint8]:
    """``op`` over vertical runs of ``k`` pixels: ``(B, H, W)`` → ``(B, H // k, W)``.

    Splitting axis 1 needs no copy, and numpy reduces that middle axis while vectorising over
    the contiguous last one.
    """
    batch, height, width = x.shape
    m = height // k
    return op.reduce(x[:, : m * k].reshape(batch, m, k, width), axis=2)


def _rows_leading(x: NDArray[np.uint8], k: int) -> NDArray[np.uint8]:
    """Horizontal runs of ``k`` pixels with the run axis first: ``(B, H, W)`` → ``(k, B, H, W // k)``.

    One contiguous copy; reducing over the leading axis then vectorises across all segments,
    2-4× faster than ``reshape(..., k).min(-1)`` (a short, slow last-axis reduction) and than
    transposing the frame.
    """
    batch, height, width = x.shape
    n = width // k
    return np.ascontiguousarray(np.moveaxis(x[:, :, : n * k].reshape(batch, height, n, k), 3, 0))


@dataclasses.dataclass(frozen=True)
class TiledHash(HistogramHash):
    """A hash whose features tile each region without overlap (patches, line segments).

    Features run left to right, top to bottom; pixels at the end of a row or column that do not
    fill a whole segment or patch are ignored. Vertical segments are reduced in place, horizontal
    ones after one copy that puts the segment axis first (see ``_rows_leading``).

    Args:
        segment: ``k``, the line length or patch side in pixels; must fit every region.
    """

    segment: int = 16
    _tilings: dict[tuple[int, int], _Tiling] = dataclasses.field(
        default_factory=dict, init=False, repr=False, compare=False
    )
    directions: ClassVar[tuple[str, ...]]
    """Feature kinds per region, in channel order: "h" (k×1 along rows), "v" (along columns) or
    "patch" (k×k)."""

    def _check_fits(self, height: int, width: int) -> None:
        component = type(self).__name__
        if self.segment < 1:
            raise ValueError(f"{component}: segment must be >= 1 pixel; got segment={self.segment}")
        slices = self.region_slices(height, width)
        region_h = min(r.stop - r.start for r, _ in slices)
        region_w = min(c.stop - c.start for _, c in slices)
        if region_h == 0 or region_w == 0:
            raise ValueError(
                f"{component}: a {height}x{width} frame cannot be split into regions={self.regions}"
            )
        along_rows = any(d in ("h", "patch") for d in self.directions)
        along_cols = any(d in ("v", "patch") for d in self.directions)
        if along_rows and self.segment > region_w:
            raise ValueError(
                f"{component}: segment={self.segment} does not fit a region {region_w} pixels wide"
            )
        if along_cols and self.segment > region_h:
            raise ValueError(
                f"{component}: segment={self.segment} does not fit a region {region_h} pixels high"
            )

    def _count_features(self, height: int, width: int) -> list[int]:
        self._check_fits(height, width)
        k = self.segment
        counts = []
        for rows, cols in self.region_slices(height, width):
            region_h, region_w = rows.stop - rows.start, cols.stop - cols.start
            for direction in self.directions:
                if direction == "h":
                    counts.append(region_h * (region_w // k))
                elif direction == "v":
                    counts.append((region_h // k) * region_w)
                else:
                    counts.append((region_h // k) * (region_w // k))
        return counts

    def _tiling(self, height: int, width: int) -> _Tiling:
        """Which rows and columns each direction reduces, and the channel of every reduced
        position (cached per frame size)."""
        key = (height, width)
        if key in self._tilings:
            return self._tilings[key]
        k = self.segment
        slices = self.region_slices(height, width)
        row_parts = list(dict.fromkeys((r.start, r.stop) for r, _ in slices))
        col_parts = list(dict.fromkeys((c.start, c.stop) for _, c in slices))
        rows_used, row_segments = _usable(row_parts, k)
        cols_used, col_segments = _usable(col_parts, k)
        band = np.arange(row_parts[0][0], row_parts[-1][1], dtype=np.intp)
        n_dirs = len(self.directions)
        shapes = {
            "h": (len(band), len(cols_used) // k),
            "v": (len(rows_used) // k, width),
            "patch": (len(rows_used) // k, len(cols_used) // k),
        }
        channels = {d: np.empty(shapes[d], np.intp) for d in self.directions}
        for cell, (rows, cols) in enumerate(slices):
            i = row_parts.index((rows.start, rows.stop))
            j = col_parts.index((cols.start, cols.stop))
            local_rows = slice(rows.start - band[0], rows.stop - band[0])
            cuts = {
                "h": (local_rows, col_segments[j]),
                "v": (row_segments[i], cols),
                "patch": (row_segments[i], col_segments[j]),
            }
            for d_index, direction in enumerate(self.directions):
                channels[direction][cuts[direction]] = cell * n_dirs + d_index
        tiling = _Tiling(
            band=band,
            rows_used=rows_used,
            cols_used=cols_used,
            channel=np.concatenate([channels[d].ravel() for d in self.directions]),
        )
        self._tilings[key] = tiling
        return tiling

    def feature_extrema(self, greys: NDArray[np.uint8]) -> tuple[Extrema, NDArray[np.intp]]:
        """One pass over the frame per direction, whatever the number of regions.

        The usable rows (columns) of every region side by side, features reduced over them at
        once; each reduced position's channel comes from a map made once per frame size, so the
        histogram is one vectorised pass however many cells the grid has.
        """
        batch, height, width = greys.shape
        k = self.segment
        tiling = self._tiling(height, width)
        lows, highs = [], []
        for direction in self.directions:
            if direction == "h":  # (B, band rows, segments along the used columns)
                band = _take(greys, tiling.band, axis=1)
                runs = _rows_leading(_take(band, tiling.cols_used, axis=2), k)
                mn, mx = np.minimum.reduce(runs, axis=0), np.maximum.reduce(runs, axis=0)
            elif direction == "v":  # (B, segments along the used rows, W)
                used = _take(greys, tiling.rows_used, axis=1)
                mn, mx = _reduce_cols(used, k, np.minimum), _reduce_cols(used, k, np.maximum)
            else:  # k×k blocks: vertical runs first, then horizontal runs of those
                used = _take(greys, tiling.rows_used, axis=1)
                low = _take(_reduce_cols(used, k, np.minimum), tiling.cols_used, axis=2)
                high = _take(_reduce_cols(used, k, np.maximum), tiling.cols_used, axis=2)
                mn = np.minimum.reduce(_rows_leading(low, k), axis=0)
                mx = np.maximum.reduce(_rows_leading(high, k), axis=0)
            lows.append(mn.reshape(batch, -1))
            highs.append(mx.reshape(batch, -1))
        if len(lows) == 1:
            return (lows[0], highs[0]), tiling.channel
        return (np.concatenate(lows, axis=1), np.concatenate(highs, axis=1)), tiling.channel


@dataclasses.dataclass(frozen=True)
class _Tiling:
    """A tiled hash's layout for one frame size: the band's rows, the rows and columns whole
    segments cover (side by side over the regions), and each reduced position's channel."""

    band: NDArray[np.intp]
    rows_used: NDArray[np.intp]
    cols_used: NDArray[np.intp]
    channel: NDArray[np.intp]


def _usable(parts: list[tuple[int, int]], k: int) -> tuple[NDArray[np.intp], list[slice]]:
    """The indices a region side's whole segments cover, side by side, and where each side's
    segments lie among all of them."""
    index, segments, count = [], [], 0
    for start, stop in parts:
        n = (stop - start) // k
        index.append(np.arange(start, start + n * k))
        segments.append(slice(count, count + n))
        count += n
    return np.concatenate(index).astype(np.intp), segments


def _take(x: NDArray[np.uint8], index: NDArray[np.intp], axis: int) -> NDArray[np.uint8]:
    """``x`` at ``index`` along ``axis``: a view when the index is one contiguous run."""
    if len(index) and index[-1] - index[0] == len(index) - 1:
        cut = [slice(None)] * x.ndim
        cut[axis] = slice(int(index[0]), int(index[-1]) + 1)
        return x[tuple(cut)]
    return np.take(x, index, axis=axis)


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
