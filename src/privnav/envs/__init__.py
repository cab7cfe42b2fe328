"""Gymnasium environments. Importing this module registers them:

* ``privnav/RoomLoop-v0``: the default furnished, richly textured room.
* ``privnav/RoomLoopPlain-v0``: the same loop in flat colours (the thesis's uniform scene).

>>> import gymnasium as gym
>>> import privnav.envs
>>> env = gym.make("privnav/RoomLoop-v0", hash="hline")
>>> env.observation_space.shape
(1, 64, 64)
>>> env.close()
"""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

from privnav.envs.rewards import REWARDS, donkey_reward, progress_reward
from privnav.envs.room_loop import RoomLoopConfig, RoomLoopEnv

ENV_IDS = ("privnav/RoomLoop-v0", "privnav/RoomLoopPlain-v0")

if ENV_IDS[0] not in registry:
    register(id=ENV_IDS[0], entry_point="privnav.envs.room_loop:RoomLoopEnv")
    register(
        id=ENV_IDS[1], entry_point="privnav.envs.room_loop:RoomLoopEnv", kwargs={"preset": "plain"}
    )

__all__ = [
    "ENV_IDS",
    "REWARDS",
    "RoomLoopConfig",
    "RoomLoopEnv",
    "donkey_reward",
    "progress_reward",
]
