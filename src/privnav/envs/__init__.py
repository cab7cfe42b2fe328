"""Gymnasium environments. Importing this module registers them:

* ``privnav/RoomLoop-v0``: the default furnished, richly textured room.
* ``privnav/RoomLoopPlain-v0``: the same loop in flat colours (the thesis's uniform scene).
* ``privnav/RandomRooms-v0``: a room drawn per episode from a train / val / test split.
* ``privnav/RoadNetwork-v0``: a taped road network with junctions and a command per junction
  (:mod:`privnav.envs.road_network`); ``privnav/RandomNetworks-v0``: the same in rooms of a split.

Registration names entry points by string and the env classes load on first use, so importing
this package (for :class:`RoomLoopConfig`, say) does not load MuJoCo.

>>> import gymnasium as gym
>>> import privnav.envs
>>> env = gym.make("privnav/RoomLoop-v0", hash="hline")
>>> env.observation_space.shape
(1, 64, 64)
>>> env.close()
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from gymnasium.envs.registration import register, registry

from privnav.envs.config import (
    ENV_IDS,
    RANDOM_NETWORKS_ID,
    RANDOM_ROOMS_ID,
    ROAD_NETWORK_ID,
    ROOM_LOOP_ID,
    ROOM_LOOP_PLAIN_ID,
    RoomLoopConfig,
)
from privnav.envs.rewards import REWARDS, Reward, donkey_reward, progress_reward

if TYPE_CHECKING:
    from privnav.envs.random_rooms import RandomRoomsEnv
    from privnav.envs.room_loop import RoomLoopEnv

_LAZY = {
    "RoomLoopEnv": "privnav.envs.room_loop",
    "RandomRoomsEnv": "privnav.envs.random_rooms",
    "RoadNetworkEnv": "privnav.envs.road_network",
    "RandomNetworksEnv": "privnav.envs.road_network",
}

if ROOM_LOOP_ID not in registry:
    register(id=ROOM_LOOP_ID, entry_point="privnav.envs.room_loop:RoomLoopEnv")
    register(
        id=ROOM_LOOP_PLAIN_ID,
        entry_point="privnav.envs.room_loop:RoomLoopEnv",
        kwargs={"preset": "plain"},
    )
    register(id=RANDOM_ROOMS_ID, entry_point="privnav.envs.random_rooms:RandomRoomsEnv")
    register(id=ROAD_NETWORK_ID, entry_point="privnav.envs.road_network:RoadNetworkEnv")
    register(id=RANDOM_NETWORKS_ID, entry_point="privnav.envs.road_network:RandomNetworksEnv")


def __getattr__(name: str) -> Any:
    """The env classes, imported on first use (they bring MuJoCo)."""
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "ENV_IDS",
    "RANDOM_NETWORKS_ID",
    "RANDOM_ROOMS_ID",
    "REWARDS",
    "ROAD_NETWORK_ID",
    "ROOM_LOOP_ID",
    "ROOM_LOOP_PLAIN_ID",
    "RandomNetworksEnv",
    "RandomRoomsEnv",
    "Reward",
    "RoadNetworkEnv",
    "RoomLoopConfig",
    "RoomLoopEnv",
    "donkey_reward",
    "progress_reward",
]
