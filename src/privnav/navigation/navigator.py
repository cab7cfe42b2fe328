"""The navigator: a discrete Bayes filter on the map of hashes, a planner over its graph, the
commands it gives, and the map's steering under its belief. numpy and networkx only, so that it
runs on a car."""

from __future__ import annotations

import dataclasses
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from privnav.navigation.map import GOAL_M, NetworkMap
from privnav.sim.network import ANNOUNCE_M, COMMANDS, HOLD_M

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
        self._lasts = np.asarray([last for last, _ in self._ends], np.intp)
        self._moves_of: dict[str, tuple[NDArray[np.intp], NDArray[np.intp], NDArray[Any]]] = {}
        self._routes: dict[tuple[str, str], list[str] | None] = {}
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

    def set_goal(self, goal: str) -> None:
        """Drive to another place from now on, keeping where the car is believed to be (a goal
        changed while driving: the next :meth:`step` plans to it and says so).

        Raises:
            ValueError: the map has no place of that name (the message lists them).
        """
        place = self.map.place(goal)
        if place != self.goal:
            self.goal, self._at_goal, self._last_said = place, 0, None
            self._entered_s = self.s_m  # it has not driven past the new goal on this edge yet

    def step_turns(
        self, hash: NDArray[np.uint8], turns: list[str], done: int, advance: float = 1.0
    ) -> tuple[Decision, int]:
        """The decision for this frame when the route is a list of turns, one for each decision
        junction in the order the car meets them, instead of a goal (``done``: the turns taken
        so far; returns the decision and the turns taken now). The turn is commanded from
        ``announce_m`` before its junction and held past it; after the last turn the car stops
        before the next junction (``arrived``), and it stops where a turn names no way."""
        previous_edge = self.edge
        edge, s = self.localise(hash, advance)
        if self.moved_on and previous_edge is not None:
            ways = self.map.edges[previous_edge]["successors"]
            if edge in ways and len(ways) > 1:
                done += 1  # through a decision junction
        spec = self.map.edges[edge]
        held = self._command if s < HOLD_M else "follow"
        if spec["length_m"] - s > self.announce_m or len(spec["successors"]) < 2:
            return self._decide(held, False, None), done
        if done >= len(turns):
            return self._decide(
                "follow", True, f"all {len(turns)} of the turns taken: stopped"
            ), done
        turn = turns[done]
        if turn not in spec["commands"].values():
            ways = ", ".join(sorted(spec["commands"].values()))
            return self._decide(
                "follow", True, f"no {turn} at the junction ahead ({ways}): stopped"
            ), done
        return self._decide(
            turn, False, f"{turn} at the junction ahead ({done + 1} of {len(turns)})"
        ), done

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

    def _moves(self, command: str) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[Any]]:
        """Where the belief at the edges' last frames goes under ``command`` (cached): each
        move's source frame, its destination and the share of the source's mass (at a decision,
        0.8 onto the branch the command chose; a dead end keeps its mass)."""
        if command not in self._moves_of:
            sources, targets, shares = [], [], []
            for last, firsts in self._ends:
                commands = self.map.edges[self.names[int(self._edge_of[last])]]["commands"]
                chosen = [
                    commands.get(self.names[int(self._edge_of[f])]) == command for f in firsts
                ]
                weights = np.array([1.0 if len(firsts) == 1 else 0.8 if c else 0.2 for c in chosen])
                sources += [last] * max(len(firsts), 1)
                targets += firsts or [last]
                shares += list(weights / weights.sum()) if firsts else [1.0]
            self._moves_of[command] = (
                np.asarray(sources, np.intp),
                np.asarray(targets, np.intp),
                np.asarray(shares, np.float64),
            )
        return self._moves_of[command]

    def _shift(self, belief: NDArray[np.float64], command: str) -> NDArray[np.float64]:
        """Belief one map frame on: along each edge, and at an edge's end onto its successors
        (at a decision, mostly onto the branch the last command chose)."""
        moved = cast(
            NDArray[np.float64], np.bincount(self._next, weights=belief, minlength=len(belief))
        )
        lasts = self._lasts
        moved[lasts] -= belief[lasts]  # the bincount put them back on themselves
        sources, targets, shares = self._moves(command)
        np.add.at(moved, targets, belief[sources] * shares)
        return moved

    def _route(self, edge: str) -> list[str] | None:
        """The map's path from ``edge`` to the goal's edge (None: none), cached: the map and its
        edges do not change while driving."""
        key = (edge, self.goal.edge)
        if key not in self._routes:
            try:
                self._routes[key] = self.map.path(*key)
            except ValueError:
                self._routes[key] = None
        return self._routes[key]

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
        route = self._route(edge)
        if route is None:  # it believes the car is in a dead end: nothing to choose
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
