"""Where the junction trials told a branch off the loop lost the lane: toward the told side or
away, and how far before the junction.

    MUJOCO_GL=egl python docs/results/navigation/colour-v11/early.py JUNCTIONS.jsonl [...]

For each trial told a left or right branch that leaves the loop (the chord, the dock's spur)
and lost the lane before the branch taken was known: the distance from where it ended to the
junction (the incoming edge's length less ``end_s_m``; past the end when it ended on another
edge), and the side it left by (the cross-track error's sign, +: left) against the command's.
Geometry only (the room's network, no driving).
"""

from __future__ import annotations

import collections
import json
import sys
from pathlib import Path

from privnav.navigation import make_network_env

networks: dict[int, object] = {}


def edge_length(room: int, edge: str) -> float:
    if room not in networks:
        env = make_network_env(None, {"room": room})
        networks[room] = env.unwrapped.network
        env.close()
    return networks[room].edges[edge].length_m  # type: ignore[attr-defined]


for path in map(Path, sys.argv[1:]):
    cells: collections.Counter[str] = collections.Counter()
    for line in path.read_text().splitlines():
        t = json.loads(line)
        if t["intended"].startswith(("loop", "lobe")) or t["command"] not in ("left", "right"):
            continue
        cells["told"] += 1
        if t["taken"] is not None:
            continue
        cells["lost"] += 1
        if "end_cte_m" not in t:  # (earlier trial files did not record where they ended)
            cells["where not recorded"] += 1
            continue
        toward = (t["end_cte_m"] > 0) == (t["command"] == "left")
        if t["end_edge"] != t["edge"]:
            where = "past the junction"
        else:
            before = edge_length(t["room"], t["edge"]) - t["end_s_m"]
            where = "> 0.6 m before" if before > 0.6 else "0-0.6 m before"
        cells[f"{'toward' if toward else 'away from'} the told side, {where}"] += 1
    told, lost = cells.pop("told"), cells.pop("lost")
    parts = ", ".join(f"{k} {v}" for k, v in sorted(cells.items()))
    print(f"{path}: told a branch off the loop {told}, lane lost before it {lost}: {parts}")
