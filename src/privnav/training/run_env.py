"""The env a training run drives, built from its :class:`~privnav.training.train_config.TrainConfig`.

The trainers (:mod:`privnav.training.train`, :mod:`privnav.training.dagger`), the evaluator and the deployment
export all build a run's env or ask for its observation shape here, so none of them imports
another to do it.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym

from privnav.config import to_mapping
from privnav.envs import (
    RANDOM_NETWORKS_ID,
    RANDOM_ROOMS_ID,
    ROAD_NETWORK_ID,
    ROOM_LOOP_ID,
    RoomLoopConfig,
)
from privnav.hashes import ImageHash, make_hash
from privnav.training.train_config import TrainConfig

TRAIN_ROOMS_CACHE = 16
"""Compiled rooms each training env keeps (a new one costs ~0.5-1 s to build, a kept one
~80 MB)."""


def make_room_env(
    hash: str | ImageHash | None,
    env_config: RoomLoopConfig,
    monitor_file: Path | None = None,
    rooms: int = 0,
    distribution: Mapping[str, Any] | None = None,
    task: str = "loop",
) -> gym.Env[Any, Any]:
    """The training env in an SB3 ``Monitor``: ``privnav/RoomLoop-v0`` with this hash and task,
    or with ``rooms`` > 0 ``privnav/RandomRooms-v0`` on that many rooms of the train split
    (drawn from ``distribution``'s ranges, :class:`~privnav.sim.rooms.RoomDistribution`);
    ``task="network"``: ``privnav/RoadNetwork-v0`` and ``privnav/RandomNetworks-v0``."""
    from stable_baselines3.common.monitor import Monitor

    network = task == "network"
    if rooms:
        env = gym.make(
            RANDOM_NETWORKS_ID if network else RANDOM_ROOMS_ID,
            hash=hash,
            rooms="train",
            n_rooms=rooms,
            distribution=distribution,
            cache_size=min(rooms, TRAIN_ROOMS_CACHE),
            **to_mapping(env_config),
        )
    else:
        env = gym.make(
            ROAD_NETWORK_ID if network else ROOM_LOOP_ID, hash=hash, **to_mapping(env_config)
        )
    return Monitor(
        env,
        filename=str(monitor_file) if monitor_file else None,
        info_keywords=("laps", "progress"),
        override_existing=False,
    )


def make_env(config: TrainConfig, monitor_file: Path | None = None) -> gym.Env[Any, Any]:
    """The run's env: privnav's room, or ``config.env_id`` behind ``HashObservation``."""
    if config.is_room_loop:
        return make_room_env(
            config.hash,
            config.env,
            monitor_file,
            config.rooms,
            config.room_distribution,
            config.task,
        )
    from stable_baselines3.common.monitor import Monitor

    from privnav.wrappers import HashObservation

    try:
        env = gym.make(config.env_id, **config.env_kwargs)
    except gym.error.Error as error:
        raise ValueError(f"TrainConfig: cannot make env_id={config.env_id!r}: {error}") from None
    return Monitor(
        HashObservation(env, make_hash(config.hash)),
        filename=str(monitor_file) if monitor_file else None,
        override_existing=False,
    )


def observation_shape(config: TrainConfig) -> tuple[int, int, int]:
    """``(C, H, W)`` of the run's policy input: the hash of its camera's frames, ``frame_stack``
    of them along the channels (for privnav's room, computed from the config alone; for another
    env, read from the env once made)."""
    if config.is_room_loop:
        camera = config.env.scene_config().camera
        channels, height, width = make_hash(config.hash).output_shape(
            camera.height_px, camera.width_px
        )
        return channels * config.env.frame_stack, height, width
    env = make_env(config)
    shape = env.observation_space.shape
    env.close()
    return (int(shape[0]), int(shape[1]), int(shape[2]))  # type: ignore[index]


__all__ = ["TRAIN_ROOMS_CACHE", "make_env", "make_room_env", "observation_shape"]
