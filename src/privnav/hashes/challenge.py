"""The Taras et al. privacy-reconstruction-challenge form: per-circle (max, min), no histogram.

The challenge gives the attacker, for every frame, the maximum and the minimum intensity along
each of 2000 circle outlines of radius 15-50 pixels, the circles drawn afresh for every frame
(their positions are not part of the hash). privnav keeps it as a reference point on the
privacy-utility front: it is the literature's form, not one of privnav's histogram hashes.
"""

from __future__ import annotations

import dataclasses
import math
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from privnav.hashes.base import ImageHash, to_grey_batch


@dataclasses.dataclass(frozen=True)
class ChallengeCirclesHash(ImageHash):
    """Per circle, the (max, min) of the pixels on its outline; new circles every frame.

    Input: uint8 grey ``(H, W)`` (RGB converted). Output of :meth:`encode`: uint8
    ``(2, 1, circles)``, channel 0 the maxima and channel 1 the minima of circle ``i`` in column
    ``i`` (the challenge's (max, min) order), unbinned. Frame ``k`` that this hash object encodes
    (counting from 0, in call order, batches frame by frame) uses circles drawn from
    ``(seed, k, H, W)``: the same frame encoded twice gets two different hashes, and the column
    order says nothing about where a circle was. The sensor holds two 8-bit registers per circle
    (4000 for the default) and a circle generator; it destroys every position and every pixel not
    on a circle, and keeps each outline's contrast range.

    Args:
        circles: circles per frame (the challenge: 2000).
        radius_min, radius_max: radius range in pixels (the challenge: 15 to 50), clipped to
            half the frame's shorter side; every circle lies inside the frame.
        seed: seeds the sequence of per-frame circle draws.
    """

    name: ClassVar[str] = "challenge-circles"
    circles: int = 2000
    radius_min: int = 15
    radius_max: int = 50
    seed: int = 0
    _frames: list[int] = dataclasses.field(
        default_factory=lambda: [0], init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        for key in ("circles", "radius_min", "radius_max", "seed"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int):
                raise TypeError(f"ChallengeCirclesHash: {key} must be an int; got {value!r}")
        if self.circles < 1:
            raise ValueError(f"ChallengeCirclesHash: circles must be >= 1; got {self.circles}")
        if not 1 <= self.radius_min <= self.radius_max:
            raise ValueError(
                "ChallengeCirclesHash: needs 1 <= radius_min <= radius_max; got "
                f"radius_min={self.radius_min}, radius_max={self.radius_max}"
            )

    def output_shape(self, height: int, width: int) -> tuple[int, int, int]:
        self._radii(height, width)  # validates the frame size
        return (2, 1, self.circles)

    def _radii(self, height: int, width: int) -> tuple[float, float]:
        largest = 0.5 * (min(height, width) - 1)
        if self.radius_min > largest:
            raise ValueError(
                f"ChallengeCirclesHash: radius_min={self.radius_min} does not fit a "
                f"{height}x{width} frame (largest radius {largest:.1f})"
            )
        return float(self.radius_min), min(float(self.radius_max), largest)

    def draw(
        self, frame: int, height: int, width: int
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """The circles of frame number ``frame``: centre rows, centre columns and radii
        ``(circles,)`` [px]."""
        low, high = self._radii(height, width)
        rng = np.random.default_rng([self.seed, frame, height, width])
        radii = rng.uniform(low, high, self.circles)
        rows = rng.uniform(radii, height - 1 - radii)
        cols = rng.uniform(radii, width - 1 - radii)
        return rows, cols, radii

    def outline_pixels(self, frame: int, height: int, width: int) -> NDArray[np.intp]:
        """Flat pixel indices ``(circles, S)`` of each circle's outline (points sampled every
        half pixel of arc; repeats are harmless to a max and a min)."""
        rows, cols, radii = self.draw(frame, height, width)
        samples = math.ceil(4 * math.pi * float(radii.max())) + 4
        angles = np.linspace(0.0, 2 * math.pi, samples, endpoint=False)
        r = np.rint(rows[:, None] + radii[:, None] * np.sin(angles)).astype(np.intp)
        c = np.rint(cols[:, None] + radii[:, None] * np.cos(angles)).astype(np.intp)
        return r * width + c

    def encode_batch(self, greys: NDArray[np.uint8]) -> NDArray[np.uint8]:
        """Encode a batch ``(B, H, W)`` (or RGB), frame by frame, to uint8 ``(B, 2, 1, circles)``."""
        greys = to_grey_batch(greys, "ChallengeCirclesHash")
        batch, height, width = greys.shape
        out = np.empty((batch, 2, 1, self.circles), np.uint8)
        for b in range(batch):
            frame = self._frames[0]
            self._frames[0] += 1
            values = greys[b].ravel()[self.outline_pixels(frame, height, width)]
            out[b, 0, 0] = values.max(axis=1)
            out[b, 1, 0] = values.min(axis=1)
        return out


__all__ = ["ChallengeCirclesHash"]
