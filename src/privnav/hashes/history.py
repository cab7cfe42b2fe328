"""The last few hashes of a camera, sent together: a short history for the policy.

A camera that keeps its last ``k`` hashes holds ``k`` times its counters (one bank per hash) and
sends them oldest first, stacked along the channel axis; nothing but hashes is kept. The first
hash of an episode fills every slot, so the stack always has ``k`` of them.
"""

from __future__ import annotations

from collections import deque

import numpy as np
from numpy.typing import NDArray


class HashHistory:
    """The last ``k`` hashes ``(C, H, W)`` as one ``(k * C, H, W)`` array, oldest first.

    >>> history = HashHistory(3)
    >>> history.start(np.zeros((1, 2, 2), np.uint8)).shape
    (3, 2, 2)
    >>> history.push(np.ones((1, 2, 2), np.uint8))[:, 0, 0].tolist()
    [0, 0, 1]
    """

    def __init__(self, k: int) -> None:
        if isinstance(k, bool) or not isinstance(k, int) or k < 1:
            raise ValueError(f"HashHistory: k (frame_stack) must be an int >= 1; got {k!r}")
        self.k = k
        self._hashes: deque[NDArray[np.uint8]] = deque(maxlen=k)

    def start(self, observation: NDArray[np.uint8]) -> NDArray[np.uint8]:
        """A new episode: ``observation`` in every slot."""
        self._hashes.clear()
        self._hashes.extend([observation] * self.k)
        return self._stacked()

    def push(self, observation: NDArray[np.uint8]) -> NDArray[np.uint8]:
        """The next hash in, the oldest out (starts the history if it is empty)."""
        if not self._hashes:
            return self.start(observation)
        self._hashes.append(observation)
        return self._stacked()

    def _stacked(self) -> NDArray[np.uint8]:
        return self._hashes[0] if self.k == 1 else np.concatenate(self._hashes, axis=0)


__all__ = ["HashHistory"]
