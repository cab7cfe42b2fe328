"""Is the lane lost where the tape is faint in grey? Per validation room: the grey contrast of
the edge tape on the floor (ITU-R 601 luma of the room's colours, before light and texture),
beside the share of junction trials and lane-control stretches lost (all seeds in DIR).

    MUJOCO_GL=egl python docs/results/navigation/v6/contrast.py DIR > contrast.txt
"""

from __future__ import annotations

import collections
import json
import sys
from pathlib import Path

import numpy as np

from privnav.navigation import make_network_env


def luma(rgb) -> float:
    r, g, b = rgb
    return 0.299 * r + 0.587 * g + 0.114 * b


folder = Path(sys.argv[1])
lost: dict[int, list[int]] = collections.defaultdict(lambda: [0, 0, 0, 0])
for line in (folder / "junctions.jsonl").read_text().splitlines():
    t = json.loads(line)
    if "untaped" not in t:
        lost[t["room"]][0] += t["taken"] is None
        lost[t["room"]][1] += 1
for line in (folder / "lane.jsonl").read_text().splitlines():
    t = json.loads(line)
    lost[t["room"]][2] += t["lost"]
    lost[t["room"]][3] += 1
rows = []
for room in sorted(lost):
    env = make_network_env(None, {"room": room})
    scene = env.unwrapped.scene_config
    env.close()
    contrast = abs(luma(scene.tape_edge_rgb) - luma(scene.floor_rgb))
    j, nj, m, nm = lost[room]
    rows.append((contrast, (j + m) / max(nj + nm, 1)))
    print(
        f"room {room}: floor {scene.floor_rgb} tape {scene.tape_edge_rgb} grey contrast "
        f"{contrast:5.1f}; junction trials lost {j}/{nj}, lane control lost {m}/{nm}"
    )
c, share = np.array(rows).T
print(
    f"Spearman rank correlation, contrast against the share lost: {np.corrcoef(np.argsort(np.argsort(c)), np.argsort(np.argsort(share)))[0, 1]:+.2f} over {len(rows)} rooms"
)
