"""Where routes lose the lane (the car 0.4 m off it, which ends a route): for each such route,
the edge and arc length it ended at, and the tightest radius and the turn of the centreline over
the 1.5 m before that point (from the room's network; the loop's tightest radius beside it);
last, how many of them end within 1.5 m of an arc of radius <= 1.05 m (the tightest the rooms draw).
``--across`` (stop 50): where the car ended less than 1.5 m into an edge, the 1.5 m also reach
back along the edge it drove before (a chord's last turn onto the loop, say); without it, as
written at stop 47, only the edge it ended on.

    python docs/results/navigation/v19/lane_spots.py [--across] ROUTES.jsonl [...]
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


def _shape(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """An edge's heading, arc length and curvature at each point."""
    heading = np.unwrap(np.arctan2(np.diff(points[:, 1]), np.diff(points[:, 0])))
    step = np.linalg.norm(np.diff(points, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(step)])[:-1]
    return heading, arc, np.abs(np.gradient(heading, arc))


def main() -> None:
    args = sys.argv[1:]
    across = "--across" in args
    rows = [json.loads(line) for path in args if path != "--across" for line in open(path)]
    lost = [r for r in rows if not r["success"] and r["max_abs_cte_m"] >= 0.4]
    print(f"{len(lost)} of {len(rows)} routes lost the lane (|cte| >= 0.4 m)")
    tight = 0
    for r in lost:
        env = make_network_env(None, {"room": r["room"]})
        try:
            network, track = env.unwrapped.network, env.unwrapped.track
            edge_name, s = r["ended_on"]
            edge = network.edges[edge_name]
            heading, arc, curvature = _shape(edge.points)
            before = (arc > s - 1.5) & (arc <= s)
            headings, curvatures = [heading[before]], [curvature[before]]
            driven = r.get("driven", [])
            if across and s < 1.5 and len(driven) > 1:  # the rest of the 1.5 m on the edge before
                h0, a0, k0 = _shape(network.edges[driven[-2]].points)
                back = a0 > a0[-1] - (1.5 - s)
                headings.insert(0, h0[back])
                curvatures.insert(0, k0[back])
            curvature_before = np.concatenate(curvatures)
            tightest = (
                1.0 / max(float(np.max(curvature_before)), 1e-6)
                if curvature_before.size
                else math.inf
            )
            # each edge's own turn, summed: their unwrapped headings may differ by whole turns
            turn = math.degrees(sum(float(h[-1] - h[0]) for h in headings if len(h) > 1))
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
