"""The road-network env's route expert behind the ``act(pos, yaw)`` of the loop's expert, and
the counterfactual labels DAgger learns at a decision junction (``dagger.counterfactual``).
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from privnav.envs.config import RoomLoopConfig
from privnav.sim.network import COMMANDS, RoadNetwork
from privnav.sim.route import EdgeTracker, RouteExpert
from privnav.sim.scene import SceneConfig


class NetworkEnv(Protocol):
    """What the adapter reads of a road-network env (:mod:`privnav.envs.road_network`)."""

    @property
    def network(self) -> RoadNetwork: ...

    tracker: EdgeTracker
    next_edge: str | None
    planned_edge: str | None
    scene_config: SceneConfig
    config: RoomLoopConfig

    @property
    def untaped_edges(self) -> tuple[str, ...]: ...

    def command(self) -> str: ...


class RouteAdapter:
    """The env's :class:`RouteExpert` behind the ``act(pos, yaw)`` of the loop's expert."""

    def __init__(
        self, env: NetworkEnv, lookahead_m: float, throttle: float, offset_m: float = 0.0
    ) -> None:
        self.env = env
        self.lookahead_m = lookahead_m
        self.throttle = throttle
        self.offset_m = offset_m
        self._expert: RouteExpert | None = None

    def _route_expert(self) -> RouteExpert:
        env = self.env
        expert = self._expert
        if expert is None or expert.network is not env.network:  # a new room since the last
            car = env.scene_config.car
            expert = self._expert = RouteExpert(
                env.network,
                car.wheelbase_m,
                car.max_steer_deg,
                self.lookahead_m,
                self.throttle,
                self.offset_m,
            )
        return expert

    def act(self, pos: Any, yaw_rad: float) -> NDArray[np.float32]:
        env = self.env
        tracker = env.tracker
        edge, s = tracker.edge, tracker.s_m
        next_edge = env.next_edge
        if not tracker.committed:  # between two branches: drive the planned one
            edge = env.planned_edge or edge
            s = tracker.candidates.get(edge, s)
            next_edge = None
        return self._route_expert().act((float(pos[0]), float(pos[1])), yaw_rad, edge, s, next_edge)

    def alternatives(self, pos: Any, yaw_rad: float) -> list[tuple[int, NDArray[np.float32]]]:
        """What the expert would do here under each command the car could have been given
        instead: ``(command index, action)`` for every other branch of a decision junction
        while its command is announced and until the branch taken is known; empty elsewhere.

        The counterfactual labels of ``dagger.counterfactual``: the same frame with another
        command and the action that command asks for.
        """
        env = self.env
        tracker, network = env.tracker, env.network
        given = env.command()
        xy = (float(pos[0]), float(pos[1]))
        expert = self._route_expert()
        out = []
        if tracker.committed:
            junction = network.junctions.get(tracker.edge)
            if (
                junction is None
                or not junction.is_decision
                or env.next_edge not in junction.commands
                or junction.commands[env.next_edge] != given
                or network.edges[tracker.edge].length_m - tracker.s_m > env.config.announce_m
            ):
                return []
            untaped = env.untaped_edges
            for edge, command in junction.commands.items():
                if command != given and edge not in untaped:
                    label = expert.act(xy, yaw_rad, tracker.edge, tracker.s_m, edge)
                    out.append((COMMANDS.index(command), label))
            return out
        if tracker.previous_edge is None:
            return []
        commands = network.junctions[tracker.previous_edge].commands
        for edge, s in tracker.candidates.items():
            if edge in commands and commands[edge] != given and edge not in env.untaped_edges:
                out.append((COMMANDS.index(commands[edge]), expert.act(xy, yaw_rad, edge, s, None)))
        return out


__all__ = ["NetworkEnv", "RouteAdapter"]
