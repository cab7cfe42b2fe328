"""Track geometry: the taped loop's centreline as a closed curve, and where a car is on it."""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray


@dataclasses.dataclass(frozen=True)
class TrackConfig:
    """A closed loop ``r(θ) = 1 + Σ a_n cos(nθ + φ_n)`` scaled to the room, driven anticlockwise
    (or clockwise).

    A star-shaped polar curve never crosses itself; harmonics with ``a_n n² > 1 − a_n`` make
    parts of it concave, so the loop turns right as well as left.
    """

    scale_x_m: float = 3.0
    """Half-extent scale along x [m] before harmonics."""
    scale_y_m: float = 2.3
    """Half-extent scale along y [m] before harmonics."""
    harmonics: tuple[tuple[int, float, float], ...] = ((2, 0.10, 0.5), (3, 0.20, 0.3))
    """(order n, amplitude a_n, phase φ_n [rad]) of each harmonic."""
    lane_width_m: float = 0.6
    """Distance between the two edge tapes [m]."""
    tape_width_m: float = 0.03
    """Width of each tape line [m]."""
    spacing_m: float = 0.01
    """Resolution of the sampled centreline [m]."""
    clockwise: bool = False
    """Drive the loop clockwise: the same curve, arc length running the other way (mirrored turns)."""
    network: str = "loop"
    """The taped layout (:mod:`privnav.sim.network`): ``loop`` (the loop alone), ``chord`` (the
    loop and a chord across it: two Y-junctions), ``dock`` (the loop and a spur into its interior
    ending at the dock: a T-junction) or ``eight`` (a figure-of-eight instead of the loop, its
    crossing driven straight over; ``harmonics`` are then unused)."""
    junction_fraction: float = 0.1
    """Where along the loop (arc-length fraction) the chord leaves or the spur branches off."""
    chord_fraction: float = 0.45
    """Arc-length fraction of the loop between the chord's two junctions."""
    branch_radius_m: float = 0.8
    """Radius of the chord's and the spur's bends [m] (the car turns no tighter than ~0.55 m)."""
    spur_length_m: float = 0.9
    """Straight part of the spur after its bend, up to the dead end [m]."""
    untaped_edges: tuple[str, ...] = ()
    """An ablation, not a layout: edges of the network drawn without tape (the others' tape
    then runs on where it would have been cut for them), the same room and edges otherwise.
    What a policy does at a junction whose other branch it cannot see."""

    def __post_init__(self) -> None:
        for key in ("scale_x_m", "scale_y_m", "lane_width_m", "tape_width_m", "spacing_m"):
            value = getattr(self, key)
            if not isinstance(value, int | float) or not value > 0:
                raise ValueError(f"TrackConfig: {key} must be a number > 0; got {value!r}")
        if self.network not in ("loop", "chord", "dock", "eight"):
            raise ValueError(
                "TrackConfig: network must be one of loop, chord, dock, eight; got "
                f"{self.network!r}"
            )
        if not 0.1 <= self.chord_fraction <= 0.9:
            raise ValueError(
                f"TrackConfig: chord_fraction must be in [0.1, 0.9]; got {self.chord_fraction!r}"
            )
        for key in ("branch_radius_m", "spur_length_m"):
            if not getattr(self, key) > 0:
                raise ValueError(f"TrackConfig: {key} must be > 0; got {getattr(self, key)!r}")
        if not all(isinstance(name, str) for name in self.untaped_edges):
            raise ValueError(
                f"TrackConfig: untaped_edges must be edge names; got {self.untaped_edges!r}"
            )
        if sum(abs(a) for _, a, _ in self.harmonics) >= 1.0:
            raise ValueError(
                "TrackConfig: the harmonic amplitudes must sum to < 1 so the loop stays "
                f"star-shaped (no self-crossing); got harmonics={self.harmonics}"
            )


class Projection(NamedTuple):
    """Where a point lies relative to the centreline."""

    s_m: float
    """Arc length of the closest centreline point, in ``[0, length_m)`` [m]."""
    cte_m: float
    """Signed cross-track error [m]: positive when the point is left of the driving direction."""
    heading_rad: float
    """Direction of travel of the centreline at that point [rad]."""


class Track:
    """The sampled centreline of a :class:`TrackConfig`, with projections and lookups.

    >>> track = Track(TrackConfig())
    >>> round(track.length_m, 1)
    18.5
    >>> x, y, heading = track.pose_at(0.0)
    >>> abs(track.project(x, y).cte_m) < 1e-9
    True
    """

    def __init__(self, config: TrackConfig) -> None:
        self.config = config
        theta = np.linspace(0.0, 2 * math.pi, 20000, endpoint=False)
        if config.clockwise:  # same start point, travelled the other way round
            theta = (-theta) % (2 * math.pi)
        if config.network == "eight":  # Bernoulli's lemniscate, stretched: crosses at the centre
            denominator = 1.0 + np.sin(theta) ** 2
            dense = np.stack(
                [
                    config.scale_x_m * np.cos(theta) / denominator,
                    1.6 * config.scale_y_m * np.sin(theta) * np.cos(theta) / denominator,
                ],
                1,
            )
        else:
            radius = np.ones_like(theta)
            for order, amplitude, phase in config.harmonics:
                radius += amplitude * np.cos(order * theta + phase)
            dense = np.stack(
                [
                    config.scale_x_m * radius * np.cos(theta),
                    config.scale_y_m * radius * np.sin(theta),
                ],
                1,
            )
        dense -= 0.5 * (dense.min(axis=0) + dense.max(axis=0))  # centre the loop in the room
        closed = np.vstack([dense, dense[:1]])
        cumulative = np.concatenate(
            [[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))]
        )
        self.length_m = float(cumulative[-1])
        n = max(16, round(self.length_m / config.spacing_m))
        self.s_m = np.linspace(0.0, self.length_m, n, endpoint=False)
        self.points = np.stack(
            [
                np.interp(self.s_m, cumulative, closed[:, 0]),
                np.interp(self.s_m, cumulative, closed[:, 1]),
            ],
            1,
        )
        step = np.roll(self.points, -1, axis=0) - self.points
        self._segment_length = np.linalg.norm(step, axis=1)
        self._tangent = step / self._segment_length[:, None]
        self.headings = np.arctan2(self._tangent[:, 1], self._tangent[:, 0])
        # what project() reads at every step: contiguous coordinates, and Python floats
        self._xs, self._ys = self.points[:, 0].copy(), self.points[:, 1].copy()
        self._tangent_x, self._tangent_y = (
            self._tangent[:, 0].tolist(),
            self._tangent[:, 1].tolist(),
        )
        self._x_list, self._y_list = self._xs.tolist(), self._ys.tolist()
        self._segment_length_list = self._segment_length.tolist()
        self._s_list, self._heading_list = self.s_m.tolist(), self.headings.tolist()
        turn = np.angle(np.exp(1j * (np.roll(self.headings, -1) - np.roll(self.headings, 1))))
        self.curvature = turn / (2 * config.spacing_m)
        """Signed curvature at each sample [1/m]: positive for left turns."""
        change = np.abs(np.gradient(self.curvature, self.s_m))
        self.bend_weights = change / change.sum()
        """How fast the curvature changes at each sample (|dk/ds|), normalised to sum to 1: where
        the steering must change (S-bends, the entries of tight bends). ``bend_starts`` draws
        from it."""

    @property
    def half_width_m(self) -> float:
        return 0.5 * self.config.lane_width_m

    def project(self, x: float, y: float) -> Projection:
        """Closest point of the centreline to ``(x, y)``, refined onto its two segments.

        The refinement is done in Python floats, the same operations in the same order as on
        numpy's 2-vectors (to the bit; tested), at about a quarter of the cost: it runs at
        every env step."""
        x, y = float(x), float(y)
        d2 = self._xs - x
        dy = self._ys - y
        d2 *= d2
        dy *= dy
        d2 += dy
        i = int(np.argmin(d2))
        best_dist2, t, j = math.inf, 0.0, i
        for candidate in ((i - 1) % len(self.points), i):
            px, py = self._x_list[candidate], self._y_list[candidate]
            tx, ty = self._tangent_x[candidate], self._tangent_y[candidate]
            rx, ry = x - px, y - py
            along = min(max(rx * tx + ry * ty, 0.0), self._segment_length_list[candidate])
            ex, ey = rx - along * tx, ry - along * ty
            dist2 = ex * ex + ey * ey
            if dist2 < best_dist2:
                best_dist2, t, j = dist2, along, candidate
        tx, ty = self._tangent_x[j], self._tangent_y[j]
        cte = tx * (y - self._y_list[j]) - ty * (x - self._x_list[j])
        s = (self._s_list[j] + t) % self.length_m
        return Projection(s_m=s, cte_m=cte, heading_rad=self._heading_list[j])

    def pose_at(self, s_m: float, offset_m: float = 0.0) -> tuple[float, float, float]:
        """``(x, y, heading)`` of the centreline at arc length ``s_m``, shifted ``offset_m`` left."""
        s = s_m % self.length_m
        j = int(np.searchsorted(self.s_m, s, side="right") - 1)
        t = s - self.s_m[j]
        point = self.points[j] + t * self._tangent[j]
        normal = np.array([-self._tangent[j, 1], self._tangent[j, 0]])
        point = point + offset_m * normal
        return float(point[0]), float(point[1]), float(self.headings[j])

    def points_at(self, s_m: NDArray[np.float64], offset_m: float = 0.0) -> NDArray[np.float64]:
        """``(x, y)`` of the centreline at each arc length of ``s_m``, ``(N, 2)`` [m]: what
        :meth:`pose_at` gives for each, to the bit, in one pass."""
        s = np.remainder(np.asarray(s_m, np.float64), self.length_m)
        j = np.searchsorted(self.s_m, s, side="right") - 1
        tangent = self._tangent[j]
        point = self.points[j] + (s - self.s_m[j])[:, None] * tangent
        normal = np.stack([-tangent[:, 1], tangent[:, 0]], 1)
        return point + offset_m * normal

    def offset_curve(self, offset_m: float) -> NDArray[np.float64]:
        """The centreline shifted ``offset_m`` to the left (negative: right), ``(N, 2)`` [m]."""
        normal = np.stack([-self._tangent[:, 1], self._tangent[:, 0]], 1)
        return self.points + offset_m * normal

    def progress_delta(self, s_from_m: float, s_to_m: float) -> float:
        """Signed arc length travelled from ``s_from_m`` to ``s_to_m``, the short way round [m]."""
        delta = (s_to_m - s_from_m) % self.length_m
        return delta - self.length_m if delta > 0.5 * self.length_m else delta
