"""Which way v4 leaves the lane at a junction, against the branch it was told.

    MUJOCO_GL=egl python docs/results/navigation/v4/side.py > docs/results/navigation/v4/side.txt

Reads the junction trials that record where they ended (``end_edge``, ``end_s_m``,
``end_cte_m``: seed 2's validation trials in ``val/junctions.jsonl`` and the three seeds' test
trials in ``junctions.jsonl``). For each trial that lost the lane before the branch taken was
known, the told branch's side is the sign of its lateral offset from the other branch 2 m past
the junction (measured from the incoming edge, +: left), and the side the car left by is the sign
of its cross-track error at the end (+: left of the lane). Geometry only: no driving.
"""

from __future__ import annotations

import collections
import json
from pathlib import Path

import numpy as np

from privnav.navigation import make_network_env

HERE = Path(__file__).parent
networks: dict[int, object] = {}


def network(room: int):
    if room not in networks:
        env = make_network_env(None, {"room": room})
        networks[room] = env.unwrapped.network
        env.close()
    return networks[room]


def sides(room: int, edge: str) -> dict[str, float]:
    """Each successor's lateral offset 2 m past the end of ``edge`` [m, + left]."""
    net = network(room)
    incoming = net.edges[edge]
    out = {}
    for name in incoming.successors:
        successor = net.edges[name]
        x, y, _ = successor.pose_at(min(2.0, successor.length_m), 0.0)
        out[name] = incoming.project(x, y, near_s_m=incoming.length_m).cte_m
    return out


for name in ("val/junctions.jsonl", "junctions.jsonl"):
    rows = [json.loads(line) for line in (HERE / name).read_text().splitlines()]
    rows = [r for r in rows if "v4" in r["driver"] and "end_edge" in r]
    counts: collections.Counter[tuple[str, str]] = collections.Counter()
    for r in rows:
        if r["taken"] is not None:
            continue
        offsets = sides(r["room"], r["edge"])
        (other,) = [n for n in offsets if n != r["intended"]]
        told_side = np.sign(offsets[r["intended"]] - offsets[other])
        length = network(r["room"]).edges[r["edge"]].length_m
        where = (
            f"{length - r['end_s_m']:.2f} m before"
            if r["end_edge"] == r["edge"] and length - r["end_s_m"] < 3
            else f"on {r['end_edge']} at {r['end_s_m']:.2f} m"
        )
        toward = np.sign(r["end_cte_m"]) == told_side
        counts[("before the junction" if "before" in where else "past it", toward)] += 1
        print(
            f"{name:20} {r['driver'][-2:]} room {r['room']} {r['edge']:>6} told {r['command']:8} "
            f"({r['intended']}, {'left' if told_side > 0 else 'right'} of {other}): ended {where}, "
            f"cte {r['end_cte_m']:+.3f} -> {'toward' if toward else 'away from'} the told side"
        )
    total = sum(counts.values())
    toward = sum(v for (_, t), v in counts.items() if t)
    print(f"{name}: {toward}/{total} lost the lane toward the told branch's side;", end=" ")
    print(", ".join(f"{w} {'toward' if t else 'away'} {v}" for (w, t), v in sorted(counts.items())))
