"""Semantic waypoints: named places along the loop, each at an arc length.

Derived from the room alone (no MuJoCo, no camera): the start line, every piece of furniture the
lane passes within ``near_m``, and the apex of every turn with its direction. A user can name
their own in a YAML file::

    - {name: back at the dock, s_m: 0.0}
    - {name: kitchen doorway, s_m: 7.4}
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Literal

import numpy as np
import yaml

from privnav.sim.layout import place_obstacles
from privnav.sim.scene import SceneConfig
from privnav.sim.track import Track

WaypointKind = Literal["start", "furniture", "turn", "user"]

NEAR_M = 0.6
"""Furniture counts as passed when its footprint comes this close to the centreline [m]."""
TURN_RADIUS_M = 2.0
"""A turn is a stretch of the loop tighter than this radius; its apex is its tightest point."""


@dataclasses.dataclass(frozen=True)
class Waypoint:
    name: str
    s_m: float
    """Arc length of the place along the loop [m], in [0, track length)."""
    kind: WaypointKind = "user"


def derive_waypoints(
    scene: SceneConfig,
    track: Track | None = None,
    near_m: float = NEAR_M,
    turn_radius_m: float = TURN_RADIUS_M,
) -> list[Waypoint]:
    """The room's waypoints, sorted by arc length: start, furniture passed, turn apexes.

    >>> from privnav.sim.scene import make_scene
    >>> [w.name for w in derive_waypoints(make_scene("empty"))][:1]
    ['start line']
    """
    if not near_m > 0 or not turn_radius_m > 0:
        raise ValueError(
            f"derive_waypoints: near_m and turn_radius_m must be > 0; got {near_m!r}, {turn_radius_m!r}"
        )
    track = track or Track(scene.track)
    places = [Waypoint("start line", 0.0, "start")]
    for obstacle in place_obstacles(scene, track):
        outline = obstacle.footprint()
        gaps = np.linalg.norm(track.points[:, None, :] - outline[None, :, :], axis=2).min(axis=1)
        nearest = int(np.argmin(gaps))
        if gaps[nearest] < near_m:
            places.append(
                Waypoint(f"passing the {obstacle.name}", float(track.s_m[nearest]), "furniture")
            )
    tight = np.abs(track.curvature) > 1.0 / turn_radius_m
    if tight.any() and not tight.all():
        # stretches of consecutive tight samples, wrapping round the loop
        start = int(np.flatnonzero(~tight)[0])
        order = np.roll(np.arange(len(tight)), -start)
        runs: list[list[int]] = []
        for i in order:
            if tight[i]:
                if runs and runs[-1][-1] == (i - 1) % len(tight):
                    runs[-1].append(int(i))
                else:
                    runs.append([int(i)])
        apexes = sorted(
            (max(run, key=lambda i: abs(track.curvature[i])) for run in runs),
            key=lambda i: track.s_m[i],
        )
        for n, apex in enumerate(apexes, start=1):  # numbered along the loop from the start
            side = "left" if track.curvature[apex] > 0 else "right"
            places.append(Waypoint(f"turn {n} ({side}) apex", float(track.s_m[apex]), "turn"))
    return sorted(places, key=lambda w: w.s_m)


def load_waypoints(path: str | Path, track_length_m: float) -> list[Waypoint]:
    """A user's own waypoints from YAML: a list of ``{name, s_m}`` (arc length along the loop)."""
    data = yaml.safe_load(Path(path).read_text())
    if not isinstance(data, list):
        raise ValueError(
            f"{path}: expected a list of {{name, s_m}} mappings; got {type(data).__name__}"
        )
    places = []
    for i, entry in enumerate(data):
        if not isinstance(entry, dict) or set(entry) != {"name", "s_m"}:
            raise ValueError(
                f"{path}: entry {i} must have exactly the keys name and s_m; got {entry!r}"
            )
        s = entry["s_m"]
        if isinstance(s, bool) or not isinstance(s, int | float) or not 0 <= s < track_length_m:
            raise ValueError(
                f"{path}: entry {i} ({entry['name']!r}): s_m must be in [0, {track_length_m:.2f}) m, "
                f"the loop's length; got {s!r}"
            )
        places.append(Waypoint(str(entry["name"]), float(s), "user"))
    return sorted(places, key=lambda w: w.s_m)


def loop_distance(a: np.ndarray, b: np.ndarray | float, length_m: float | np.ndarray) -> np.ndarray:
    """Distance along a loop of ``length_m`` between arc lengths, the short way round [m].

    >>> float(loop_distance(np.array(0.5), 18.0, 18.5))
    1.0
    """
    d = np.abs(np.asarray(a, np.float64) - b) % length_m
    return np.minimum(d, length_m - d)


def waypoint_positions(waypoints: list[Waypoint], track: Track) -> np.ndarray:
    """``(N, 2)`` positions [m] of the waypoints on the centreline (for the map figure)."""
    return np.array([track.pose_at(w.s_m)[:2] for w in waypoints]).reshape(-1, 2)


__all__ = [
    "NEAR_M",
    "TURN_RADIUS_M",
    "Waypoint",
    "derive_waypoints",
    "load_waypoints",
    "loop_distance",
    "waypoint_positions",
]
