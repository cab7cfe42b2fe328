"""The map of a road network: hashes a frame, the graph, the named places, and its file
(:data:`MAP_FORMAT`). numpy only."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

MAP_FORMAT = "privnav-network-map-1"
GOAL_M = 0.5
"""A route succeeds when the car stops within this of the goal [m]."""


@dataclasses.dataclass(frozen=True)
class Place:
    name: str
    edge: str
    s_m: float


@dataclasses.dataclass(frozen=True)
class NetworkMap:
    """A road network remembered as hashes: one expert drive of every edge."""

    hash: str
    hashes: NDArray[np.uint8]
    edge_index: NDArray[np.int64]
    """Index into ``edges`` of each map frame."""
    s_m: NDArray[np.float64]
    """Metres along its edge of each map frame."""
    edges: dict[str, dict[str, Any]]
    """Edge name → ``length_m``, ``successors``, ``commands`` (successor → command)."""
    places: tuple[Place, ...]
    room: Mapping[str, Any]
    """The env fields (and room id) of the room it was made in."""
    network: str = ""
    """The kind of network (chord, dock, eight)."""
    steering: NDArray[np.float32] | None = None
    """The mapping expert's steering at each map frame (a number a frame, no pixel: the
    topological memory's stored action); ``None`` in maps made before it was kept."""
    branch_steering: NDArray[np.float32] | None = None
    """``(frames, len(COMMANDS))``: the expert's steering at each map frame toward the branch
    each command names at a decision: over the last :data:`TAIL_M` of the edge before it, and
    over the first :data:`~privnav.sim.network.HOLD_M` of each branch (the commanded branch's
    steering at the same metres, wherever on the branches the car is believed to be); elsewhere,
    and for a command that names no branch there, ``steering``. ``None`` in maps made without
    it, whose prior steers toward the mapping drive's branch (the edge's first)."""
    side_m: tuple[float, ...] = ()
    """Lateral offsets of the map's side passes [m, left of the centreline; negative right]."""
    side_hashes: NDArray[np.uint8] | None = None
    """``(len(side_m), frames, *hash)``: the camera's hash at each map frame's metres along its
    edge on a drive ``side_m[i]`` beside the centreline (:func:`build_network_map`'s
    ``side_m``); the navigator matches a hash against each place's mean over its passes, a
    template blurred across the lane. ``None``: the centreline only."""

    @property
    def edge_names(self) -> list[str]:
        return list(self.edges)

    @property
    def frame_m(self) -> float:
        """The median distance between consecutive map frames along an edge [m]: how far the
        mapping drive moved in one frame."""
        steps = np.diff(self.s_m)[np.diff(self.edge_index) == 0]
        return float(np.median(steps[steps > 0]))

    def place(self, name: str) -> Place:
        for place in self.places:
            if place.name == name:
                return place
        raise ValueError(
            f"no place {name!r} on this map; places: {', '.join(p.name for p in self.places)}"
        )

    def check_room(self, room: Mapping[str, Any]) -> None:
        """Refuse a room other than the map's (a map of another room localises nothing): the
        preset, the scene and the room id must be the map's (task settings such as the time
        limit may differ)."""
        if _where(room) != _where(self.room):
            raise ValueError(
                f"this map was made in another room ({_describe(self.room)}); the car is in "
                f"{_describe(room)}: make a map of this room first (privnav navmap)"
            )

    def path(self, from_edge: str, to_edge: str) -> list[str]:
        """The fewest-metres edges from the end of ``from_edge`` onto ``to_edge`` (both
        included; ``from_edge`` again at the end when the goal lies behind the car on it)."""
        import networkx as nx

        graph = nx.DiGraph()
        for name, edge in self.edges.items():
            for successor in edge["successors"]:
                graph.add_edge(name, successor, weight=self.edges[successor]["length_m"])
        best: list[str] | None = None
        best_m = math.inf
        for successor in self.edges[from_edge]["successors"]:
            try:
                tail = nx.shortest_path(graph, successor, to_edge, weight="weight")
            except nx.NetworkXNoPath:
                continue
            metres = sum(self.edges[e]["length_m"] for e in tail)
            if metres < best_m:
                best, best_m = [from_edge, *tail], metres
        if best is None:
            raise ValueError(f"no way from {from_edge!r} to {to_edge!r} on this map")
        return best


ROOM_KEYS = ("preset", "scene", "room")
"""The fields of a room description that say which room it is."""


def _where(room: Mapping[str, Any]) -> dict[str, Any]:
    return {key: room.get(key) for key in ROOM_KEYS}


def _describe(room: Mapping[str, Any]) -> str:
    if "room" in room:
        return f"room {room['room']}"
    track = (room.get("scene") or {}).get("track", {})
    return f"preset {room.get('preset', 'default')!r}, network {track.get('network', 'loop')!r}"


def save_network_map(network_map: NetworkMap, path: str | Path) -> Path:
    """Write ``path`` (``.npz`` with a JSON header); never overwrites."""
    from privnav.waypoints.mapfile import write_map_file

    header = {
        "format": MAP_FORMAT,
        "hash": network_map.hash,
        "edges": network_map.edges,
        "places": [dataclasses.asdict(p) for p in network_map.places],
        "room": dict(network_map.room),
        "network": network_map.network,
        "side_m": list(network_map.side_m),
    }
    steering = {
        name: array
        for name, array in (
            ("steering", network_map.steering),
            ("branch_steering", network_map.branch_steering),
            ("side_hashes", network_map.side_hashes),
        )
        if array is not None
    }
    return write_map_file(
        path,
        header,
        hashes=network_map.hashes,
        edge_index=network_map.edge_index,
        s_m=network_map.s_m,
        **steering,
    )


def load_network_map(path: str | Path) -> NetworkMap:
    """Read a map written by :func:`save_network_map`."""
    from privnav.waypoints.mapfile import read_map_file

    header, arrays = read_map_file(path, MAP_FORMAT)
    return NetworkMap(
        hash=header["hash"],
        hashes=arrays["hashes"],
        edge_index=arrays["edge_index"],
        s_m=arrays["s_m"],
        edges=header["edges"],
        places=tuple(Place(**p) for p in header["places"]),
        room=header["room"],
        network=header.get("network", ""),
        steering=arrays.get("steering"),
        branch_steering=arrays.get("branch_steering"),
        side_m=tuple(header.get("side_m", ())),
        side_hashes=arrays.get("side_hashes"),
    )
