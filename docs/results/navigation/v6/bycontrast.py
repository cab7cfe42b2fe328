"""The junction trials split by how faint the room's edge tape is in grey: the luma difference of
tape and floor (the room's colours, before light and texture) below 45 or not. The threshold
was read off validation rooms after the trials (contrast-val.txt), not chosen beforehand.

    MUJOCO_GL=egl python docs/results/navigation/v6/bycontrast.py JUNCTIONS.jsonl [...]
"""

from __future__ import annotations

import collections
import json
import sys
from pathlib import Path

from privnav.navigation import make_network_env

FAINT = 45.0
contrasts: dict[int, float] = {}


def luma(rgb) -> float:
    return 0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2]


def contrast(room: int) -> float:
    if room not in contrasts:
        env = make_network_env(None, {"room": room})
        scene = env.unwrapped.scene_config
        env.close()
        contrasts[room] = abs(luma(scene.tape_edge_rgb) - luma(scene.floor_rgb))
    return contrasts[room]


for name in sys.argv[1:]:
    cells: dict[tuple[str, str], list[int]] = collections.defaultdict(lambda: [0, 0, 0])
    for line in Path(name).read_text().splitlines():
        t = json.loads(line)
        if "untaped" in t:
            continue
        version = t["driver"].split("/")[-1].rsplit("-s", 1)[0]
        tape = (
            f"faint (<{FAINT:.0f})" if contrast(t["room"]) < FAINT else f"visible (>={FAINT:.0f})"
        )
        cell = cells[(version, tape)]
        cell[0] += 1
        cell[1] += t["taken"] is not None
        cell[2] += t["taken"] == t["intended"]
    for (version, tape), (n, reached, told) in sorted(cells.items()):
        print(
            f"{name} {version} {tape}: {n} trials, lane lost before the branch {n - reached}, "
            f"told branch taken / reached {told}/{reached}"
        )
