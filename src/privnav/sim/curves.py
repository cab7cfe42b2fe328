"""Centrelines of a road network's edges, sampled as ``(N, 2)`` points [m]: stretches of a track,
arcs, lines, and the chords and spurs that branch off a loop.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from privnav.sim.track import Track


def closed(points: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.vstack([points, points[:1]])


def nearest_distances(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """The distance from each point of ``a`` ``(N, 2)`` to the nearest of ``b`` ``(M, 2)`` [m].

    To the bit what ``np.min(np.linalg.norm(a[:, None] - b[None], axis=2), axis=1)`` gives (the
    squares are summed in the same order and the square root is monotonic), 6-7x faster: no
    ``(N, M, 2)`` array, and one square root per point of ``a``.
    """
    dx = a[:, 0, None] - b[None, :, 0]
    dy = a[:, 1, None] - b[None, :, 1]
    dx *= dx
    dy *= dy
    dx += dy
    return np.sqrt(dx.min(axis=1))


def loop_between(track: Track, s_from_m: float, s_to_m: float) -> NDArray[np.float64]:
    n = max(2, round((s_to_m - s_from_m) / track.config.spacing_m) + 1)
    return track.points_at(np.linspace(s_from_m, s_to_m, n))


def arc(
    x: float, y: float, heading: float, turn: float, radius: float, spacing: float
) -> NDArray[np.float64]:
    """Points of an arc from ``(x, y, heading)`` turning ``turn`` rad (positive: left)."""
    side = math.copysign(1.0, turn)
    cx, cy = x - side * radius * math.sin(heading), y + side * radius * math.cos(heading)
    n = max(2, math.ceil(abs(turn) * radius / spacing) + 1)
    angles = heading - side * math.pi / 2 + np.linspace(0.0, turn, n)
    return np.stack([cx + radius * np.cos(angles), cy + radius * np.sin(angles)], 1)


def line(a: NDArray[np.float64], b: NDArray[np.float64], spacing: float) -> NDArray[np.float64]:
    n = max(2, math.ceil(float(np.linalg.norm(b - a)) / spacing) + 1)
    return a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)


def join(*parts: NDArray[np.float64]) -> NDArray[np.float64]:
    out = [parts[0]]
    for part in parts[1:]:
        out.append(part[1:] if np.allclose(part[0], out[-1][-1], atol=1e-6) else part)
    points = np.vstack(out)
    keep = np.concatenate([[True], np.linalg.norm(np.diff(points, axis=0), axis=1) > 1e-6])
    return points[keep]


def dubins_chord(
    track: Track, s_a: float, s_b: float, side: float, radius: float
) -> NDArray[np.float64]:
    """Arc - straight - arc from the loop at ``s_a`` to the loop at ``s_b``, both arcs turning
    toward the interior (``side``: +1 left), leaving and joining with the loop's heading."""
    spacing = track.config.spacing_m
    xa, ya, ha = track.pose_at(s_a)
    xb, yb, hb = track.pose_at(s_b)
    ca = np.array([xa - side * radius * math.sin(ha), ya + side * radius * math.cos(ha)])
    cb = np.array([xb - side * radius * math.sin(hb), yb + side * radius * math.cos(hb)])
    direction = math.atan2(cb[1] - ca[1], cb[0] - ca[0])  # outer tangent: parallel to centres
    turn_a = math.remainder(direction - ha, 2 * math.pi)
    turn_b = math.remainder(hb - direction, 2 * math.pi)
    if side * turn_a < 0:
        turn_a += side * 2 * math.pi
    if side * turn_b < 0:
        turn_b += side * 2 * math.pi
    first = arc(xa, ya, ha, turn_a, radius, spacing)
    last_start = cb + side * radius * np.array([math.sin(direction), -math.cos(direction)])
    last = arc(float(last_start[0]), float(last_start[1]), direction, turn_b, radius, spacing)
    return join(first, line(first[-1], last[0], spacing), last)


def spur(
    track: Track, s_t: float, side: float, radius: float, length_m: float
) -> NDArray[np.float64]:
    """A quarter arc off the loop at ``s_t`` toward the interior, then straight to a dead end."""
    spacing = track.config.spacing_m
    x, y, heading = track.pose_at(s_t)
    bend = arc(x, y, heading, side * math.pi / 2, radius, spacing)
    end_heading = heading + side * math.pi / 2
    end = bend[-1] + length_m * np.array([math.cos(end_heading), math.sin(end_heading)])
    return join(bend, line(bend[-1], end, spacing))


__all__ = [
    "arc",
    "closed",
    "dubins_chord",
    "join",
    "line",
    "loop_between",
    "nearest_distances",
    "spur",
]
