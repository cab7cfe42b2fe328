"""Taras et al.'s hashes: min/max along a fixed random set of straight lines or circles.

In their camera the features are mirror patterns fixed at manufacture; here they are drawn once
from ``seed`` (and the region index and frame size), so a given image always gives the same hash.
"""

from __future__ import annotations

import dataclasses
import math
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from privnav.hashes.histogram import Extrema, HistogramHash

Pixels = NDArray[np.int64]
"""Flat pixel indices ``row * W + col`` of one feature, without repeats."""


@dataclasses.dataclass(frozen=True)
class _Layout:
    """Every feature of every channel, packed for one gather and one ``reduceat``."""

    pixels: NDArray[np.intp]  # all features' flat indices, concatenated
    starts: NDArray[np.intp]  # where each feature begins in ``pixels``
    per_channel: list[int]  # features per channel, in channel order
    channel: NDArray[np.intp]  # the channel of each feature


GATHER_BYTES = 1 << 20
"""Pixels gathered per chunk of a batch (bytes): about a core's L2 cache."""


@dataclasses.dataclass(frozen=True)
class RandomFeatureHash(HistogramHash):
    """Shared machinery: features drawn per region, gathered and reduced in one pass."""

    seed: int = 0
    _layouts: dict[tuple[int, int], _Layout] = dataclasses.field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def _draw(self, rng: np.random.Generator, height: int, width: int) -> list[Pixels]:
        raise NotImplementedError

    def _min_region_side(self) -> int:
        return 2

    def _layout(self, height: int, width: int) -> _Layout:
        if (height, width) in self._layouts:
            return self._layouts[(height, width)]
        component = type(self).__name__
        features: list[Pixels] = []
        per_channel = []
        for index, (rows, cols) in enumerate(self.region_slices(height, width)):
            region_h, region_w = rows.stop - rows.start, cols.stop - cols.start
            if min(region_h, region_w) < self._min_region_side():
                raise ValueError(
                    f"{component}: a region of {region_h}x{region_w} pixels (frame "
                    f"{height}x{width}, {self.n_regions} regions) is too small; need at least "
                    f"{self._min_region_side()} pixels a side"
                )
            rng = np.random.default_rng([self.seed, index, height, width])
            drawn = self._draw(rng, region_h, region_w)
            for local in drawn:
                local_rows, local_cols = np.divmod(local, region_w)
                features.append((local_rows + rows.start) * width + local_cols + cols.start)
            per_channel.append(len(drawn))
        lengths = np.array([len(f) for f in features])
        layout = _Layout(
            pixels=np.concatenate(features).astype(np.intp),
            starts=np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.intp),
            per_channel=per_channel,
            channel=np.repeat(np.arange(len(per_channel), dtype=np.intp), per_channel),
        )
        self._layouts[(height, width)] = layout
        return layout

    def _count_features(self, height: int, width: int) -> list[int]:
        return list(self._layout(height, width).per_channel)

    def feature_pixels(self, height: int, width: int) -> list[list[Pixels]]:
        """Per channel, the flat pixel indices of each feature (for figures and tests)."""
        layout = self._layout(height, width)
        ends = [*layout.starts[1:], len(layout.pixels)]
        flat = [layout.pixels[s:e] for s, e in zip(layout.starts, ends, strict=True)]
        out, start = [], 0
        for n in layout.per_channel:
            out.append(flat[start : start + n])
            start += n
        return out

    def feature_extrema(self, greys: NDArray[np.uint8]) -> tuple[Extrema, NDArray[np.intp]]:
        batch, height, width = greys.shape
        layout = self._layout(height, width)
        flat = greys.reshape(batch, height * width)
        mn = np.empty((batch, len(layout.starts)), np.uint8)
        mx = np.empty_like(mn)
        # a few frames at a time, so the gathered pixels stay in cache: gathering a whole batch
        # at once made the batch path 4-6x slower per frame than single frames
        chunk = max(1, GATHER_BYTES // len(layout.pixels))
        for i in range(0, batch, chunk):
            gathered = flat[i : i + chunk, layout.pixels]
            mn[i : i + chunk] = np.minimum.reduceat(gathered, layout.starts, axis=1)
            mx[i : i + chunk] = np.maximum.reduceat(gathered, layout.starts, axis=1)
        return (mn, mx), layout.channel


def _raster(rows: NDArray[np.float64], cols: NDArray[np.float64], width: int) -> Pixels:
    flat = np.rint(rows).astype(np.int64) * width + np.rint(cols).astype(np.int64)
    return np.unique(flat)


@dataclasses.dataclass(frozen=True)
class RandomLinesHash(RandomFeatureHash):
    """Min/max along ``lines`` random straight lines per region (Taras et al.).

    ``segment=0``: each line is a chord from one side of the region to another (points drawn
    uniformly on two different sides); ``segment=k``: a segment ``k`` pixels long at a random
    position and angle. Input: uint8 grey ``(H, W)``; output of ``counts``: ``(regions, L, L)``.
    Keeps: contrast statistics along long, oriented paths. Destroys: positions; a line mixes
    pixels from far apart, so local edges are harder to place than with short segments.

    Args:
        lines: number of lines per region.
        segment: line length in pixels, or 0 for chords across the region.
        seed: draws the fixed line pattern.
    """

    name: ClassVar[str] = "random-lines"
    lines: int = 256
    segment: int = 0

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.lines < 1:
            raise ValueError(f"RandomLinesHash: lines must be >= 1; got lines={self.lines}")
        if self.segment < 0 or self.segment == 1:
            raise ValueError(
                f"RandomLinesHash: segment must be 0 (chords) or >= 2 pixels; got {self.segment}"
            )

    def _min_region_side(self) -> int:
        return max(2, self.segment)

    def _draw(self, rng: np.random.Generator, height: int, width: int) -> list[Pixels]:
        features: list[Pixels] = []
        ends: tuple[tuple[float, float], tuple[float, float]]
        while len(features) < self.lines:
            if self.segment:
                angle = rng.uniform(0.0, math.pi)
                half_r = 0.5 * (self.segment - 1) * math.sin(angle)
                half_c = 0.5 * (self.segment - 1) * math.cos(angle)
                centre_r = rng.uniform(abs(half_r), height - 1 - abs(half_r))
                centre_c = rng.uniform(abs(half_c), width - 1 - abs(half_c))
                ends = (
                    (centre_r - half_r, centre_c - half_c),
                    (centre_r + half_r, centre_c + half_c),
                )
            else:
                first, second = rng.choice(4, size=2, replace=False)
                ends = (
                    _point_on_side(rng, int(first), height, width),
                    _point_on_side(rng, int(second), height, width),
                )
            (r0, c0), (r1, c1) = ends
            n = math.ceil(max(abs(r1 - r0), abs(c1 - c0))) + 1
            t = np.linspace(0.0, 1.0, n)
            pixels = _raster(r0 + t * (r1 - r0), c0 + t * (c1 - c0), width)
            if len(pixels) >= 2:
                features.append(pixels)
        return features


def _point_on_side(
    rng: np.random.Generator, side: int, height: int, width: int
) -> tuple[float, float]:
    u = rng.uniform()
    if side == 0:  # top
        return 0.0, u * (width - 1)
    if side == 1:  # right
        return u * (height - 1), width - 1.0
    if side == 2:  # bottom
        return height - 1.0, u * (width - 1)
    return u * (height - 1), 0.0  # left


@dataclasses.dataclass(frozen=True)
class RandomCirclesHash(RandomFeatureHash):
    """Min/max along the outlines of ``circles`` random circles per region.

    As in Taras et al.'s public reconstruction challenge. Radii are uniform between 1.5 pixels
    and half the region's shorter side; every circle lies inside its region. Output of
    ``counts``: ``(regions, L, L)``. Keeps: contrast statistics on closed curves (rotation of the
    image about a circle's centre leaves its feature unchanged). Destroys: positions.

    Args:
        circles: number of circles per region.
        seed: draws the fixed circle pattern.
    """

    name: ClassVar[str] = "random-circles"
    circles: int = 256

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.circles < 1:
            raise ValueError(f"RandomCirclesHash: circles must be >= 1; got circles={self.circles}")

    def _min_region_side(self) -> int:
        return 4

    def _draw(self, rng: np.random.Generator, height: int, width: int) -> list[Pixels]:
        features = []
        max_radius = 0.5 * (min(height, width) - 1)
        for _ in range(self.circles):
            radius = rng.uniform(1.5, max_radius)
            centre_r = rng.uniform(radius, height - 1 - radius)
            centre_c = rng.uniform(radius, width - 1 - radius)
            angles = np.linspace(
                0.0, 2 * math.pi, math.ceil(4 * math.pi * radius) + 4, endpoint=False
            )
            features.append(
                _raster(
                    centre_r + radius * np.sin(angles), centre_c + radius * np.cos(angles), width
                )
            )
        return features
