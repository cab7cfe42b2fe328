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

from privnav.sim.curves import closed, dubins_chord, join, loop_between, nearest_distances, spur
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
ANNOUNCE_M = 1.5
"""A junction's command is given from this far before it [m] (``follow`` before that)."""
HOLD_M = 1.0
"""...and held this far past it on the new edge at least (and until the branches are a lane apart)."""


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
                    near = nearest_distances(curve, other)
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
            return cls(name, [Edge("loop", closed(track.points), ("loop",))], width)
        if name == "eight":
            return cls(name, _eight_edges(track), width)
        side = -1.0 if config.clockwise else 1.0  # the loop's interior lies on this side
        length = track.length_m
        s_a = (config.junction_fraction % 1.0) * length
        if name == "dock":
            dock = spur(track, s_a, side, config.branch_radius_m, config.spur_length_m)
            loop = loop_between(track, s_a, s_a + length)
            return cls(name, [Edge("loop", loop, ("loop", "dock")), Edge("dock", dock, ())], width)
        s_b = s_a + config.chord_fraction * length
        chord = dubins_chord(track, s_a, s_b, side, config.branch_radius_m)
        return cls(
            name,
            [
                Edge("loop-a", loop_between(track, s_b - length, s_a), ("loop-b", "chord")),
                Edge("loop-b", loop_between(track, s_a, s_b), ("loop-a",)),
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
                far = nearest_distances(edge.points, junction_points)
                probe = edge.points[far > 2.0 * self.lane_width_m + 1.0][::5]
                if not len(probe):
                    continue
                gap = np.min(nearest_distances(probe, other.points[::5]))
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
    return [Edge("lobe-1", join(lobe_1), ("lobe-2",)), Edge("lobe-2", join(lobe_2), ("lobe-1",))]


def _split_distance(a: Edge, b: Edge, lane_width_m: float) -> float:
    """Arc length along ``a`` where it first lies a lane width from ``b``."""
    for s in np.arange(0.0, a.length_m, 0.05):
        x, y, _ = a.pose_at(float(s))
        if abs(b.project(x, y, near_s_m=float(s), window_m=1.0).cte_m) >= lane_width_m:
            return float(s)
    return a.length_m


__all__ = [
    "ANNOUNCE_M",
    "COMMANDS",
    "EDGE_NAMES",
    "HOLD_M",
    "NETWORKS",
    "Command",
    "Edge",
    "Junction",
    "NetworkName",
    "RoadNetwork",
    "network_of",
]
