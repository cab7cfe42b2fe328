"""Are junction approaches curvier than the lane control's stretches? The heading change over
each trial's 4 m (the junction trials: the last 3-4 m of the incoming edge; the lane control:
its 4 m mid-edge), by outcome. Geometry only.

    MUJOCO_GL=egl python docs/results/navigation/v6/turns.py DIR [DIR ...] > turns.txt
"""

from __future__ import annotations

import collections
import json
import math
import sys
from pathlib import Path

import numpy as np

from privnav.navigation import make_network_env

networks: dict[int, object] = {}


def network(room: int):
    if room not in networks:
        env = make_network_env(None, {"room": room})
        networks[room] = env.unwrapped.network
        env.close()
    return networks[room]


def turn_deg(edge, s0: float, s1: float) -> float:
    j0, j1 = np.searchsorted(edge.s_m, [max(s0, 0.0), min(s1, edge.length_m - 1e-6)])
    headings = np.unwrap(edge.headings[j0 : j1 + 1])
    return math.degrees(abs(headings[-1] - headings[0])) if len(headings) > 1 else 0.0


for folder in map(Path, sys.argv[1:]):
    out = collections.defaultdict(list)
    for line in (folder / "junctions.jsonl").read_text().splitlines():
        t = json.loads(line)
        if "untaped" in t:
            continue
        edge = network(t["room"]).edges[t["edge"]]
        turn = turn_deg(edge, edge.length_m - t["before_m"], edge.length_m)
        out[("junction approach", t["taken"] is None)].append(turn)
    for line in (folder / "lane.jsonl").read_text().splitlines():
        t = json.loads(line)
        edge = network(t["room"]).edges[t["edge"]]
        out[("mid-edge", t["lost"])].append(turn_deg(edge, t["start_s_m"], t["start_s_m"] + 4))
    for (where, lost), turns in sorted(out.items()):
        print(
            f"{folder} {where:17} {'lost' if lost else 'kept'} {len(turns):3}: heading change over "
            f"the stretch median {np.median(turns):.0f} deg, mean {np.mean(turns):.0f}"
        )
