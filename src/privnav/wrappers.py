"""Observation wrappers: put any image env behind a privacy-preserving hash."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from privnav.hashes import ImageHash, make_hash, to_grey


class HashObservation(
    gym.ObservationWrapper[NDArray[np.uint8], Any, NDArray[np.uint8]],
    gym.utils.RecordConstructorArgs,
):
    """Replace an image observation by its hash, ``uint8 (C, H', W')`` channel-first.

    Accepts uint8 ``Box`` observation spaces of shape ``(H, W)``, ``(H, W, 1)``, ``(H, W, 3)``,
    ``(1, H, W)`` or ``(3, H, W)``; colour is converted to grey with ITU-R 601 weights. The
    wrapped env's frames are hashed and dropped: only the hash is returned.

    Args:
        env: an env with an image observation space.
        hash: a hash spec (see :func:`privnav.hashes.make_hash`) or an ``ImageHash``.

    Raises:
        TypeError: the observation space is not a uint8 ``Box``.
        ValueError: its shape is not one of the accepted image shapes.

    >>> import gymnasium as gym
    >>> env = HashObservation(gym.make("CarRacing-v3"), "hline")  # doctest: +SKIP
    >>> env.observation_space.shape  # doctest: +SKIP
    (1, 64, 64)
    """

    def __init__(self, env: gym.Env[Any, Any], hash: str | Mapping[str, Any] | ImageHash) -> None:
        image_hash = make_hash(hash)
        gym.utils.RecordConstructorArgs.__init__(self, hash=image_hash.spec)
        gym.ObservationWrapper.__init__(self, env)
        space = env.observation_space
        if not isinstance(space, spaces.Box) or space.dtype != np.uint8:
            raise TypeError(
                f"HashObservation: the observation space must be a uint8 Box image; got {space!r}"
            )
        shape = space.shape
        if len(shape) == 2:
            self._channel_axis: int | None = None
            height, width = shape
        elif len(shape) == 3 and shape[2] in (1, 3):
            self._channel_axis = 2
            height, width = shape[:2]
        elif len(shape) == 3 and shape[0] in (1, 3):
            self._channel_axis = 0
            height, width = shape[1:]
        else:
            raise ValueError(
                "HashObservation: the observation shape must be (H, W), (H, W, 1), (H, W, 3), "
                f"(1, H, W) or (3, H, W); got {shape}"
            )
        channels = 1 if self._channel_axis is None else shape[self._channel_axis]
        if image_hash.reads_colour and channels != 3:
            raise ValueError(
                f"HashObservation: hash {image_hash.spec} reads colour (colour=1), so the "
                f"observation must be an RGB image (H, W, 3) or (3, H, W); got {shape}"
            )
        self.hash = image_hash
        self.frame_shape = (height, width)
        self.observation_space = self.hash.observation_space(height, width)  # type: ignore[assignment]

    def observation(self, observation: NDArray[np.uint8]) -> NDArray[np.uint8]:
        frame = np.asarray(observation)
        if self._channel_axis == 0:
            frame = np.moveaxis(frame, 0, -1)
        if self.hash.reads_colour:
            return self.hash.encode(frame)
        return self.hash.encode(to_grey(frame, "HashObservation"))
