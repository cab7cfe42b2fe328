"""The privileged expert that DAgger imitates, and probes of how well a policy imitates it: the
expert's own states in training or validation rooms, and the policy's error on them.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from privnav.training.train_config import TrainConfig

if TYPE_CHECKING:
    import gymnasium as gym


def expert(env: gym.Env[Any, Any], config: TrainConfig) -> Any:
    """The env's privileged expert (ground-truth pose, never the camera): a road network's route
    expert, else pure pursuit of the loop, at the run's lookahead and throttle."""
    from privnav.sim import PurePursuitDriver

    room = env.unwrapped
    if hasattr(room, "route_expert"):  # a road network: the expert drives the env's route
        return room.route_expert(config.dagger.expert_lookahead_m, config.dagger.expert_throttle)
    return PurePursuitDriver(
        room.track,  # type: ignore[attr-defined]
        room.scene_config.car,  # type: ignore[attr-defined]
        lookahead_m=config.dagger.expert_lookahead_m,
        throttle=config.dagger.expert_throttle,
    )


def action_mean(policy: Any, obs: Any) -> Any:
    """The policy's Gaussian mean (before clipping to the action bounds) for a batch."""
    return policy.get_distribution(obs).distribution.mean


def expert_states(
    config: TrainConfig, split: str, n_rooms: int, steps: int, seed: int
) -> tuple[NDArray[np.uint8], NDArray[np.float32]]:
    """``steps`` states the expert drives, an equal share in each of the first ``n_rooms`` rooms
    of ``split`` (from random starts), with its labels: what the student should do there.

    ``split="train"`` with ``config.rooms == 0`` drives the run's own room.
    """
    import gymnasium as gym

    from privnav.config import to_mapping
    from privnav.envs import RANDOM_ROOMS_ID, ROOM_LOOP_ID
    from privnav.sim.rooms import room_ids

    rooms: list[int | None]
    if split == "train" and not config.rooms:
        env = gym.make(ROOM_LOOP_ID, hash=config.hash, **to_mapping(config.env))
        rooms = [None]
    else:
        n = min(n_rooms, config.rooms) if split == "train" else n_rooms
        env = gym.make(
            RANDOM_ROOMS_ID,
            hash=config.hash,
            rooms=split,
            n_rooms=n,
            distribution=config.room_distribution if split == "train" else None,
            cache_size=n,
            **to_mapping(config.env),
        )
        rooms = list(room_ids(split, n))  # type: ignore[arg-type]
    obs_list: list[NDArray[np.uint8]] = []
    labels: list[NDArray[np.float32]] = []
    per_room = math.ceil(steps / len(rooms))
    try:
        for index, room in enumerate(rooms):
            options = {} if room is None else {"room": room}
            obs, info = env.reset(seed=seed + index, options=options)
            driver = expert(env, config)
            for _ in range(min(per_room, steps - len(obs_list))):
                label = driver.act(info["pos"], info["yaw"])
                obs_list.append(obs)
                labels.append(label)
                obs, _, terminated, truncated, info = env.step(label)
                if terminated or truncated:
                    obs, info = env.reset(options=options)
                    driver = expert(env, config)
    finally:
        env.close()
    return np.stack(obs_list), np.asarray(labels, np.float32)


def probe_loss(policy: Any, probe: tuple[NDArray[np.uint8], NDArray[np.float32]]) -> float:
    """The policy's mean squared error (action mean against the expert's labels, in the
    policy's own action space) on a probe."""
    import torch

    from privnav.training.policies import policy_targets

    obs, labels = probe
    labels = policy_targets(policy, labels)
    with torch.no_grad():
        losses = [
            float(
                torch.nn.functional.mse_loss(
                    action_mean(policy, torch.as_tensor(obs[i : i + 512])),
                    torch.as_tensor(labels[i : i + 512]),
                    reduction="sum",
                )
            )
            for i in range(0, len(obs), 512)
        ]
    return sum(losses) / (2 * len(obs))  # mean over both action dimensions, as the loss


__all__ = ["action_mean", "expert", "expert_states", "probe_loss"]
