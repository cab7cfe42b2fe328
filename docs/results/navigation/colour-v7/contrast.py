"""How faint the training rooms' edge tape is, under the palettes and with tape of any hue: the
difference of tape and floor (the room's colours, before light and texture) in luma,
red-green and blue-yellow, over the 32 training rooms of the navigation configs.

    python docs/results/navigation/colour-v7/contrast.py
"""

from __future__ import annotations

import numpy as np

from privnav.sim.rooms import RoomDistribution, random_scene


def planes(rgb) -> np.ndarray:
    r, g, b = np.asarray(rgb, float)
    return np.array([0.299 * r + 0.587 * g + 0.114 * b, r - g, b - (r + g) / 2])


for mode in ("palette", "any"):
    dist = RoomDistribution(networks=("chord", "dock", "eight"), tape_colours=mode)
    rooms = [random_scene(room, dist=dist) for room in range(32)]
    diff = np.array([np.abs(planes(r.tape_edge_rgb) - planes(r.floor_rgb)) for r in rooms])
    print(
        f"{mode}: luma within 45 in {(diff[:, 0] < 45).sum()}/32 rooms, all three planes within 45"
        f" in {(diff < 45).all(1).sum()}/32; median luma difference {np.median(diff[:, 0]):.1f},"
        f" median largest-plane difference {np.median(diff.max(1)):.1f}"
    )
