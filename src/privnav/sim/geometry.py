"""The room as 2-D shapes for maps and plots, computed without MuJoCo."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import NDArray

from privnav.sim.layout import person_pose, place_obstacles, walker_paths
from privnav.sim.scene import SceneConfig
from privnav.sim.track import Track


@dataclasses.dataclass(frozen=True)
class MapGeometry:
    """The room as 2-D shapes for matplotlib plots (all in metres, world frame)."""

    centreline: NDArray[np.float64]
    left_edge: NDArray[np.float64]
    right_edge: NDArray[np.float64]
    obstacles: dict[str, NDArray[np.float64]]
    """Footprint outline of each piece of furniture (and the person, if any)."""
    walls: NDArray[np.float64]
    """Closed outline of the room, ``(5, 2)``."""
    track_length_m: float
    lane_width_m: float


def map_geometry(scene: SceneConfig, track: Track | None = None) -> MapGeometry:
    """Centreline, lane edges, furniture and walls of a room, from its config alone.

    The same seeded layout as the MuJoCo room (:func:`~privnav.sim.layout.place_obstacles`),
    without compiling a model: plots and reports can draw maps without importing MuJoCo.

    >>> from privnav.sim.scene import make_scene
    >>> round(map_geometry(make_scene("empty")).track_length_m, 1)
    18.5
    """
    track = track or Track(scene.track)
    half = track.half_width_m
    hx, hy = scene.room_x_m / 2, scene.room_y_m / 2
    obstacles = {o.name: o.footprint() for o in place_obstacles(scene, track)}
    if scene.person:
        px, py = person_pose(scene, track)
        angle = np.linspace(0, 2 * math.pi, 16, endpoint=False)
        obstacles["person"] = np.stack([px + 0.17 * np.cos(angle), py + 0.17 * np.sin(angle)], 1)
    for i, path in enumerate(walker_paths(scene, track)):  # where each walker starts
        wx, wy = path.position(track, 0.0)
        angle = np.linspace(0, 2 * math.pi, 16, endpoint=False)
        obstacles[f"walker_{i}"] = np.stack(
            [wx + 0.17 * np.cos(angle), wy + 0.17 * np.sin(angle)], 1
        )
    return MapGeometry(
        centreline=track.points.copy(),
        left_edge=track.offset_curve(half),
        right_edge=track.offset_curve(-half),
        obstacles=obstacles,
        walls=np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy], [-hx, -hy]]),
        track_length_m=track.length_m,
        lane_width_m=scene.track.lane_width_m,
    )
