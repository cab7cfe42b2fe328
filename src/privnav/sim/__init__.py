"""The simulated world (MuJoCo only, no Gymnasium): room, track, car, camera.

Import order matters for headless rendering: ``MUJOCO_GL`` defaults to ``egl`` before MuJoCo is
imported (set it yourself to override).
"""

from __future__ import annotations

from privnav.sim.car import BicycleModel, CarConfig, CarState
from privnav.sim.expert import PurePursuitDriver
from privnav.sim.scene import PRESETS, CameraConfig, Obstacle, SceneConfig, make_scene
from privnav.sim.track import Projection, Track, TrackConfig
from privnav.sim.world import MapGeometry, RoomSim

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
]
