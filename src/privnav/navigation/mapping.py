"""Making a map in the simulator: the privileged expert drives every edge (and side passes and
branch approaches), the camera's hashes kept, never a frame."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.navigation.map import NetworkMap, Place
from privnav.sim.network import COMMANDS, HOLD_M

NEAR_M = 0.6
"""Furniture names a place where its footprint comes this close to an edge's centreline [m]."""
TAIL_M = 2.0
"""A map keeps the expert's steering toward every branch of a decision over this much of the
edge before it [m] (more than :data:`~privnav.sim.network.ANNOUNCE_M`: the whole approach a
command is given in)."""
SETTLE_M = 1.5
"""... driving it from this much further back: a car set down on the centreline steers less
than the mapping drive's at the same place for its first ~0.5 m."""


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


def _expert_pass(
    env: Any,
    room: Mapping[str, Any],
    lookahead_m: float,
    throttle: float,
    k: int,
    route: list[str],
    start_m: float,
    offset_m: float = 0.0,
) -> tuple[list[Any], list[float], list[float]]:
    """The expert along ``route`` from ``start_m`` on its first edge (``offset_m`` beside the
    centreline) until past its junction: each frame's hash, metres along the edge and steering."""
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


def _branch_steering(
    network: Any,
    frames: dict[str, NDArray[np.intp]],
    s_all: NDArray[np.float64],
    steer_all: NDArray[np.float32],
    drive: Callable[..., tuple[list[Any], list[float], list[float]]],
) -> NDArray[np.float32]:
    """Per map frame and command, the expert's steering: the drive's own, but over the last
    :data:`TAIL_M` of a decision edge toward the branch each command names (driven again) and
    over each branch's first :data:`~privnav.sim.network.HOLD_M` as on the commanded branch."""
    names = list(frames)
    columns = [np.repeat(steer_all[frames[name], None], len(COMMANDS), 1) for name in names]
    for k, name in enumerate(names):
        junction = network.junctions.get(name)
        if junction is None or not junction.is_decision:
            continue
        edge = network.edges[name]
        on = frames[name]
        tail = s_all[on] >= edge.length_m - TAIL_M
        for successor, command in junction.commands.items():
            column = COMMANDS.index(command)
            if successor != edge.successors[0]:  # the mapping drive went the first way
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
    return np.concatenate(columns)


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
        drive = functools.partial(_expert_pass, env, room, lookahead_m, throttle)
        # each edge is mapped on into its first successor (the loop's continuation)
        routes = {n: [n, *network.edges[n].successors[:1]] for n in names}
        hashes, edge_index, s_m, steering = [], [], [], []
        for k, name in enumerate(names):
            edge_hashes, edge_s, edge_steering = drive(k, routes[name], 0.0)
            hashes += edge_hashes
            edge_index += [k] * len(edge_hashes)
            s_m += edge_s
            steering += edge_steering
        s_all, steer_all = np.asarray(s_m), np.asarray(steering, np.float32)
        frames = {name: np.flatnonzero(np.asarray(edge_index) == k) for k, name in enumerate(names)}
        branch_steering = _branch_steering(network, frames, s_all, steer_all, drive)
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
            branch_steering=branch_steering,
            side_m=side_m,
            side_hashes=side_hashes if side_m else None,
        )
    finally:
        env.close()


# -- the navigator ---------------------------------------------------------------------------
