"""Gymnasium environments. Importing this module registers them:

* ``privnav/RoomLoop-v0``: the default furnished, richly textured room.
* ``privnav/RoomLoopPlain-v0``: the same loop in flat colours (the thesis's uniform scene).
* ``privnav/RandomRooms-v0``: a room drawn per episode from a train / val / test split.

>>> import gymnasium as gym
>>> import privnav.envs
>>> env = gym.make("privnav/RoomLoop-v0", hash="hline")
>>> env.observation_space.shape
(1, 64, 64)
>>> env.close()
"""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

from privnav.envs.random_rooms import RandomRoomsEnv
from privnav.envs.rewards import REWARDS, Reward, donkey_reward, progress_reward
from privnav.envs.room_loop import RoomLoopConfig, RoomLoopEnv

ROOM_LOOP_ID = "privnav/RoomLoop-v0"
"""The id every privnav training and evaluation env is made from."""
ROOM_LOOP_PLAIN_ID = "privnav/RoomLoopPlain-v0"
RANDOM_ROOMS_ID = "privnav/RandomRooms-v0"
"""A room drawn per episode from a split: ``rooms="train" | "val" | "test"``."""
ENV_IDS = (ROOM_LOOP_ID, ROOM_LOOP_PLAIN_ID, RANDOM_ROOMS_ID)

if ROOM_LOOP_ID not in registry:
    register(id=ROOM_LOOP_ID, entry_point="privnav.envs.room_loop:RoomLoopEnv")
    register(
        id=ROOM_LOOP_PLAIN_ID,
        entry_point="privnav.envs.room_loop:RoomLoopEnv",
        kwargs={"preset": "plain"},
    )
    register(id=RANDOM_ROOMS_ID, entry_point="privnav.envs.random_rooms:RandomRoomsEnv")

__all__ = [
    "ENV_IDS",
    "RANDOM_ROOMS_ID",
    "REWARDS",
    "ROOM_LOOP_ID",
    "ROOM_LOOP_PLAIN_ID",
    "RandomRoomsEnv",
    "Reward",
    "RoomLoopConfig",
    "RoomLoopEnv",
    "donkey_reward",
    "progress_reward",
]
