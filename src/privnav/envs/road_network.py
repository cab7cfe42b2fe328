"""``privnav/RoadNetwork-v0`` and ``privnav/RandomNetworks-v0``: drive a taped road network
with junctions, told at each junction which way to go.

The task of Codevilla et al. (ICRA 2018) in privnav's room: the observation is the camera's
hash and a high-level command (``follow``, ``left``, ``right``, ``straight``) for the next
junction, given ``announce_m`` before it (:data:`~privnav.sim.network.ANNOUNCE_M`, 1.5 m, unless
the env config says otherwise) and held until the car
is on the new edge. The env plans its own route (a ``route`` reset option, or a random way at
every junction); the cross-track error, the lane criterion and the reward follow the edge the
car is actually on (:class:`~privnav.sim.route.EdgeTracker`), so a car that takes the wrong
branch is not penalised for the lane, only reported (``info["edge"]``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from privnav.envs.random_rooms import RandomRoomsEnv
from privnav.envs.room_loop import RoomLoopEnv
from privnav.envs.route_adapter import RouteAdapter
from privnav.hashes import ImageHash
from privnav.sim.network import COMMANDS, HOLD_M, network_of
from privnav.sim.route import EdgeTracker

END_MARGIN_M = 1.2
"""Random starts keep this far from a dead end [m]."""


if TYPE_CHECKING:
    _Room = RoomLoopEnv
else:
    _Room = object


class _NetworkTask(_Room):
    """What turns a room env into the road-network task (a mixin before the room env)."""

    network_task = True

    def _setup_network(self) -> None:
        if self.config.bend_starts > 0:
            raise ValueError(
                f"{type(self).__name__}: bend_starts is for the loop (road networks place "
                f"starts with junction_starts); got bend_starts={self.config.bend_starts!r}"
            )
        if self.config.untaped_share > 0 and not isinstance(self, RandomRoomsEnv):
            raise ValueError(
                f"{type(self).__name__}: untaped_share draws untaped rooms per episode; it needs "
                f"rooms drawn per episode (privnav/RandomNetworks-v0); got "
                f"untaped_share={self.config.untaped_share!r}"
            )
        self.hash_space = self.observation_space
        self.observation_space = spaces.Dict(  # type: ignore[assignment]
            {"hash": self.hash_space, "command": spaces.Discrete(len(COMMANDS))}
        )
        self.tracker = EdgeTracker(self.network, next(iter(self.network.edges)), 0.0)
        self.next_edge: str | None = None
        """Where the env's route goes at the end of the current edge (None: a dead end)."""
        self.planned_edge: str | None = None
        """While between two branches: the one the route takes."""
        self._route: list[str] = []
        self._held = "follow"

    @property
    def network(self) -> Any:
        return network_of(self.sim.track)

    @property
    def untaped_edges(self) -> tuple[str, ...]:
        """The edges of this room drawn without tape (the scene's, and ``untaped_share``'s):
        the env's routes never take them."""
        return tuple(self.sim.track.config.untaped_edges)

    def route_expert(
        self, lookahead_m: float = 0.35, throttle: float = 0.6, offset_m: float = 0.0
    ) -> RouteAdapter:
        """The privileged driver of the env's route, ``act(pos, yaw)`` as the loop's expert
        (``offset_m``: that far left of the centreline, negative right)."""
        return RouteAdapter(self, lookahead_m, throttle, offset_m)

    # -- the route and its commands ----------------------------------------------------------
    def _plan(self) -> None:
        """Choose where to go at the end of the current edge."""
        edge = self.network.edges[self.tracker.edge]
        if self._route and self._route[0] == edge.name and len(self._route) > 1:
            self.next_edge = self._route[1]
        elif edge.successors:
            self._route = []
            share = self.config.off_loop_share
            off_loop = self.network.junctions[edge.name].off_loop
            ways = [name for name in edge.successors if name not in self.untaped_edges]
            if len(ways) == 1 and len(edge.successors) > 1:  # the other way is untaped
                self.next_edge = ways[0]
            elif share is not None and off_loop is not None:
                (stay,) = (name for name in edge.successors if name != off_loop)
                self.next_edge = off_loop if self.np_random.random() < share else stay
            else:
                n = len(edge.successors)
                self.next_edge = edge.successors[int(self.np_random.integers(n))]
        else:
            self.next_edge = None

    def _entered(self, previous: str) -> None:
        """The car has passed the end of ``previous``: hold its command, plan the next one."""
        junction = self.network.junctions[previous]
        planned = self.next_edge if self.next_edge in junction.commands else self.tracker.edge
        self._held = junction.commands[planned]
        self.planned_edge = planned if not self.tracker.committed else None
        if self._route and self._route[0] == previous:
            self._route = self._route[1:]

    def command(self) -> str:
        """The command the car is given now (``follow`` away from junctions)."""
        tracker = self.tracker
        if self._held != "follow" and (not tracker.committed or tracker.s_m < HOLD_M):
            return self._held
        edge = self.network.edges[tracker.edge]
        junction = self.network.junctions.get(edge.name)
        announce_m = self.config.announce_m
        if junction is None or self.next_edge is None or edge.length_m - tracker.s_m > announce_m:
            return "follow"
        return junction.commands[self.next_edge]

    def _observe_network(self, hashed: NDArray[np.uint8]) -> dict[str, Any]:
        return {"hash": hashed, "command": COMMANDS.index(self.command())}

    # -- the Gymnasium API ---------------------------------------------------------------------
    reset_options = RoomLoopEnv.reset_options | {"edge", "s_m", "route"}

    def reset(  # type: ignore[override]
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        import gymnasium as gym

        gym.Env.reset(self, seed=seed)
        options = dict(options or {})
        self._reset_room(options)
        route = list(options.pop("route", None) or [])
        edge_name = options.pop("edge", route[0] if route else None)
        s_m = options.pop("s_m", None)
        lateral_m = float(options.pop("lateral_m", 0.0))
        heading_deg = float(options.pop("heading_deg", 0.0))
        options.pop("start", None)
        if options:
            raise ValueError(
                f"{type(self).__name__}.reset: unknown option(s) {sorted(options)}; valid: "
                f"{sorted(self.reset_options)}"
            )
        edges = self.network.edges
        for name in [*route, *([edge_name] if edge_name else [])]:
            if name not in edges:
                raise ValueError(
                    f"{type(self).__name__}.reset: unknown edge {name!r}; edges: {sorted(edges)}"
                )
        if route and route[0] != edge_name:
            raise ValueError(
                f"reset: the route must start on the start edge {edge_name!r}; got {route}"
            )
        for a, b in itertools.pairwise(route):
            if b not in edges[a].successors:
                raise ValueError(f"reset: route {route}: no way from {a!r} onto {b!r}")
        config = self.config
        decisions = [n for n, j in self.network.junctions.items() if j.is_decision]
        merges = [n for n, j in self.network.junctions.items() if j.is_merge]
        placed = (bool(decisions) and config.junction_starts > 0) or (
            bool(merges) and config.merge_starts > 0
        )
        # one draw for both shares (none otherwise: earlier runs' starts unchanged)
        draw = self.np_random.random() if edge_name is None and s_m is None and placed else 1.0
        near_junction = bool(decisions) and draw < config.junction_starts
        near_merge = (
            not near_junction
            and bool(merges)
            and draw < config.junction_starts + config.merge_starts
        )
        if near_merge:
            edge_name = merges[int(self.np_random.integers(len(merges)))]
        elif near_junction:
            edge_name = decisions[int(self.np_random.integers(len(decisions)))]
            off_loop = self.network.junctions[edge_name].off_loop
            if (
                config.untaped_share > 0
                and off_loop is not None
                and self.np_random.random() < config.untaped_share
            ):
                (stay,) = (name for name in edges[edge_name].successors if name != off_loop)
                self._untape((stay,))  # the same room, its loop going on untaped
                edges = self.network.edges
        elif edge_name is None:
            names = list(edges)
            lengths = np.array([edges[n].length_m for n in names])
            edge_name = names[int(self.np_random.choice(len(names), p=lengths / lengths.sum()))]
        edge = edges[edge_name]
        usable = edge.length_m - (END_MARGIN_M if not edge.successors else 0.0)
        random_start = s_m is None
        if random_start:
            if near_junction:
                s_m = max(0.0, edge.length_m - float(self.np_random.uniform(1.5, 5.0)))
            elif near_merge:
                s_m = max(0.0, edge.length_m - float(self.np_random.uniform(1.5, 4.0)))
            else:
                s_m = float(self.np_random.uniform(0.0, max(usable, 0.1)))
            lateral_m = float(self.np_random.uniform(-1, 1)) * config.start_lateral_noise_m
            heading_deg = float(self.np_random.uniform(-1, 1)) * config.start_heading_noise_deg
        if not 0.0 <= float(s_m) <= edge.length_m:
            raise ValueError(
                f"reset: options['s_m'] must be in [0, {edge.length_m:.2f}] on edge {edge_name!r}; "
                f"got {s_m!r}"
            )
        x, y, heading = edge.pose_at(float(s_m), lateral_m)
        from privnav.sim.car import CarState

        self._state = CarState(x, y, heading + math.radians(heading_deg))
        self.sim.set_car_pose(x, y, self._state.yaw_rad)
        self.tracker = EdgeTracker(self.network, edge_name, float(s_m))
        self._route = route
        self._held = "follow"
        self.planned_edge = None
        self._plan()
        self._logged_junctions = 0
        self.edges_driven = [edge_name]
        """The edges the car has been on this episode, in order."""
        self._progress_m = 0.0
        self._steps = 0
        self._trail.clear()
        self._trail.append((x, y))
        self.sim.set_time(0.0)
        projection = edge.project(x, y, near_s_m=float(s_m))
        return self._observe(first=True), self._info(projection.cte_m, "none", 0.0)

    def _observe(self, first: bool = False) -> dict[str, Any]:  # type: ignore[override]
        """The camera's hash (as the room env observes it) and the command, a dict."""
        return self._observe_network(super()._observe(first))

    def _follow(self, x_m: float, y_m: float) -> tuple[float, float]:
        tracker = self.tracker
        passed, was_committed = tracker.junctions_passed, tracker.committed
        projection, travelled = tracker.update(x_m, y_m)
        if tracker.junctions_passed != passed and tracker.previous_edge is not None:
            self._entered(tracker.previous_edge)
            if tracker.committed:
                self._plan()
        elif not was_committed and tracker.committed:  # the branch taken is known now
            self.planned_edge = None
            self._plan()
        if tracker.committed and tracker.junctions_passed != self._logged_junctions:
            self.edges_driven.append(tracker.edge)  # the edge after each junction, once known
            self._logged_junctions = tracker.junctions_passed
        return projection.cte_m, travelled

    def _at_end(self) -> bool:
        return self.tracker.at_dead_end

    def edges_driven_so_far(self) -> list[str]:
        """The edges driven since the reset, with the branch the car is on just past a junction
        before that branch is known for sure (what a route is judged by when it ends there)."""
        driven = list(self.edges_driven)
        if not self.tracker.committed:
            driven.append(self.tracker.edge)
        return driven

    def _network_info(self) -> dict[str, Any]:
        tracker = self.tracker
        return {
            "edge": tracker.edge,
            "edge_s": float(tracker.s_m),
            "command": self.command(),
            "next_edge": self.next_edge,
            "dead_end": tracker.at_dead_end,
            "edges_driven": list(getattr(self, "edges_driven", [tracker.edge])),
        }


class RoadNetworkEnv(_NetworkTask, RoomLoopEnv):
    """:class:`RoomLoopEnv` on a taped road network, with a command for the next junction.

    ## Observation Space
    ``Dict(hash=<the room env's observation>, command=Discrete(4))``: the camera's hash (never
    its frame) and the index into :data:`~privnav.sim.network.COMMANDS` of the command.

    ## Starting State
    A random edge (by length) and point of it, with the room env's start noise;
    ``reset(options={"edge": name, "s_m": metres})`` starts exactly there, and ``route`` (a list
    of edges, the first the start edge) fixes the way taken at each junction (afterwards random).

    ## Episode End
    As the room env (the lane criterion on the edge the car is on, collisions, the time limit);
    truncated also at a dead end (``info["dead_end"]``: the dock reached).

    ## Info
    As the room env, plus ``edge``, ``edge_s`` (m along it), ``command`` (its name),
    ``next_edge`` (the route's next), ``dead_end`` and ``edges_driven``; ``progress`` counts
    metres along the network in loop lengths, ``s`` the arc length along the room's loop.

    ## Arguments
    As :class:`RoomLoopEnv`; the network is the room's ``scene.track.network``
    (``{"scene": {"track": {"network": "chord"}}}``).
    """

    def __init__(
        self,
        hash: str | Mapping[str, Any] | ImageHash | None = None,
        render_mode: str | None = None,
        debug_view: bool = False,
        **kwargs: Any,
    ) -> None:
        super().__init__(hash=hash, render_mode=render_mode, debug_view=debug_view, **kwargs)
        self._setup_network()

    def _info(self, cte: float, hit: str, track_vel: float) -> dict[str, Any]:
        return {**super()._info(cte, hit, track_vel), **self._network_info()}


class RandomNetworksEnv(_NetworkTask, RandomRoomsEnv):
    """:class:`RoadNetworkEnv` in a room of one split drawn per episode, each room with its own
    network (``distribution={"networks": [...]}``, :class:`~privnav.sim.rooms.RoomDistribution`;
    by default a chord, a dock or a figure-of-eight).

    ## Arguments
    As :class:`~privnav.envs.random_rooms.RandomRoomsEnv`.
    """

    def __init__(
        self,
        hash: str | Mapping[str, Any] | ImageHash | None = None,
        rooms: Any = "train",
        n_rooms: int = 64,
        distribution: Mapping[str, Any] | None = None,
        cache_size: int = 64,
        render_mode: str | None = None,
        debug_view: bool = False,
        **kwargs: Any,
    ) -> None:
        distribution = {"networks": ["chord", "dock", "eight"], **dict(distribution or {})}
        super().__init__(
            hash=hash,
            rooms=rooms,
            n_rooms=n_rooms,
            distribution=distribution,
            cache_size=cache_size,
            render_mode=render_mode,
            debug_view=debug_view,
            **kwargs,
        )
        self._setup_network()

    def _info(self, cte: float, hit: str, track_vel: float) -> dict[str, Any]:
        return {**super()._info(cte, hit, track_vel), **self._network_info()}


__all__ = ["RandomNetworksEnv", "RoadNetworkEnv"]
