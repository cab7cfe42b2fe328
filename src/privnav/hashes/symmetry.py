"""Can a hash tell left from right? Mirror tests on frames."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.hashes.base import ImageHash


def mirror_identical_fraction(
    image_hash: ImageHash | str | Mapping[str, Any], greys: NDArray[np.uint8]
) -> float:
    """Fraction of frames whose encoding equals that of their left-right mirror image.

    1.0 means the hash cannot tell a scene from its mirror: a policy on it cannot read the turn
    direction from the lane and must find it in room-specific content. Raw frames give 0 unless
    the frames are symmetric.

    Args:
        image_hash: a hash or its spec.
        greys: uint8 ``(B, H, W)`` frames, or RGB ``(B, H, W, 3)`` (a grey hash takes their
            luma; a colour hash needs them).

    >>> import numpy as np
    >>> frames = np.random.default_rng(0).integers(0, 256, (4, 120, 160), dtype=np.uint8)
    >>> mirror_identical_fraction("hline", frames), mirror_identical_fraction("hvline:regions=2", frames)
    (1.0, 0.0)
    """
    from privnav.hashes import make_hash

    h = make_hash(image_hash)
    plain = h.encode_batch(greys)
    mirrored = h.encode_batch(np.ascontiguousarray(greys[:, :, ::-1]))
    same = np.all(plain.reshape(len(greys), -1) == mirrored.reshape(len(greys), -1), axis=1)
    return float(np.mean(same))
