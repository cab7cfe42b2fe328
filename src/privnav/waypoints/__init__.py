"""Semantic waypoints: the robot knows where it is on the loop, from hashes alone.

A room's waypoints (:mod:`~privnav.waypoints.places`), a private map of one lap's hashes
(:mod:`~privnav.waypoints.mapping`), matchers (:mod:`~privnav.waypoints.matchers`), online
recognition and its scores (:mod:`~privnav.waypoints.recognise`), query laps under other
conditions (:mod:`~privnav.waypoints.evaluate`) and figures.
"""

from privnav.waypoints.mapping import DriveSpec, Lap, PlaceMap, drive_lap, load_map, save_map
from privnav.waypoints.matchers import MATCHERS, NearestNeighbour, SequenceMatcher, make_matcher
from privnav.waypoints.places import Waypoint, derive_waypoints, load_waypoints, loop_distance
from privnav.waypoints.recognise import WaypointInfo, WaypointRecogniser, localise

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
