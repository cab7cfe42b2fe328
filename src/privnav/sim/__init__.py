"""The simulated world (MuJoCo only, no Gymnasium): room, track, car, camera.

Everything here but :class:`RoomSim` is plain numpy: configs, track geometry, the car model, the
furniture layout and the room's map (:func:`map_geometry`). ``RoomSim`` (the compiled MuJoCo room
and its renderer) is imported on first use, so that plots and config loading never load MuJoCo.
Import order matters for headless rendering: ``MUJOCO_GL`` defaults to ``egl`` before MuJoCo is
imported (set it yourself to override).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from privnav.sim.car import BicycleModel, CarConfig, CarState, slip_angle
from privnav.sim.expert import PurePursuitDriver
from privnav.sim.geometry import MapGeometry, map_geometry
from privnav.sim.layout import Obstacle
from privnav.sim.scene import PRESETS, CameraConfig, SceneConfig, make_scene
from privnav.sim.track import Projection, Track, TrackConfig

if TYPE_CHECKING:
    from privnav.sim.world import RoomSim

__all__ = [
    "PRESETS",
    "BicycleModel",
    "CameraConfig",
    "CarConfig",
    "CarState",
    "MapGeometry",
    "Obstacle",
    "Projection",
    "PurePursuitDriver",
    "RoomSim",
    "SceneConfig",
    "Track",
    "TrackConfig",
    "make_scene",
    "map_geometry",
    "slip_angle",
]


def __getattr__(name: str) -> Any:
    if name == "RoomSim":  # MuJoCo loads here, not at import of privnav.sim
        from privnav.sim.world import RoomSim

        return RoomSim
    raise AttributeError(f"module 'privnav.sim' has no attribute {name!r}")
