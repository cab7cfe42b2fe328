"""What drives an evaluation attempt: a :data:`Policy` maps (observation, info) to an action.
A trained model sees only the observation; the privileged expert reads the ground-truth pose
in ``info`` (a reference, never a result).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from privnav.envs.config import RoomLoopConfig

if TYPE_CHECKING:
    import gymnasium as gym

Policy = Callable[[NDArray[np.uint8], dict[str, Any]], NDArray[np.float32]]
"""(observation, info) -> action."""


def one_thread() -> None:
    """Drive on one torch thread: a policy acts on one observation at a time, too little work
    to share, and two threads on a machine whose cores are busy wait on each other (the CIFAR
    CNN on a 16x16 hash: 0.5-0.7 ms a frame on one thread, 15-17 ms on two, with three trainings
    beside it on the 2 cores)."""
    import torch

    torch.set_num_threads(1)


def model_policy(model: Any) -> Policy:
    """A deterministic policy from an SB3 model: it sees only the observation."""

    def act(observation: NDArray[np.uint8], info: dict[str, Any]) -> NDArray[np.float32]:
        action, _ = model.predict(observation, deterministic=True)
        return np.asarray(action, dtype=np.float32)

    return act


class ExpertPolicy:
    """The privileged pure-pursuit expert, on the ground-truth pose in ``info``.

    It needs the loop it drives: :func:`drive_attempt` calls :meth:`on_reset` after each reset,
    so the same expert drives rooms that change per episode (``privnav/RandomRooms-v0``).
    """

    def __init__(self, env_config: RoomLoopConfig | None = None, **kwargs: Any) -> None:
        from privnav.sim import PurePursuitDriver, Track

        self.kwargs = kwargs
        self.driver: Any = None
        if env_config is not None:
            scene = env_config.scene_config()
            self.driver = PurePursuitDriver(Track(scene.track), scene.car, **kwargs)

    def on_reset(self, env: gym.Env[Any, Any]) -> None:
        from privnav.sim import PurePursuitDriver

        room = env.unwrapped
        self.driver = PurePursuitDriver(room.track, room.scene_config.car, **self.kwargs)  # type: ignore[attr-defined]

    def __call__(self, observation: NDArray[np.uint8], info: dict[str, Any]) -> NDArray[np.float32]:
        if self.driver is None:
            raise RuntimeError("ExpertPolicy: no track yet; give an env_config or call on_reset")
        return self.driver.act(info["pos"], info["yaw"])


def expert_policy(env_config: RoomLoopConfig, **kwargs: Any) -> Policy:
    """The privileged pure-pursuit expert for the room of ``env_config``."""
    return ExpertPolicy(env_config, **kwargs)


__all__ = ["ExpertPolicy", "Policy", "expert_policy", "model_policy", "one_thread"]
