"""Taped road networks: the loop, a loop with a chord, a loop with a dock spur, a figure-of-eight.

A network is a directed graph of taped *edges* (open centrelines driven one way) meeting at
*junctions*. Every edge ends where its successors begin; an edge with two successors ends at a
decision (a Y- or T-junction), one with one successor at a merge or a crossing, one with none
at a dead end (the dock). Geometry only: numpy, no MuJoCo, no Gymnasium.

Built from a room's :class:`~privnav.sim.track.TrackConfig` (``network``): the loop is the
room's loop; the chord and the spur are Dubins-style paths (an arc of ``branch_radius_m``, a
straight, an arc) into the loop's interior, so the car can drive them; the figure-of-eight is
its own curve (a lemniscate of Gerono scaled to the loop's extent) whose two lobes cross once.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from privnav.sim.track import Projection, Track

NetworkName = Literal["loop", "chord", "dock", "eight"]
NETWORKS: tuple[str, ...] = ("loop", "chord", "dock", "eight")
EDGE_NAMES: tuple[str, ...] = ("loop", "dock", "loop-a", "loop-b", "chord", "lobe-1", "lobe-2")
"""Every edge name of every network (``TrackConfig.untaped_edges`` names some of them)."""
LOOP_EDGES: tuple[str, ...] = ("loop", "loop-a", "loop-b", "lobe-1", "lobe-2")
"""The edges that are the room's loop (or a figure-of-eight's lobes); the chord and the dock's
spur leave it."""

Command = Literal["follow", "left", "right", "straight"]
COMMANDS: tuple[str, ...] = ("follow", "left", "right", "straight")
"""High-level commands (Codevilla et al. 2018), in the order of the observation's index."""

UNTAPED_HEAD_M = 3.0
"""An untaped edge that is its own successor (the dock network's loop) loses its tape over this
much past its junction, not all of it (which would untape the approach too) [m]."""

STRAIGHT_DEG = 20.0
"""A branch turning less than this over its first :data:`TURN_PROBE_M` counts as straight on."""
TURN_PROBE_M = 1.0
"""How far into a branch its turn is measured [m]."""


class Edge:
    """One taped edge: an open centreline from its first junction to its next, driven one way.

    Args:
        name: the edge's name (unique in its network).
        points: ``(N, 2)`` centreline samples [m], in driving order, about ``spacing_m`` apart.
        successors: names of the edges the car may drive onto at this edge's end.
    """

    def __init__(self, name: str, points: NDArray[np.float64], successors: tuple[str, ...]):
        if len(points) < 2:
            raise ValueError(f"Edge {name!r}: needs at least 2 points; got {len(points)}")
        self.name = name
        self.successors = tuple(successors)
        self.points = np.asarray(points, np.float64)
        step = np.diff(self.points, axis=0)
        self._segment_length = np.linalg.norm(step, axis=1)
        if np.any(self._segment_length <= 0):
            raise ValueError(f"Edge {name!r}: repeated points")
        self._tangent = step / self._segment_length[:, None]
        self.s_m = np.concatenate([[0.0], np.cumsum(self._segment_length)])
        self.length_m = float(self.s_m[-1])
        headings = np.arctan2(self._tangent[:, 1], self._tangent[:, 0])
        self.headings = np.append(headings, headings[-1])

    def __repr__(self) -> str:
        return f"Edge({self.name!r}, {self.length_m:.2f} m, successors={self.successors})"

    def project(
        self, x: float, y: float, near_s_m: float | None = None, window_m: float = 1.5
    ) -> Projection:
        """Closest point of the centreline to ``(x, y)``; with ``near_s_m`` only within
        ``window_m`` of that arc length (where a figure-of-eight crosses itself, the lobe the car
        is on). Beyond either end, the cross-track error is measured from the end's tangent."""
        lo, hi = 0, len(self._tangent)
        if near_s_m is not None:
            lo = max(0, int(np.searchsorted(self.s_m, near_s_m - window_m)) - 1)
            hi = min(len(self._tangent), int(np.searchsorted(self.s_m, near_s_m + window_m)) + 1)
            lo = min(lo, len(self._tangent) - 1)
            hi = max(hi, lo + 1)
        start = self.points[lo:hi]
        rel = np.array([x, y]) - start
        along = np.clip(np.einsum("ij,ij->i", rel, self._tangent[lo:hi]), 0.0, None)
        along = np.minimum(along, self._segment_length[lo:hi])
        last = hi - 1 == len(self._tangent) - 1
        if last:  # the last segment extends past the end (the car overshooting into a junction)
            along[-1] = max(0.0, float(rel[-1] @ self._tangent[hi - 1]))
        if lo == 0:
            along[0] = min(float(rel[0] @ self._tangent[0]), self._segment_length[0])
        foot = start + along[:, None] * self._tangent[lo:hi]
        dist2 = np.sum((np.array([x, y]) - foot) ** 2, axis=1)
        k = int(np.argmin(dist2))
        j = lo + k
        tangent = self._tangent[j]
        r = np.array([x, y]) - self.points[j]
        cte = float(tangent[0] * r[1] - tangent[1] * r[0])
        return Projection(
            s_m=float(self.s_m[j] + along[k]), cte_m=cte, heading_rad=float(self.headings[j])
        )

    def pose_at(self, s_m: float, offset_m: float = 0.0) -> tuple[float, float, float]:
        """``(x, y, heading)`` at arc length ``s_m`` (clamped to the edge), ``offset_m`` left."""
        s = min(max(s_m, 0.0), self.length_m)
        j = min(int(np.searchsorted(self.s_m, s, side="right") - 1), len(self._tangent) - 1)
        tangent = self._tangent[j]
        point = self.points[j] + (s - self.s_m[j]) * tangent
        point = point + offset_m * np.array([-tangent[1], tangent[0]])
        return float(point[0]), float(point[1]), float(self.headings[j])

    def offset_curve(self, offset_m: float) -> NDArray[np.float64]:
        """The centreline shifted ``offset_m`` to the left, ``(N, 2)`` [m]."""
        tangent = np.vstack([self._tangent, self._tangent[-1:]])
        return self.points + offset_m * np.stack([-tangent[:, 1], tangent[:, 0]], 1)

    def turn_deg(self, probe_m: float = TURN_PROBE_M) -> float:
        """Heading change over the first ``probe_m`` [deg]: positive turns left."""
        j = int(np.searchsorted(self.s_m, min(probe_m, self.length_m)))
        j = min(j, len(self.headings) - 1)
        return math.degrees(math.remainder(self.headings[j] - self.headings[0], 2 * math.pi))


@dataclasses.dataclass(frozen=True)
class Junction:
    """Where an edge ends: the edges that may follow, each with the command that takes it."""

    incoming: str
    """The edge that ends here."""
    commands: dict[str, str]
    """Successor edge name → the command that chooses it (``follow`` where there is one way)."""
    split_m: float
    """How far into the successors they lie a lane apart (the branch taken is known from there)."""

    @property
    def is_decision(self) -> bool:
        return len(self.commands) > 1

    @property
    def is_merge(self) -> bool:
        """One way on, onto another edge (the chord's and the loop's joins, a figure-of-eight's
        crossing); not a loop's end onto its own start."""
        return not self.is_decision and any(name != self.incoming for name in self.commands)

    @property
    def off_loop(self) -> str | None:
        """The way on that leaves the loop (the chord, the dock's spur) at a decision junction
        between it and the loop's own continuation; None elsewhere."""
        off = [name for name in self.commands if name not in LOOP_EDGES]
        return off[0] if self.is_decision and len(off) == 1 else None


class RoadNetwork:
    """The taped edges of a room and their junctions.

    >>> from privnav.sim.track import TrackConfig
    >>> net = RoadNetwork.from_track(Track(TrackConfig(network="chord")))
    >>> sorted(net.edges), net.junctions["loop-a"].commands["chord"]
    (['chord', 'loop-a', 'loop-b'], 'left')
    """

    def __init__(self, name: str, edges: list[Edge], lane_width_m: float) -> None:
        self.name = name
        self.edges = {edge.name: edge for edge in edges}
        self.lane_width_m = lane_width_m
        for edge in edges:
            for successor in edge.successors:
                if successor not in self.edges:
                    raise ValueError(
                        f"RoadNetwork: edge {edge.name!r} leads to unknown {successor!r}"
                    )
        self.junctions = {edge.name: self._junction(edge) for edge in edges if edge.successors}

    @property
    def half_width_m(self) -> float:
        return 0.5 * self.lane_width_m

    @property
    def dead_ends(self) -> list[str]:
        """Edges that end without a successor (the dock)."""
        return [name for name, edge in self.edges.items() if not edge.successors]

    def _junction(self, edge: Edge) -> Junction:
        successors = [self.edges[name] for name in edge.successors]
        end, heading = edge.points[-1], edge.headings[-1]
        crossing = any(  # another edge ends here too, across this one (not merging into it)
            other is not edge
            and np.linalg.norm(other.points[-1] - end) < 0.05
            and abs(math.remainder(other.headings[-1] - heading, 2 * math.pi)) > math.radians(30)
            for other in self.edges.values()
        )
        if len(successors) == 1:
            commands = {successors[0].name: "straight" if crossing else "follow"}
            return Junction(edge.name, commands, 0.0)
        if len(successors) != 2:
            raise ValueError(
                f"RoadNetwork: junctions have 1 or 2 ways on; {edge.name!r} has {len(successors)}"
            )
        a, b = sorted(successors, key=lambda e: -e.turn_deg())  # a turns further left
        turns = {e.name: e.turn_deg() for e in successors}
        commands = {a.name: "left", b.name: "right"}
        if abs(turns[b.name]) < STRAIGHT_DEG <= turns[a.name] - turns[b.name]:
            commands[b.name] = "straight"
        elif abs(turns[a.name]) < STRAIGHT_DEG <= turns[a.name] - turns[b.name]:
            commands[a.name] = "straight"
        return Junction(edge.name, commands, _split_distance(a, b, self.lane_width_m))

    def all_points(self) -> NDArray[np.float64]:
        """Every centreline sample of every edge, ``(N, 2)`` [m]."""
        return np.vstack([edge.points for edge in self.edges.values()])

    def tape_curves(
        self, untaped: tuple[str, ...] = ()
    ) -> tuple[list[NDArray[np.float64]], list[NDArray[np.float64]]]:
        """Where tape goes: the lane-edge lines and the centre lines of every edge, each
        ``(N, 2)``, cut where they enter another edge's lane (the mouth of a junction and a
        crossing stay open, as when a road network is taped on a floor).

        ``untaped`` (an ablation, ``TrackConfig.untaped_edges``): edges left without tape, and
        not cutting the others' (their curves are left out of both lists); a name of another
        network's edge is ignored (an env's scene applies to each of its split's rooms), a name
        of no network's refused. An edge that leads back onto itself (the dock network's loop)
        is the way on from its own junction and the way into it: only its first
        :data:`UNTAPED_HEAD_M` (at most a third of it) lose their tape, the stretch seen past
        the junction, and the approach keeps its own."""
        unknown = sorted(set(untaped) - set(EDGE_NAMES))
        if unknown:
            raise ValueError(
                f"tape_curves: untaped edges {unknown} are no network's edges; edges: "
                f"{', '.join(EDGE_NAMES)}"
            )
        edges: list[NDArray[np.float64]] = []
        centres: list[NDArray[np.float64]] = []
        inside_m = self.half_width_m - 0.02
        taped: dict[str, NDArray[np.bool_]] = {}  # edge -> which of its points are taped
        for edge in self.edges.values():
            if edge.name not in untaped:
                taped[edge.name] = np.ones(len(edge.points), bool)
            elif edge.name in edge.successors:  # its own way on: untape only past the junction
                taped[edge.name] = edge.s_m > min(UNTAPED_HEAD_M, edge.length_m / 3)
        for name, on in taped.items():
            edge = self.edges[name]
            others = [self.edges[o].points[m][::3] for o, m in taped.items() if o != name]
            for offset in (-self.half_width_m, self.half_width_m, 0.0):
                curve = edge.offset_curve(offset)
                keep = on.copy()
                for other in others:
                    near = np.min(
                        np.linalg.norm(curve[:, None, :] - other[None, :, :], axis=2), axis=1
                    )
                    keep &= near >= (inside_m if offset else self.half_width_m + 0.02)
                (centres if offset == 0.0 else edges).append(curve[keep])
        return edges, centres

    def shortest_path(self, from_edge: str, to_edge: str) -> list[str]:
        """The fewest-metres sequence of edges from the end of ``from_edge`` to ``to_edge``
        (both included); ``[from_edge]`` when they are the same edge."""
        import networkx as nx

        for name in (from_edge, to_edge):
            if name not in self.edges:
                raise ValueError(
                    f"shortest_path: unknown edge {name!r}; edges: {sorted(self.edges)}"
                )
        if from_edge == to_edge:
            return [from_edge]
        graph = nx.DiGraph()
        for edge in self.edges.values():
            for successor in edge.successors:
                graph.add_edge(edge.name, successor, weight=self.edges[successor].length_m)
        try:
            return list(nx.shortest_path(graph, from_edge, to_edge, weight="weight"))
        except (nx.NetworkXNoPath, nx.NodeNotFound):
            raise ValueError(f"shortest_path: no way from {from_edge!r} to {to_edge!r}") from None

    @classmethod
    def from_track(cls, track: Track) -> RoadNetwork:
        """The network ``track.config.network`` names, built on the room's loop ``track``."""
        config = track.config
        name = config.network
        width = config.lane_width_m
        if name == "loop":
            return cls(name, [Edge("loop", _closed(track.points), ("loop",))], width)
        if name == "eight":
            return cls(name, _eight_edges(track), width)
        side = -1.0 if config.clockwise else 1.0  # the loop's interior lies on this side
        length = track.length_m
        s_a = (config.junction_fraction % 1.0) * length
        if name == "dock":
            spur = _spur(track, s_a, side, config.branch_radius_m, config.spur_length_m)
            loop = _loop_between(track, s_a, s_a + length)
            return cls(name, [Edge("loop", loop, ("loop", "dock")), Edge("dock", spur, ())], width)
        s_b = s_a + config.chord_fraction * length
        chord = _dubins_chord(track, s_a, s_b, side, config.branch_radius_m)
        return cls(
            name,
            [
                Edge("loop-a", _loop_between(track, s_b - length, s_a), ("loop-b", "chord")),
                Edge("loop-b", _loop_between(track, s_a, s_b), ("loop-a",)),
                Edge("chord", chord, ("loop-a",)),
            ],
            width,
        )

    def check(self, room_x_m: float, room_y_m: float, wall_margin_m: float) -> str | None:
        """Why this network does not fit its room (None: it does): walls too near, or an edge
        passing within a lane of another away from their junctions."""
        points = self.all_points()
        if (
            np.max(np.abs(points[:, 0])) > room_x_m / 2 - wall_margin_m
            or np.max(np.abs(points[:, 1])) > room_y_m / 2 - wall_margin_m
        ):
            return "an edge runs too near a wall"
        ends = [e.points[[0, -1]] for e in self.edges.values()]
        junction_points = np.vstack(ends)
        for edge in self.edges.values():
            for other in self.edges.values():
                if other is edge:
                    continue
                far = np.min(
                    np.linalg.norm(edge.points[:, None] - junction_points[None], axis=2), axis=1
                )
                probe = edge.points[far > 2.0 * self.lane_width_m + 1.0][::5]
                if not len(probe):
                    continue
                gap = np.min(np.linalg.norm(probe[:, None] - other.points[None, ::5], axis=2))
                crossing = self.name == "eight"
                if gap < self.lane_width_m + 0.3 and not crossing:
                    return f"edge {edge.name!r} passes within {gap:.2f} m of {other.name!r}"
        # a short spur can run inside the loop's lane from its junction to its end, all within
        # the probe's margin: no tape of its own is left (validation room 1000008's dock)
        edge_tapes, centre_tapes = self.tape_curves()
        for name, left, right, centre in zip(
            self.edges, edge_tapes[0::2], edge_tapes[1::2], centre_tapes, strict=True
        ):
            if min(len(left), len(right), len(centre)) < 2:
                return f"edge {name!r} lies inside another edge's lane (no tape of its own)"
        return None


def network_of(track: Track) -> RoadNetwork:
    """The taped road network of a room's ``track`` (its ``config.network``), built once per
    track and kept on it."""
    cached: RoadNetwork | None = getattr(track, "_road_network", None)
    if cached is None:
        cached = RoadNetwork.from_track(track)
        track._road_network = cached  # type: ignore[attr-defined]
    return cached


def _closed(points: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.vstack([points, points[:1]])


def _loop_between(track: Track, s_from_m: float, s_to_m: float) -> NDArray[np.float64]:
    n = max(2, round((s_to_m - s_from_m) / track.config.spacing_m) + 1)
    return np.array([track.pose_at(s)[:2] for s in np.linspace(s_from_m, s_to_m, n)])


def _arc(
    x: float, y: float, heading: float, turn: float, radius: float, spacing: float
) -> NDArray[np.float64]:
    """Points of an arc from ``(x, y, heading)`` turning ``turn`` rad (positive: left)."""
    side = math.copysign(1.0, turn)
    cx, cy = x - side * radius * math.sin(heading), y + side * radius * math.cos(heading)
    n = max(2, math.ceil(abs(turn) * radius / spacing) + 1)
    angles = heading - side * math.pi / 2 + np.linspace(0.0, turn, n)
    return np.stack([cx + radius * np.cos(angles), cy + radius * np.sin(angles)], 1)


def _line(a: NDArray[np.float64], b: NDArray[np.float64], spacing: float) -> NDArray[np.float64]:
    n = max(2, math.ceil(float(np.linalg.norm(b - a)) / spacing) + 1)
    return a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)


def _join(*parts: NDArray[np.float64]) -> NDArray[np.float64]:
    out = [parts[0]]
    for part in parts[1:]:
        out.append(part[1:] if np.allclose(part[0], out[-1][-1], atol=1e-6) else part)
    points = np.vstack(out)
    keep = np.concatenate([[True], np.linalg.norm(np.diff(points, axis=0), axis=1) > 1e-6])
    return points[keep]


def _dubins_chord(
    track: Track, s_a: float, s_b: float, side: float, radius: float
) -> NDArray[np.float64]:
    """Arc - straight - arc from the loop at ``s_a`` to the loop at ``s_b``, both arcs turning
    toward the interior (``side``: +1 left), leaving and joining with the loop's heading."""
    spacing = track.config.spacing_m
    xa, ya, ha = track.pose_at(s_a)
    xb, yb, hb = track.pose_at(s_b)
    ca = np.array([xa - side * radius * math.sin(ha), ya + side * radius * math.cos(ha)])
    cb = np.array([xb - side * radius * math.sin(hb), yb + side * radius * math.cos(hb)])
    direction = math.atan2(cb[1] - ca[1], cb[0] - ca[0])  # outer tangent: parallel to centres
    turn_a = math.remainder(direction - ha, 2 * math.pi)
    turn_b = math.remainder(hb - direction, 2 * math.pi)
    if side * turn_a < 0:
        turn_a += side * 2 * math.pi
    if side * turn_b < 0:
        turn_b += side * 2 * math.pi
    first = _arc(xa, ya, ha, turn_a, radius, spacing)
    last_start = cb + side * radius * np.array([math.sin(direction), -math.cos(direction)])
    last = _arc(float(last_start[0]), float(last_start[1]), direction, turn_b, radius, spacing)
    return _join(first, _line(first[-1], last[0], spacing), last)


def _spur(
    track: Track, s_t: float, side: float, radius: float, length_m: float
) -> NDArray[np.float64]:
    """A quarter arc off the loop at ``s_t`` toward the interior, then straight to a dead end."""
    spacing = track.config.spacing_m
    x, y, heading = track.pose_at(s_t)
    arc = _arc(x, y, heading, side * math.pi / 2, radius, spacing)
    end_heading = heading + side * math.pi / 2
    end = arc[-1] + length_m * np.array([math.cos(end_heading), math.sin(end_heading)])
    return _join(arc, _line(arc[-1], end, spacing))


def _eight_edges(track: Track) -> list[Edge]:
    """The two lobes of the figure-of-eight ``track`` (a self-crossing closed curve), split
    where it crosses itself."""
    points = track.points
    near = np.linalg.norm(points, axis=1)  # the lemniscate crosses at the room's centre
    n = len(points)
    first = int(np.argmin(near[: n // 2] if n else near))
    second = n // 2 + int(np.argmin(near[n // 2 :]))
    crossing = 0.5 * (points[first] + points[second])
    lobe_1 = np.vstack([crossing, points[first + 1 : second], crossing])
    lobe_2 = np.vstack([crossing, points[second + 1 :], points[:first], crossing])
    return [Edge("lobe-1", _join(lobe_1), ("lobe-2",)), Edge("lobe-2", _join(lobe_2), ("lobe-1",))]


def _split_distance(a: Edge, b: Edge, lane_width_m: float) -> float:
    """Arc length along ``a`` where it first lies a lane width from ``b``."""
    for s in np.arange(0.0, a.length_m, 0.05):
        x, y, _ = a.pose_at(float(s))
        if abs(b.project(x, y, near_s_m=float(s), window_m=1.0).cte_m) >= lane_width_m:
            return float(s)
    return a.length_m


__all__ = [
    "COMMANDS",
    "EDGE_NAMES",
    "NETWORKS",
    "Command",
    "Edge",
    "Junction",
    "NetworkName",
    "RoadNetwork",
    "network_of",
]


ANNOUNCE_M = 1.5
"""A junction's command is given from this far before it [m] (``follow`` before that)."""
HOLD_M = 1.0
"""...and held this far past it on the new edge at least (and until the branches are a lane apart)."""


class EdgeTracker:
    """Which edge the car is on and how far along it, followed from pose to pose.

    The projection looks only near the last arc length (a figure-of-eight's other lobe crosses
    this one), and past an edge's end onto its successors: at a decision junction both are
    candidates, the nearer one is the edge the car is on, and the choice is final once the
    branches lie a lane apart (:attr:`Junction.split_m`).

    >>> from privnav.sim.track import TrackConfig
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


__all__ += ["ANNOUNCE_M", "HOLD_M", "EdgeTracker", "RouteExpert"]
