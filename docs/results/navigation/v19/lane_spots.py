"""Where routes lose the lane (the car 0.4 m off it, which ends a route): for each such route,
the edge and arc length it ended at, and the tightest radius and the turn of the centreline over
the 1.5 m before that point (from the room's network; the loop's tightest radius beside it);
last, how many of them end within 1.5 m of an arc of radius <= 1.05 m (the tightest the rooms draw).

    python docs/results/navigation/v19/lane_spots.py ROUTES.jsonl [...]
"""

from __future__ import annotations

import json
import math
import os
import sys

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

from privnav.navigation import make_network_env

TIGHT_M = 1.05


def main() -> None:
    rows = [json.loads(line) for path in sys.argv[1:] for line in open(path)]
    lost = [r for r in rows if not r["success"] and r["max_abs_cte_m"] >= 0.4]
    print(f"{len(lost)} of {len(rows)} routes lost the lane (|cte| >= 0.4 m)")
    tight = 0
    for r in lost:
        env = make_network_env(None, {"room": r["room"]})
        try:
            network, track = env.unwrapped.network, env.unwrapped.track
            edge_name, s = r["ended_on"]
            edge = network.edges[edge_name]
            points = edge.points
            heading = np.unwrap(np.arctan2(np.diff(points[:, 1]), np.diff(points[:, 0])))
            step = np.linalg.norm(np.diff(points, axis=0), axis=1)
            arc = np.concatenate([[0.0], np.cumsum(step)])[:-1]
            curvature = np.abs(np.gradient(heading, arc))
            before = (arc > s - 1.5) & (arc <= s)
            tightest = (
                1.0 / max(float(np.max(curvature[before])), 1e-6) if before.any() else math.inf
            )
            turn = (
                math.degrees(heading[before][-1] - heading[before][0]) if before.sum() > 1 else 0.0
            )
            loop_radius = 1.0 / float(np.max(np.abs(track.curvature)))
            tight += tightest <= TIGHT_M
            print(
                f"room {r['room']} {r['network']} pair {r['pair']}: {edge_name} at {s:.2f} of "
                f"{edge.length_m:.2f} m; the 1.5 m before: tightest radius {tightest:.2f} m, "
                f"turn {turn:+.0f} deg (the loop's tightest {loop_radius:.2f} m)"
            )
        finally:
            env.close()
    print(f"{tight} of {len(lost)} end within 1.5 m of an arc of radius <= {TIGHT_M} m")


if __name__ == "__main__":
    main()
