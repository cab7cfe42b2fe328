"""Where the lane is lost away from junctions: the curvature where such routes ended, against
the curvature along the whole networks.

    python docs/results/navigation/ensemble/curves.py ROUTES.jsonl [RUN]

For the test routes whose first failure reason is "lane lost elsewhere"
(``colour-v6/routefail.py``), the path's curvature (|d heading / ds| over 0.2 m) at the point
where the route ended (the env ends a drive 0.4 m off the lane, so near where it was lost),
against the curvature every 0.1 m along every edge of the same rooms. RUN gives the hash and
room settings (default: runs/nav/colour-v15-s0).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from privnav.config import to_mapping
from privnav.navigation import make_network_env, reset_options
from privnav.runs import load_run_config

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "colour-v6"))
from routefail import reason  # docs/results/navigation/colour-v6/routefail.py


def curvature(edge, s: float, ds: float = 0.1) -> float:
    a, b = edge.pose_at(max(0.0, s - ds)), edge.pose_at(min(edge.length_m, s + ds))
    turn = (b[2] - a[2] + np.pi) % (2 * np.pi) - np.pi
    return abs(turn) / (2 * ds)


rows = [json.loads(line) for line in open(sys.argv[1])]
rows = [r for r in rows if r["split"] == "test"]
config = load_run_config(sys.argv[2] if len(sys.argv) > 2 else "runs/nav/colour-v15-s0")
base = to_mapping(config.env)
everywhere, lost = [], []
for room_id in sorted({r["room"] for r in rows}):
    room = {**base, "room": room_id}
    env = make_network_env(config.hash, room, max_steps=10)
    env.reset(options=reset_options(room))
    network = env.unwrapped.network
    for edge in network.edges.values():
        everywhere += [curvature(edge, s) for s in np.arange(0.1, edge.length_m - 0.1, 0.1)]
    for r in rows:
        if r["room"] == room_id and reason(r) == "lane lost elsewhere":
            lost.append(curvature(network.edges[r["ended_on"][0]], r["ended_on"][1]))
    env.close()
everywhere, lost = np.asarray(everywhere), np.asarray(lost)
print(
    f"{sys.argv[1]}: {len(lost)} routes lost the lane away from junctions, in {len(set(r['room'] for r in rows))} rooms"
)
for bend in (0.5, 1.0):
    print(
        f"curvature above {bend} rad/m: {np.mean(everywhere > bend):.2f} of the networks' length, "
        f"{np.mean(lost > bend):.2f} of the places those routes ended"
    )
print(
    f"median curvature: networks {np.median(everywhere):.2f}, where they ended {np.median(lost):.2f} rad/m"
)
