"""Navigation from hashes: a topological map of a road network, localisation, a planner, and the
commands it gives a command-conditioned policy on the way to a named place.

Savinov et al.'s semi-parametric topological memory (ICLR 2018) on privnav's taped networks:

* :func:`build_network_map` drives every edge once with the privileged expert and keeps, per
  frame, the camera's **hash** (never a frame), the edge and the metres along it; the graph
  (edges, lengths, successors, the command of each branch) and the named places (the dock, and
  every piece of furniture the tape passes) go with it. A map holds the room it was made in and
  refuses another (:meth:`NetworkMap.check_room`).
* :class:`Navigator` localises each new hash against the map (cosine similarity of standardised
  hashes, :class:`privnav.waypoints.matchers.Features`) within a window that moves along the
  edge it believes the car is on and onto that edge's successors, plans the shortest way to the
  goal over the graph (networkx), and issues the command of the next junction from
  ``announce_m`` before it (:data:`~privnav.sim.network.ANNOUNCE_M` unless the policy was
  trained with another ``env.announce_m``), as the env's own route does in training.
* :func:`navigate` drives a trained run's policy in the simulator with the navigator's
  commands in place of the env's until the navigator announces arrival.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.sim.network import ANNOUNCE_M, COMMANDS, HOLD_M

MAP_FORMAT = "privnav-network-map-1"
NEAR_M = 0.6
"""Furniture names a place where its footprint comes this close to an edge's centreline [m]."""
GOAL_M = 0.5
"""A route succeeds when the car stops within this of the goal [m]."""
SHARPNESS = 15.0
"""How much a better hash match counts: likelihood ``exp(SHARPNESS * cosine similarity)``."""
ARRIVE_CONFIDENCE = 0.6
"""The navigator announces arrival only while this much of its belief lies within 0.5 m of its
estimate (a first frame, or a car it has just lost, may match the goal's place by chance)."""
ARRIVE_FRAMES = 1
"""... and only once the estimate has been at the goal (with that confidence) this many frames
in a row (3 did no better than 1 on the validation routes)."""
ARRIVE_PAST_M = GOAL_M
"""... and only while the estimate lies at most this far past the goal [m]: an estimate that
leaps further past it has jumped (a mode elsewhere won, or the first frames settled), not
arrived, and it plans on as a car past its goal. Without it (``math.inf``, the rule before) v6
ended 52 of 192 validation routes early and reached 38 goals; with it, 8 and 57."""
WRAP_M = 1.5
"""An edge that leads back onto itself (a loop) is driven round when the estimate goes from
its last this-many metres to its first (a jump back elsewhere is a correction, not a lap)."""
FLOOR = 1e-3
"""Belief spread evenly over the map each frame (a lost navigator can find itself again)."""
TAIL_M = 2.0
"""A map keeps the expert's steering toward every branch of a decision over this much of the
edge before it [m] (more than :data:`~privnav.sim.network.ANNOUNCE_M`: the whole approach a
command is given in)."""
SETTLE_M = 1.5
"""... driving it from this much further back: a car set down on the centreline steers less
than the mapping drive's at the same place for its first ~0.5 m."""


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
    from privnav.waypoints.mapping import write_map_file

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
    from privnav.waypoints.mapping import read_map_file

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


# -- the map ---------------------------------------------------------------------------------
def make_network_env(hash: str | None, room: Mapping[str, Any], **kwargs: Any) -> Any:
    """The road-network env of ``room`` (env fields, and ``room``: a room id of a split)."""
    import gymnasium as gym

    import privnav.envs  # noqa: F401  (registers the envs)
    from privnav.sim.rooms import SPLIT_OFFSETS, split_of

    fields = {**{k: v for k, v in room.items() if k != "room"}, **kwargs}
    if "room" in room:
        room_id = int(room["room"])
        split = split_of(room_id)
        first = SPLIT_OFFSETS[split]
        env = gym.make(
            "privnav/RandomNetworks-v0",
            hash=hash,
            rooms=split,
            n_rooms=room_id - first + 1,
            cache_size=2,
            **fields,
        )
        env.reset(options={"room": room_id})  # its network is this room's from here on
        return env
    return gym.make("privnav/RoadNetwork-v0", hash=hash, **fields)


def reset_options(room: Mapping[str, Any], **options: Any) -> dict[str, Any]:
    return {**options, **({"room": int(room["room"])} if "room" in room else {})}


def named_places(env: Any) -> tuple[Place, ...]:
    """The dock (the end of every dead end) and each piece of furniture within
    :data:`NEAR_M` of an edge, at the edge point nearest to it (ground truth: the map's owner
    names the places once, as a user would)."""
    from privnav.sim.layout import place_obstacles

    room = env.unwrapped
    network = room.network
    places = [Place("dock", name, network.edges[name].length_m - 0.3) for name in network.dead_ends]
    best: dict[str, tuple[float, Place]] = {}
    for obstacle in place_obstacles(room.scene_config, room.track):
        footprint = obstacle.footprint()
        for edge in network.edges.values():
            gaps = np.min(np.linalg.norm(edge.points[:, None] - footprint[None], axis=2), axis=1)
            i = int(np.argmin(gaps))
            margin = 1.0 if edge.successors else 0.0  # not on a junction
            s = float(edge.s_m[i])
            if gaps[i] < NEAR_M + network.half_width_m and margin < s < edge.length_m - margin:
                if obstacle.name not in best or gaps[i] < best[obstacle.name][0]:
                    best[obstacle.name] = (float(gaps[i]), Place(obstacle.name, edge.name, s))
    return tuple(places + [place for _, place in sorted(best.values(), key=lambda p: p[1].name)])


def build_network_map(
    hash: str | None,
    room: Mapping[str, Any],
    lookahead_m: float = 0.35,
    throttle: float = 0.6,
    side_m: Sequence[float] = (),
) -> NetworkMap:
    """Drive every edge of ``room``'s network once with the expert, keeping hashes only (one a
    frame, whatever ``frame_stack`` the room's fields ask for: a map is of places, not of the
    policy's input) and the expert's steering at each; then the last :data:`TAIL_M` of every
    decision edge again toward each other branch, keeping only the steering, and the steering
    of each branch's first metre for the command that names it
    (:attr:`NetworkMap.branch_steering`). ``side_m``: every edge driven again that far beside
    the centreline (left positive), keeping the hash at each map frame's metres
    (:attr:`NetworkMap.side_hashes`): a grid hash sees the lane move between its cells when the
    car is a few centimetres off the centreline, and a map of the centreline alone stops
    recognising the place."""
    from privnav.hashes import make_hash

    side_m = tuple(float(m) for m in side_m)
    if any(not (math.isfinite(m) and m != 0.0) for m in side_m):
        raise ValueError(f"side_m: expected non-zero offsets in metres; got {side_m!r}")

    env = make_network_env(hash, room, max_steps=5000, frame_stack=1)
    try:
        network = env.unwrapped.network
        names = list(network.edges)

        def drive(
            k: int, route: list[str], start_m: float, offset_m: float = 0.0
        ) -> tuple[list[Any], ...]:
            """The expert along ``route`` from ``start_m`` on its first edge (``offset_m`` beside
            the centreline) until past its junction: each frame's hash, metres along the edge
            and steering."""
            options = reset_options(room, route=route, s_m=start_m, lateral_m=offset_m)
            obs, info = env.reset(seed=k, options=options)
            expert = env.unwrapped.route_expert(lookahead_m, throttle, offset_m)
            hashes, s_m, steering = [], [], []
            while True:
                action = expert.act(info["pos"], info["yaw"])
                hashes.append(obs["hash"])
                s_m.append(info["edge_s"])
                steering.append(action[0])
                obs, _, terminated, truncated, info = env.step(action)
                if terminated or truncated or env.unwrapped.tracker.junctions_passed:
                    return hashes, s_m, steering

        # each edge is mapped on into its first successor (the loop's continuation)
        routes = {n: [n, *network.edges[n].successors[:1]] for n in names}
        hashes, edge_index, s_m, steering, columns = [], [], [], [], []
        for k, name in enumerate(names):
            edge_hashes, edge_s, edge_steering = drive(k, routes[name], 0.0)
            hashes += edge_hashes
            edge_index += [k] * len(edge_hashes)
            s_m += edge_s
            steering += edge_steering
            columns.append(
                np.repeat(np.asarray(edge_steering, np.float32)[:, None], len(COMMANDS), 1)
            )
        s_all, steer_all = np.asarray(s_m), np.asarray(steering, np.float32)
        frames = {name: np.flatnonzero(np.asarray(edge_index) == k) for k, name in enumerate(names)}
        for k, name in enumerate(names):
            junction = network.junctions.get(name)
            if junction is None or not junction.is_decision:
                continue
            edge = network.edges[name]
            on = frames[name]
            tail = s_all[on] >= edge.length_m - TAIL_M
            for successor, command in junction.commands.items():
                column = COMMANDS.index(command)
                if successor != edge.successors[0]:  # the drive above went the first way
                    start_m = max(0.0, edge.length_m - TAIL_M - SETTLE_M)
                    _, branch_s, branch_steer = drive(k, [name, successor], start_m)
                    columns[k][tail, column] = np.interp(s_all[on][tail], branch_s, branch_steer)
                target = frames[successor]
                for sibling in junction.commands:  # just past it, on either branch
                    sibling_s = s_all[frames[sibling]]
                    head = sibling_s < HOLD_M
                    columns[names.index(sibling)][head, column] = np.interp(
                        sibling_s[head], s_all[target], steer_all[target]
                    )
        side_hashes = np.empty((len(side_m), len(hashes), *np.shape(hashes[0])), np.uint8)
        for i, offset in enumerate(side_m):
            for k, name in enumerate(names):
                pass_hashes, pass_s, _ = drive(k, routes[name], 0.0, offset)
                # each map frame takes the pass's frame nearest to it along the edge
                nearest = np.abs(np.asarray(pass_s)[None] - s_all[frames[name], None]).argmin(1)
                side_hashes[i, frames[name]] = np.stack(pass_hashes)[nearest]
        edges = {
            name: {
                "length_m": round(network.edges[name].length_m, 4),
                "successors": list(network.edges[name].successors),
                "commands": dict(network.junctions[name].commands)
                if name in network.junctions
                else {},
            }
            for name in names
        }
        return NetworkMap(
            hash=make_hash(hash).spec,
            hashes=np.stack(hashes),
            edge_index=np.asarray(edge_index, np.int64),
            s_m=s_all.astype(np.float64),
            edges=edges,
            places=named_places(env),
            room=dict(room),
            network=network.name,
            steering=steer_all,
            branch_steering=np.concatenate(columns),
            side_m=side_m,
            side_hashes=side_hashes if side_m else None,
        )
    finally:
        env.close()


# -- the navigator ---------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Decision:
    command: str
    edge: str
    """Where the navigator believes the car is: the edge and the metres along it."""
    s_m: float
    arrived: bool
    announcement: str | None
    """What it says when its plan changes ("left at the junction ahead", "arrived at sofa")."""


class Navigator:
    """Localise from hashes, plan to ``goal``, command the policy (see the module docstring).

    Args:
        network_map: the map of this room.
        goal: the name of a place on it.
        announce_m: a junction's command is given from this far before it [m]: the distance
            the policy was trained with (its env config's ``announce_m``).
    """

    def __init__(
        self,
        network_map: NetworkMap,
        goal: str,
        announce_m: float = ANNOUNCE_M,
        arrive_frames: int = ARRIVE_FRAMES,
        arrive_past_m: float = ARRIVE_PAST_M,
    ) -> None:
        from privnav.waypoints.matchers import Features

        if not announce_m > 0:
            raise ValueError(f"Navigator: announce_m must be > 0 m; got {announce_m!r}")
        if not (isinstance(arrive_frames, int) and arrive_frames >= 1):
            raise ValueError(f"Navigator: arrive_frames must be an int >= 1; got {arrive_frames!r}")
        if not arrive_past_m > 0:
            raise ValueError(f"Navigator: arrive_past_m must be > 0 m; got {arrive_past_m!r}")
        self.announce_m = announce_m
        self.arrive_frames = arrive_frames
        self.arrive_past_m = arrive_past_m
        self._at_goal = 0
        """Frames in a row the estimate has been at the goal, confident."""
        self.map = network_map
        self.goal = network_map.place(goal)
        templates: NDArray[Any] = network_map.hashes
        if network_map.side_hashes is not None:  # each place: the mean of its passes' hashes
            passes = np.stack([templates, *network_map.side_hashes]).astype(np.float32)
            templates = passes.mean(axis=0)
        self.features = Features(templates)
        self.names = network_map.edge_names
        self._edge_of = np.asarray(network_map.edge_index)
        self.edge: str | None = None
        self.s_m = 0.0
        self._next, self._ends = self._links()
        self._belief: NDArray[np.float64] | None = None
        self._command = "follow"
        self.confidence = 0.0
        """Belief mass within 0.5 m of the estimate on its edge."""
        self._entered_s = 0.0
        self.moved_on = False
        """Whether the last frame's estimate moved onto an edge (from its predecessor, or
        relocalised)."""
        self._held: str = "follow"
        self._last_said: str | None = None
        self._siblings = {
            frozenset((a, b))
            for spec in network_map.edges.values()
            for a in spec["successors"]
            for b in spec["successors"]
            if a != b
        }
        """Pairs of edges that leave one junction (the branches of a decision)."""

    def _scores(self, hash: NDArray[np.uint8]) -> NDArray[np.float32]:
        return self.features.similarity(hash)

    def _links(self) -> tuple[NDArray[np.int64], list[tuple[int, list[int]]]]:
        """Each map frame's next frame on its edge, and each edge's last frame with the first
        frames of its successors."""
        n = len(self._edge_of)
        nxt = np.arange(1, n + 1)
        ends = []
        for k, name in enumerate(self.names):
            frames = np.flatnonzero(self._edge_of == k)
            last = int(frames[np.argmax(self.map.s_m[frames])])
            firsts = []
            for successor in self.map.edges[name]["successors"]:
                on = np.flatnonzero(self._edge_of == self.names.index(successor))
                firsts.append(int(on[np.argmin(self.map.s_m[on])]))
            nxt[last] = last  # the end of an edge moves on only through its successors
            ends.append((last, firsts))
        return nxt, ends

    def _shift(self, belief: NDArray[np.float64], command: str) -> NDArray[np.float64]:
        """Belief one map frame on: along each edge, and at an edge's end onto its successors
        (at a decision, mostly onto the branch the last command chose)."""
        moved = np.zeros_like(belief)
        np.add.at(moved, self._next, belief)
        for last, firsts in self._ends:
            mass = belief[last]
            moved[last] -= mass  # np.add.at put it back on itself
            if not firsts:
                moved[last] += mass  # a dead end: stay
                continue
            commands = self.map.edges[self.names[int(self._edge_of[last])]]["commands"]
            weights = np.array(
                [
                    1.0
                    if len(firsts) == 1
                    else (
                        0.8 if commands.get(self.names[int(self._edge_of[f])]) == command else 0.2
                    )
                    for f in firsts
                ]
            )
            for first, weight in zip(firsts, weights / weights.sum(), strict=True):
                moved[first] += mass * weight
        return moved

    def localise(self, hash: NDArray[np.uint8], advance: float = 1.0) -> tuple[str, float]:
        """Where the car is: a discrete Bayes filter over the map's frames. Motion: about
        ``advance`` map frames per frame (the map was driven at the expert's speed), spread
        over 0-4 frames; observation: ``exp(SHARPNESS * cosine similarity)``; a small floor
        lets a lost navigator find itself again anywhere."""
        likelihood = np.exp(SHARPNESS * (self._scores(hash).astype(np.float64) - 1.0))
        if self._belief is None:
            belief = likelihood
        else:
            kernel = np.exp(-0.5 * ((np.arange(5) - advance) / 0.8) ** 2)
            kernel /= kernel.sum()
            predicted = kernel[0] * self._belief
            shifted = self._belief
            for weight in kernel[1:]:
                shifted = self._shift(shifted, self._command)
                predicted = predicted + weight * shifted
            belief = (predicted + FLOOR / len(predicted)) * likelihood
        self._belief = belief / belief.sum()
        best = int(np.argmax(self._belief))
        edge = self.names[int(self._edge_of[best])]
        s = float(self.map.s_m[best])
        near = (self._edge_of == self._edge_of[best]) & (np.abs(self.map.s_m - s) <= 0.5)
        self.confidence = float(self._belief[near].sum())
        spec = self.map.edges[edge]
        wrapped = (  # round a loop: only an edge that leads back onto itself (not the dock)
            edge == self.edge
            and edge in spec["successors"]
            and self.s_m > spec["length_m"] - WRAP_M
            and s < WRAP_M
        )
        self.moved_on = edge != self.edge or wrapped
        self.edge, self.s_m = edge, s
        return edge, s

    def prior_steering(self) -> float:
        """The mapping expert's steering where the car is believed to be: its steering at each
        map frame averaged under the belief (an uncertain belief averages several places and
        steers less), toward the branch of the command last decided where the map holds
        :attr:`~NetworkMap.branch_steering`. Needs a map with steering, and a hash localised
        first."""
        if self.map.steering is None:
            raise ValueError(
                "this map holds no steering (made before maps kept it): make it again "
                "(privnav navmap) to drive with a map prior"
            )
        if self._belief is None:
            raise ValueError("prior_steering: localise a hash first (step or localise)")
        if self.map.branch_steering is not None:
            return float(self._belief @ self.map.branch_steering[:, COMMANDS.index(self._command)])
        return float(self._belief @ self.map.steering)

    def step(self, hash: NDArray[np.uint8], advance: float = 1.0) -> Decision:
        """The decision for this frame's hash (``advance``: map frames the car is expected to
        have moved since the last one: its throttle over the mapping drive's)."""
        previous_edge, previous_s = self.edge, self.s_m
        edge, s = self.localise(hash, advance)
        goal = self.goal
        if self.moved_on:  # onto another edge, or round a loop onto its own start
            self._entered_s = s  # where it came onto this edge (past the goal: go round)
            onward = (
                previous_edge is not None and edge in self.map.edges[previous_edge]["successors"]
            )
            # from one branch of a junction to the other, just past it: the branches look alike
            # there, so the estimate may jump between them (the junction is the same one)
            across = (
                previous_edge is not None
                and frozenset((previous_edge, edge)) in self._siblings
                and previous_s < HOLD_M
            )
            # through the junction, keep saying what was decided before it: the branches look
            # alike there, and re-deciding from the branch it seems to be on would fulfil itself
            self._held = self._command if onward or across else "follow"
        else:  # an estimate that jumps back along its edge came onto it no later than that
            self._entered_s = min(self._entered_s, s)
        # just past a junction (onto the goal's edge or a dead end too) its branches are not yet
        # a lane apart: the command decided before it still holds
        held = self._held if s < HOLD_M else "follow"
        at_goal = (
            edge == goal.edge
            and self._entered_s < goal.s_m <= s + 0.05
            and s - goal.s_m <= self.arrive_past_m
        )
        self._at_goal = self._at_goal + 1 if at_goal and self.confidence >= ARRIVE_CONFIDENCE else 0
        if at_goal:
            if self._at_goal >= self.arrive_frames:
                return self._decide("follow", True, f"arrived at {goal.name}")
            return self._decide(held, False, f"{goal.name} should be here; not sure yet")
        if edge == goal.edge and self._entered_s < goal.s_m and s + 0.05 < goal.s_m:
            return self._decide(held, False, f"{goal.name} ahead on this edge")
        try:
            route = self.map.path(edge, goal.edge)
        except ValueError:  # it believes the car is in a dead end: nothing to choose
            return self._decide(held, False, f"no way to {goal.name} from {edge}")
        length = self.map.edges[edge]["length_m"]
        if length - s > self.announce_m:  # nothing to say; a command held from behind holds
            return self._decide(held, False, None)
        command = self.map.edges[edge]["commands"].get(route[1], "follow")
        said = f"{command} at the junction ahead, then {' -> '.join(route[1:])}"
        return self._decide(command, False, said if command != "follow" else None)

    def _decide(self, command: str, arrived: bool, said: str | None) -> Decision:
        self._command = command  # the next prediction leans toward the branch it chose
        announcement = said if said != self._last_said else None
        if said is not None:
            self._last_said = said
        return Decision(command, str(self.edge), self.s_m, arrived, announcement)


# -- driving to a place ----------------------------------------------------------------------
def navigate(
    run_dir: str | Path | Sequence[str | Path],
    network_map: NetworkMap,
    goal: str,
    start: tuple[str, float] | None = None,
    seed: int = 0,
    max_steps: int = 3000,
    on_decision: Any = None,
    scene_overrides: Mapping[str, Any] | None = None,
    room: Mapping[str, Any] | None = None,
    distribution: Mapping[str, Any] | None = None,
    odometry: bool = False,
    navigator_options: Mapping[str, Any] | None = None,
    symmetric: bool = False,
    steer_gain: float = 1.0,
    throttle_scale: float = 1.0,
    map_steer: float = 0.0,
    map_steer_follow_only: bool = False,
) -> dict[str, Any]:
    """Drive ``run_dir``'s policy to ``goal`` from ``start`` (edge, metres; else a seeded random
    point), the navigator commanding it, in the map's room (``room``: the env fields and room id
    the car is in, refused when they are not the map's). Stops when the navigator announces
    arrival, on a collision or leaving the lane, or after ``max_steps``. ``odometry``: the
    navigator's motion model moves at the car's own forward speed (its wheels', not its
    pixels) instead of the mapping drive's. ``navigator_options``: :class:`Navigator`'s
    keyword arguments (``arrive_frames``, ``arrive_past_m``). ``symmetric``: the policy drives
    averaged with its own mirror image (:func:`mirror_averaged`). Several runs (``run_dir`` a
    list) drive as one ensemble: each frame their actions are averaged
    (:func:`ensemble_predict`; with ``symmetric``, each policy's and its mirror's, one batch
    of two a policy). ``steer_gain``: the driver's steering is multiplied by it and clipped to
    [-1, 1] (:func:`with_steer_gain`). ``throttle_scale``: its throttle multiplied by it
    (:func:`with_throttle_scale`; below 1 the car drives slower than it was trained to).
    ``map_steer``: the steering (after those) becomes ``(1 - map_steer) * steering +
    map_steer * prior``, the prior being the mapping expert's steering where the navigator
    believes the car is (:meth:`Navigator.prior_steering`; the map must hold steering),
    toward the commanded branch before a decision on maps that hold ``branch_steering``
    (others steer toward the edge's first branch, the one the mapping drive took);
    ``map_steer_follow_only``: only while the command is ``follow``. A
    policy trained with ``env.frame_stack`` > 1 sees that many hashes a frame, as in training;
    the navigator localises the newest.

    Returns the outcome: ``success`` (stopped within :data:`GOAL_M` of the goal, by the
    intended route, the lane criterion (0.2 m) on every edge, no collision), the intended and
    driven edges, junction decisions, localisation errors, steps and the trail.
    """
    import torch

    from privnav.runs import load_model, load_run_config

    runs = [run_dir] if isinstance(run_dir, (str, Path)) else list(run_dir)
    if not runs:
        raise ValueError("run_dir: expected a run, or a non-empty list of runs; got none")
    configs = [load_run_config(run) for run in runs]
    config = configs[0]
    for run, other in zip(runs, configs, strict=True):
        if other.task != "network":
            raise ValueError(
                f"{run} was trained on task {other.task!r}; navigation needs a run trained "
                "with task: network (a command-conditioned policy)"
            )
        if other.hash != network_map.hash:
            raise ValueError(
                f"the map holds {network_map.hash!r} hashes; {run} sees {other.hash!r}"
            )
        if other.env.announce_m != config.env.announce_m:
            raise ValueError(
                f"an ensemble's runs must be told commands as far before a junction: {run} at "
                f"{other.env.announce_m} m, {runs[0]} at {config.env.announce_m} m"
            )
        if other.env.frame_stack != config.env.frame_stack:
            raise ValueError(
                f"an ensemble's runs must see as many hashes a frame: {run} "
                f"{other.env.frame_stack} (frame_stack), {runs[0]} {config.env.frame_stack}"
            )
    if not steer_gain > 0:
        raise ValueError(f"steer_gain must be > 0; got {steer_gain!r}")
    if not 0 < throttle_scale <= 1:
        raise ValueError(f"throttle_scale must be in (0, 1]; got {throttle_scale!r}")
    _check_map_steer(map_steer, network_map)
    models = [load_model(run) for run in runs]
    room = dict(room if room is not None else network_map.room)
    network_map.check_room(room)
    if scene_overrides:  # the same room with people in it, say
        room["scene"] = _merge(room.get("scene") or {}, scene_overrides)
    if distribution:  # a split room drawn with other light (the same room otherwise)
        room["distribution"] = dict(distribution)
    env = make_network_env(
        config.hash,
        room,
        max_steps=max_steps,
        announce_m=config.env.announce_m,
        frame_stack=config.env.frame_stack,
    )
    torch.set_num_threads(1)

    predict = ensemble_predict(models)
    act: Any = lambda obs, info: predict(obs)  # noqa: E731
    if symmetric:
        from privnav.dagger import Mirror

        act = mirror_averaged(predict, Mirror(config))
    if steer_gain != 1.0:
        act = with_steer_gain(act, steer_gain)
    if throttle_scale != 1.0:
        act = with_throttle_scale(act, throttle_scale)
    try:
        return drive_to(
            env,
            room,
            network_map,
            goal,
            act,
            start,
            seed,
            max_steps,
            on_decision,
            odometry,
            navigator_options,
            map_steer,
            map_steer_follow_only,
        )
    finally:
        env.close()


def _check_map_steer(map_steer: float, network_map: NetworkMap) -> None:
    if not 0.0 <= map_steer <= 1.0:
        raise ValueError(f"map_steer must be in [0, 1]; got {map_steer!r}")
    if map_steer > 0 and network_map.steering is None:
        raise ValueError(
            "map_steer > 0 needs a map that holds the expert's steering; this map was made "
            "before maps kept it: make it again (privnav navmap)"
        )


def ensemble_predict(models: Sequence[Any]) -> Any:
    """``predict(obs) -> actions``: the mean of the models' deterministic actions (one model:
    its own). ``obs`` may be a batch."""

    def predict(obs: dict[str, Any]) -> NDArray[np.float32]:
        actions = [m.predict(obs, deterministic=True)[0] for m in models]
        return np.mean(actions, axis=0, dtype=np.float32)

    return predict


def mirror_averaged(predict: Any, mirror: Any) -> Any:
    """A driver ``act(obs, info)`` that averages ``predict``'s action for ``obs`` with its
    action for the mirrored world, mirrored back: the hash as the camera would hash the
    left-right mirrored frame, the command's ``left`` and ``right`` swapped, and that action's
    steering negated (``mirror``: a :class:`privnav.dagger.Mirror`). Both go through ``predict``
    as one batch of two. A policy that is already mirror-symmetric drives as before; one that
    leans to a side leans half as much. The camera computes no mirrored hash: it is the same
    hash's channels permuted, on the car."""

    def act(obs: dict[str, Any], info: dict[str, Any]) -> NDArray[np.float32]:
        one = {key: np.asarray(value)[None] for key, value in obs.items()}
        flipped = mirror.obs(one)
        batch = {key: np.concatenate([one[key], flipped[key]]) for key in one}
        actions = np.asarray(predict(batch), np.float32)
        return ((actions[0] + mirror.actions(actions[1:])[0]) / 2.0).astype(np.float32)

    return act


def with_steer_gain(act: Any, gain: float) -> Any:
    """``act(obs, info)`` with its steering multiplied by ``gain`` and clipped to [-1, 1]: a
    policy that steers too little into curves in rooms it never saw (the attenuation of a
    least-squares fit to a noisy input) steers as much as the expert on average."""

    def steered(obs: dict[str, Any], info: dict[str, Any]) -> NDArray[np.float32]:
        action = np.array(act(obs, info), np.float32, copy=True)
        action[0] = np.clip(gain * action[0], -1.0, 1.0)
        return action

    return steered


def with_throttle_scale(act: Any, scale: float) -> Any:
    """``act(obs, info)`` with its throttle multiplied by ``scale``: the car drives slower (its
    speed follows the throttle), so a policy that turns late into a tight arc has run less far
    off the lane by the time it turns. The steering is the policy's own."""

    def slowed(obs: dict[str, Any], info: dict[str, Any]) -> NDArray[np.float32]:
        action = np.array(act(obs, info), np.float32, copy=True)
        action[1] = scale * action[1]
        return action

    return slowed


def drive_to(
    env: Any,
    room: Mapping[str, Any],
    network_map: NetworkMap,
    goal: str,
    act: Any,
    start: tuple[str, float] | None = None,
    seed: int = 0,
    max_steps: int = 3000,
    on_decision: Any = None,
    odometry: bool = False,
    navigator_options: Mapping[str, Any] | None = None,
    map_steer: float = 0.0,
    map_steer_follow_only: bool = False,
) -> dict[str, Any]:
    """:func:`navigate`'s drive with any driver ``act(obs, info) -> action`` (``obs`` carries
    the navigator's command) in a road-network ``env`` of ``room`` (``map_steer``: as in
    :func:`navigate`, and ``map_steer_follow_only``)."""
    from privnav.evaluate import SUCCESS_CTE_M

    _check_map_steer(map_steer, network_map)
    env.reset(options=reset_options(room))  # into the map's room (a split env may be elsewhere)
    network = env.unwrapped.network
    goal_place = network_map.place(goal)
    rng = np.random.default_rng(seed)
    if start is None:
        names = [n for n in network.edges if network.edges[n].successors]
        edge = names[int(rng.integers(len(names)))]
        start = (edge, float(rng.uniform(0.0, network.edges[edge].length_m - 0.5)))
    intended = _intended_route(network_map, start, goal_place)
    obs, info = env.reset(seed=seed, options=reset_options(room, edge=start[0], s_m=start[1]))
    # commands as far before a junction as the env gives them (the policy's training distance)
    navigator = Navigator(
        network_map, goal, announce_m=env.unwrapped.config.announce_m, **(navigator_options or {})
    )
    goal_xy = np.array(network.edges[goal_place.edge].pose_at(goal_place.s_m)[:2])
    trail, errors, near_junction, said = [info["pos"]], [], [], []
    max_cte, hit, arrived, steps = 0.0, "none", False, 0
    # odometry: map frames moved in one frame at 1 m/s (the map was driven a frame apart)
    pace = env.unwrapped.dt_s / network_map.frame_m if odometry else 0.0
    for steps in range(1, max_steps + 1):
        # the mapping drive's pace, or the car's own up to the motion kernel's reach (4 frames)
        advance = min(4.0, max(0.0, info["forward_vel"]) * pace) if odometry else 1.0
        # the newest hash (a policy trained with frame_stack > 1 sees the last few, oldest first)
        decision = navigator.step(obs["hash"][-len(network_map.hashes[0]) :], advance)
        if decision.announcement:
            said.append((steps, decision.announcement))
            if on_decision is not None:
                on_decision(steps, decision)
        true_edge = network.edges[info["edge"]]
        est = network.edges[decision.edge].pose_at(decision.s_m)[:2]
        error = float(np.hypot(est[0] - info["pos"][0], est[1] - info["pos"][1]))
        errors.append(error)
        to_end = true_edge.length_m - info["edge_s"]
        # near a junction: a fixed 1.5 m before it (whatever the policy's announce_m) or HOLD_M past
        if (true_edge.successors and to_end < ANNOUNCE_M) or info["edge_s"] < HOLD_M:
            near_junction.append(error)
        if decision.arrived:
            arrived = True
            break
        obs = {**obs, "command": COMMANDS.index(decision.command)}
        action = act(obs, info)
        prior_on = not map_steer_follow_only or decision.command == "follow"
        if map_steer > 0 and prior_on:  # toward the expert's steering where it is believed to be
            action = np.array(action, np.float32, copy=True)
            prior = navigator.prior_steering()
            action[0] = np.clip((1.0 - map_steer) * action[0] + map_steer * prior, -1.0, 1.0)
        obs, _, terminated, truncated, info = env.step(action)
        trail.append(info["pos"])
        max_cte = max(max_cte, abs(info["cte"]))
        if info["hit"] != "none":
            hit = info["hit"]
        if terminated or truncated:
            break
    driven = list(info["edges_driven"])
    tracker = env.unwrapped.tracker
    if not tracker.committed:  # just past a junction: the branch it is on so far
        driven.append(tracker.edge)
    distance = float(np.hypot(*(np.asarray(info["pos"]) - goal_xy)))
    success = (
        arrived
        and distance <= GOAL_M
        and driven == intended
        and max_cte <= SUCCESS_CTE_M
        and hit == "none"
    )
    return {
        "goal": goal,
        "start": [start[0], round(float(start[1]), 3)],
        "success": bool(success),
        "arrived": arrived,
        "distance_to_goal_m": round(distance, 3),
        "intended": intended,
        "driven": driven,
        "junctions": _junction_decisions(intended, driven),
        "max_abs_cte_m": round(max_cte, 4),
        "hit": hit,
        "ended_on": [info["edge"], round(float(info["edge_s"]), 2)],
        "ended_near_junction": bool(
            info["edge_s"] < HOLD_M + 0.5
            or network.edges[info["edge"]].length_m - info["edge_s"] < ANNOUNCE_M
        ),
        "steps": steps,
        "time_s": round(steps / 15.0, 2),
        "localisation_within_0.5m": round(float(np.mean(np.asarray(errors) <= 0.5)), 4),
        "localisation_near_junctions_within_0.5m": round(
            float(np.mean(np.asarray(near_junction) <= 0.5)) if near_junction else 1.0, 4
        ),
        "announcements": said,
        "trail": [[round(float(x), 3), round(float(y), 3)] for x, y in trail],
    }


def command_expert(env: Any) -> Any:
    """A privileged driver that obeys the command in each observation (at a decision junction
    it takes the branch the command names): the navigator's upper bound, with a policy that
    never errs, and the test of a navigator on its own. ``act(obs, info) -> action``."""
    room = env.unwrapped
    expert = room.route_expert()

    def act(obs: Mapping[str, Any], info: Mapping[str, Any]) -> NDArray[np.float32]:
        command = COMMANDS[int(obs["command"])]
        tracker = room.tracker
        junction = room.network.junctions.get(tracker.edge)
        if tracker.committed and junction is not None and junction.is_decision:
            for successor, name in junction.commands.items():
                if name == command:
                    room.next_edge = successor
        action: NDArray[np.float32] = expert.act(info["pos"], info["yaw"])
        return action

    return act


def _merge(a: Mapping[str, Any], b: Mapping[str, Any]) -> dict[str, Any]:
    out = dict(a)
    for key, value in b.items():
        out[key] = _merge(out.get(key) or {}, value) if isinstance(value, Mapping) else value
    return out


def _intended_route(network_map: NetworkMap, start: tuple[str, float], goal: Place) -> list[str]:
    if start[0] == goal.edge and start[1] < goal.s_m:
        return [start[0]]
    return network_map.path(start[0], goal.edge)


def _junction_decisions(intended: list[str], driven: list[str]) -> list[dict[str, Any]]:
    """Each decision junction of the intended route: the branch intended and the one taken."""
    out = []
    for i in range(len(intended) - 1):
        taken = driven[i + 1] if i + 1 < len(driven) else None
        out.append({"from": intended[i], "intended": intended[i + 1], "taken": taken})
        if taken != intended[i + 1]:
            break
    return out


def draw_route(network_map: NetworkMap, result: Mapping[str, Any], path: str | Path) -> Path:
    """The room's top view with the route driven (magenta) and the goal, as a PNG."""
    from PIL import Image, ImageDraw

    env = make_network_env(network_map.hash, network_map.room)
    try:
        env.reset(
            options=reset_options(network_map.room, edge=result["start"][0], s_m=result["start"][1])
        )
        sim = env.unwrapped.sim
        trail = np.asarray(result["trail"], np.float64)
        if len(trail) > 1:  # the car where it stopped
            (x0, y0), (x1, y1) = trail[-2], trail[-1]
            sim.set_car_pose(float(x1), float(y1), math.atan2(y1 - y0, x1 - x0))
        image = sim.render_top(trail)
        network = env.unwrapped.network
        goal = network_map.place(result["goal"])
        gx, gy, _ = network.edges[goal.edge].pose_at(goal.s_m)
        rows, cols = sim.top_view_pixels(np.array([[gx, gy]]))
        picture = Image.fromarray(image)
        draw = ImageDraw.Draw(picture)
        r, c = int(rows[0]), int(cols[0])
        draw.ellipse([c - 7, r - 7, c + 7, r + 7], outline=(0, 230, 255), width=3)
        draw.text((c + 9, r - 6), goal.name, fill=(0, 230, 255))
        verdict = "success" if result["success"] else "failed"
        draw.text(
            (8, 8),
            f"to {goal.name}: {verdict}, {result['time_s']} s, via {' > '.join(result['driven'])}",
            fill=(255, 255, 255),
        )
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        picture.save(path)
        return path
    finally:
        env.close()


__all__ = [
    "GOAL_M",
    "Decision",
    "Navigator",
    "NetworkMap",
    "Place",
    "build_network_map",
    "command_expert",
    "draw_route",
    "drive_to",
    "load_network_map",
    "navigate",
    "save_network_map",
]
