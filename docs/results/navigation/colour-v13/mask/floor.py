"""The masking ablation's floor in a dock room: taped, and with the loop untaped past the junction.

    python docs/results/navigation/colour-v13/mask/floor.py [OUT.png]

Test room 2000006 (a dock), its floor texture (8 x 6 m, 60 px/m) drawn twice side by side: as
the room is, and with ``untaped_edges=("loop",)``, which since a3ca8a3 takes the loop's tape off
only over its first ``UNTAPED_HEAD_M`` past the junction (before, all of it).
"""

from __future__ import annotations

import dataclasses
import sys

import numpy as np
from PIL import Image

from privnav.sim.rooms import RoomDistribution, random_scene
from privnav.sim.scene import make_scene
from privnav.sim.textures import floor_texture
from privnav.sim.track import Track

ROOM = 2_000_006


def main(out: str = "docs/images/dock-untaped.png") -> None:
    scene = random_scene(
        ROOM, make_scene("default"), RoomDistribution(networks=("chord", "dock", "eight"))
    )
    images = []
    for untaped in ((), ("loop",)):
        track = Track(dataclasses.replace(scene.track, untaped_edges=untaped))
        images.append(floor_texture(np.random.default_rng(0), track, (8.0, 6.0), 60, 0.3))
    Image.fromarray(np.hstack(images)).save(out)
    print(f"{out}: room {ROOM} ({scene.track.network}), taped | loop untaped past the junction")


if __name__ == "__main__":
    main(*sys.argv[1:])
