"""Semantic waypoints: the robot knows where it is on the loop, from hashes alone.

A room's waypoints (:mod:`~privnav.waypoints.places`), a private map of one lap's hashes
(:mod:`~privnav.waypoints.mapping`), matchers (:mod:`~privnav.waypoints.matchers`), online
recognition and its scores (:mod:`~privnav.waypoints.recognise`), query laps under other
conditions (:mod:`~privnav.waypoints.evaluate`) and figures.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from privnav.waypoints.mapping import DriveSpec, Lap, PlaceMap, drive_lap, load_map, save_map
    from privnav.waypoints.matchers import MATCHERS, NearestNeighbour, SequenceMatcher, make_matcher
    from privnav.waypoints.places import Waypoint, derive_waypoints, load_waypoints, loop_distance
    from privnav.waypoints.recognise import WaypointInfo, WaypointRecogniser, localise

_HOMES = {
    **dict.fromkeys(
        ("DriveSpec", "Lap", "PlaceMap", "drive_lap", "load_map", "save_map"), "mapping"
    ),
    **dict.fromkeys(
        ("MATCHERS", "NearestNeighbour", "SequenceMatcher", "make_matcher"), "matchers"
    ),
    **dict.fromkeys(("Waypoint", "derive_waypoints", "load_waypoints", "loop_distance"), "places"),
    **dict.fromkeys(("WaypointInfo", "WaypointRecogniser", "localise"), "recognise"),
}
"""Where each name lives: imported when first used, so that the map format and the matchers
load on a car without Gymnasium (:mod:`~privnav.waypoints.recognise` wraps a Gymnasium env)."""


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module 'privnav.waypoints' has no attribute {name!r}")
    return getattr(importlib.import_module(f"privnav.waypoints.{_HOMES[name]}"), name)


__all__ = [
    "MATCHERS",
    "DriveSpec",
    "Lap",
    "NearestNeighbour",
    "PlaceMap",
    "SequenceMatcher",
    "Waypoint",
    "WaypointInfo",
    "WaypointRecogniser",
    "derive_waypoints",
    "drive_lap",
    "load_map",
    "load_waypoints",
    "localise",
    "loop_distance",
    "make_matcher",
    "save_map",
]
