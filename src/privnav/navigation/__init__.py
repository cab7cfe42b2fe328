"""Navigation from hashes: a topological map of a road network, localisation, a planner, and the
commands it gives a command-conditioned policy on the way to a named place.

Savinov et al.'s semi-parametric topological memory (ICLR 2018) on privnav's taped networks,
split by the data's flow:

* :mod:`~privnav.navigation.map`: :class:`NetworkMap`, per frame the camera's **hash** (never a
  frame), the edge and the metres along it and the mapping expert's steering; the graph and the
  named places; its file (:data:`MAP_FORMAT`). A map refuses another room
  (:meth:`NetworkMap.check_room`).
* :mod:`~privnav.navigation.mapping`: :func:`build_network_map`, the privileged expert's drive
  of every edge (with side passes and each decision's branch approaches), in the simulator.
* :mod:`~privnav.navigation.navigator`: :class:`Navigator`, a discrete Bayes filter over the
  map's frames (cosine similarity of standardised hashes), the shortest way to the goal over
  the graph (networkx), the command of the next junction from ``announce_m`` before it, and
  the map's steering under its belief. numpy and networkx only: it runs on a car.
* :mod:`~privnav.navigation.drivers`: policies driving as one (ensemble, mirror, gain) and
  :class:`DriveOptions`, how a drive goes.
* :mod:`~privnav.navigation.drive`: :func:`navigate` and :func:`drive_to`, a route driven in
  the simulator with the navigator's commands until it announces arrival.
* :mod:`~privnav.navigation.figures`: :func:`draw_route`.
"""

from __future__ import annotations

from privnav.navigation.drive import drive_to, navigate
from privnav.navigation.drivers import (
    DriveOptions,
    command_expert,
    driver_policy,
    ensemble_predict,
    mirror_averaged,
    with_steer_gain,
    with_throttle_scale,
)
from privnav.navigation.figures import draw_route
from privnav.navigation.map import (
    GOAL_M,
    MAP_FORMAT,
    NetworkMap,
    Place,
    load_network_map,
    save_network_map,
)
from privnav.navigation.mapping import (
    NEAR_M,
    SETTLE_M,
    TAIL_M,
    build_network_map,
    make_network_env,
    named_places,
    reset_options,
)
from privnav.navigation.navigator import (
    ARRIVE_CONFIDENCE,
    ARRIVE_FRAMES,
    ARRIVE_PAST_M,
    FLOOR,
    SHARPNESS,
    WRAP_M,
    Decision,
    Navigator,
)

__all__ = [
    "ARRIVE_CONFIDENCE",
    "ARRIVE_FRAMES",
    "ARRIVE_PAST_M",
    "FLOOR",
    "GOAL_M",
    "MAP_FORMAT",
    "NEAR_M",
    "SETTLE_M",
    "SHARPNESS",
    "TAIL_M",
    "WRAP_M",
    "Decision",
    "DriveOptions",
    "Navigator",
    "NetworkMap",
    "Place",
    "build_network_map",
    "command_expert",
    "draw_route",
    "drive_to",
    "driver_policy",
    "ensemble_predict",
    "load_network_map",
    "make_network_env",
    "mirror_averaged",
    "named_places",
    "navigate",
    "reset_options",
    "save_network_map",
    "with_steer_gain",
    "with_throttle_scale",
]
