"""Following a car along a road network: which edge it is on (:class:`EdgeTracker`), and the
privileged route expert that drives a planned route through the junctions (:class:`RouteExpert`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from privnav.sim.network import RoadNetwork
from privnav.sim.track import Projection


class EdgeTracker:
    """Which edge the car is on and how far along it, followed from pose to pose.

    The projection looks only near the last arc length (a figure-of-eight's other lobe crosses
    this one), and past an edge's end onto its successors: at a decision junction both are
    candidates, the nearer one is the edge the car is on, and the choice is final once the
    branches lie a lane apart (:attr:`Junction.split_m`).

    >>> from privnav.sim.network import network_of
    >>> from privnav.sim.track import Track, TrackConfig
    >>> net = network_of(Track(TrackConfig(network="dock")))
    >>> tracker = EdgeTracker(net, "loop", net.edges["loop"].length_m - 0.2)
    >>> for s in np.arange(0.0, 1.55, 0.05):  # the car drives onto the spur
    ...     _ = tracker.update(*net.edges["dock"].pose_at(s)[:2])
    >>> tracker.edge, round(tracker.s_m, 2), tracker.committed
    ('dock', 1.5, True)
    """

    def __init__(self, network: RoadNetwork, edge: str, s_m: float) -> None:
        if edge not in network.edges:
            raise ValueError(f"EdgeTracker: unknown edge {edge!r}; edges: {sorted(network.edges)}")
        self.network = network
        self.edge = edge
        self.s_m = float(s_m)
        self.previous_edge: str | None = None
        """The edge before this one (set at every junction)."""
        self.candidates: dict[str, float] = {}
        """While the branch taken is not yet known: each candidate edge → arc length on it."""
        self.at_dead_end = False
        self.junctions_passed = 0
        """How many edge ends the car has driven past."""

    @property
    def committed(self) -> bool:
        return not self.candidates

    def update(self, x: float, y: float) -> tuple[Projection, float]:
        """Follow the car to ``(x, y)``: its projection on the edge it is on, and the metres it
        travelled along the network since the last update."""
        net = self.network
        if self.candidates:
            projections = {
                name: net.edges[name].project(x, y, near_s_m=s, window_m=0.6)
                for name, s in self.candidates.items()
            }
            travelled = projections[self.edge].s_m - self.candidates[self.edge]
            self.candidates = {name: p.s_m for name, p in projections.items()}
            self.edge = min(projections, key=lambda name: abs(projections[name].cte_m))
            projection = projections[self.edge]
            self.s_m = projection.s_m
            split = net.junctions[self.previous_edge].split_m if self.previous_edge else 0.0
            if self.s_m >= split:
                self.candidates = {}
            return projection, travelled
        edge = net.edges[self.edge]
        projection = edge.project(x, y, near_s_m=self.s_m, window_m=0.6)
        travelled = projection.s_m - self.s_m
        self.s_m = projection.s_m
        if projection.s_m < edge.length_m:
            return projection, travelled
        if not edge.successors:
            self.at_dead_end = True
            return projection, travelled
        overshoot = projection.s_m - edge.length_m
        self.junctions_passed += 1
        self.previous_edge = self.edge
        self.candidates = {name: overshoot for name in edge.successors}
        self.edge = edge.successors[0]
        self.s_m = overshoot
        if len(edge.successors) == 1:
            self.candidates = {}
            return net.edges[self.edge].project(x, y, near_s_m=overshoot, window_m=0.6), travelled
        projection, _ = self.update(x, y)
        return projection, travelled


class RouteExpert:
    """The privileged driver of a road network: pure pursuit along the edge the car is on and
    on into the successor ``plan`` names for it (ground truth only, never the camera).

    Args:
        network: the taped network.
        wheelbase_m, max_steer_deg: the car's geometry.
        lookahead_m: distance to the target point [m].
        throttle: constant throttle in [0, 1].
        offset_m: drive this far left of the centreline (negative: right) [m].
    """

    def __init__(
        self,
        network: RoadNetwork,
        wheelbase_m: float,
        max_steer_deg: float,
        lookahead_m: float = 0.35,
        throttle: float = 0.6,
        offset_m: float = 0.0,
    ) -> None:
        self.network = network
        self.wheelbase_m = wheelbase_m
        self.max_steer_rad = math.radians(max_steer_deg)
        self.lookahead_m = lookahead_m
        self.throttle = throttle
        self.offset_m = offset_m

    def act(
        self, pos: tuple[float, float], yaw_rad: float, edge: str, s_m: float, next_edge: str | None
    ) -> NDArray[np.float32]:
        """Action ``[steering, throttle]`` (+1 steers right) toward the point ``lookahead_m``
        ahead of the rear axle along ``edge`` and then ``next_edge`` (``offset_m`` beside it)."""
        half = 0.5 * self.wheelbase_m
        rear_x, rear_y = pos[0] - half * math.cos(yaw_rad), pos[1] - half * math.sin(yaw_rad)
        current = self.network.edges[edge]
        s = current.project(rear_x, rear_y, near_s_m=s_m, window_m=0.6).s_m + self.lookahead_m
        if s > current.length_m and next_edge is not None:
            tx, ty, _ = self.network.edges[next_edge].pose_at(s - current.length_m, self.offset_m)
        else:
            tx, ty, _ = current.pose_at(s, self.offset_m)
            if s > current.length_m:  # a dead end: aim straight on
                tx, ty = (
                    tx + (s - current.length_m) * math.cos(current.headings[-1]),
                    ty + (s - current.length_m) * math.sin(current.headings[-1]),
                )
        alpha = math.atan2(ty - rear_y, tx - rear_x) - yaw_rad
        distance = math.hypot(tx - rear_x, ty - rear_y)
        delta = math.atan2(2.0 * self.wheelbase_m * math.sin(alpha), distance)
        steering = float(np.clip(-delta / self.max_steer_rad, -1.0, 1.0))
        return np.array([steering, self.throttle], dtype=np.float32)


__all__ = ["EdgeTracker", "RouteExpert"]
