"""The furniture catalogue: what may stand in a room (names, shapes, sizes, colours).

A scene says how many pieces a room holds (:class:`~privnav.sim.scene.SceneConfig`);
:func:`privnav.sim.layout.place_obstacles` says where they stand.
"""

from __future__ import annotations

from typing import Literal

ObstacleKind = Literal["box", "cylinder"]

# (name, kind, half sizes [m], rgb): 1/1 scale furniture of a living room / small warehouse.
FURNITURE: tuple[tuple[str, ObstacleKind, tuple[float, ...], tuple[float, float, float]], ...] = (
    ("sofa", "box", (0.85, 0.4, 0.4), (0.25, 0.35, 0.6)),
    ("table", "box", (0.55, 0.35, 0.37), (0.55, 0.35, 0.2)),
    ("shelf", "box", (0.5, 0.18, 0.9), (0.8, 0.78, 0.72)),
    ("plant", "cylinder", (0.2, 0.5), (0.2, 0.55, 0.25)),
    ("armchair", "box", (0.4, 0.4, 0.42), (0.6, 0.2, 0.2)),
    ("bin", "cylinder", (0.15, 0.25), (0.15, 0.15, 0.15)),
    ("cabinet", "box", (0.4, 0.25, 0.5), (0.9, 0.9, 0.88)),
    ("crate", "box", (0.25, 0.25, 0.25), (0.7, 0.55, 0.3)),
    ("lamp", "cylinder", (0.12, 0.8), (0.95, 0.85, 0.5)),
    ("stool", "cylinder", (0.18, 0.23), (0.3, 0.3, 0.35)),
    ("desk", "box", (0.6, 0.3, 0.38), (0.4, 0.4, 0.45)),
    ("pouf", "cylinder", (0.25, 0.2), (0.75, 0.5, 0.6)),
)


__all__ = ["FURNITURE", "ObstacleKind"]
