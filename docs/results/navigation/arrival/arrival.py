"""Routes the navigator ended by announcing arrival too early: it said "arrived" more than
GOAL_M (0.5 m) from the goal while the policy had kept the lane (max |cte| <= 0.2 m), taken no
wrong branch and hit nothing. A route ends when the navigator announces arrival, so the
branches still ahead are never reached and ``routefail.py`` counts such a route as "lane lost
before a junction" (or "stopped short or elsewhere" when none is ahead).

    python docs/results/navigation/arrival/arrival.py colour-v6 colour-v13 wide-v6 rgb-v6 ...

Reads docs/results/navigation/RECIPE/routes24/routes-s*.jsonl (test routes, rooms 0-23), or
the routes-s*.jsonl of a folder given by its path.
"""

from __future__ import annotations

import collections
import json
import statistics
import sys
from pathlib import Path

GOAL_M, LANE_M = 0.5, 0.2


def routes_of(recipe: str) -> list[dict]:
    folder = (
        Path(recipe)
        if Path(recipe).is_dir()
        else Path(f"docs/results/navigation/{recipe}/routes24")
    )
    return [
        json.loads(line) for path in sorted(folder.glob("routes-s*.jsonl")) for line in open(path)
    ]


def median(values: list[float], unit: str = "", digits: int = 2) -> str:
    return f"{statistics.median(values):.{digits}f}{unit}" if values else "-"


def early(route: dict) -> bool:
    return (
        route["arrived"]
        and route["distance_to_goal_m"] > GOAL_M
        and route["max_abs_cte_m"] <= LANE_M
        and route["hit"] == "none"
        and all(j["taken"] in (None, j["intended"]) for j in route["junctions"])
    )


print(
    "| recipe | routes | succeeded | ended early, lane kept | by network (chord, dock, eight) "
    "| median distance short | median steps | succeeded + ended early |"
)
print("|---|---:|---:|---:|---|---:|---:|---:|")
for recipe in sys.argv[1:]:
    routes = routes_of(recipe)
    stopped = [r for r in routes if early(r)]
    by = collections.Counter(r["network"] for r in stopped)
    ok = sum(r["success"] for r in routes)
    print(
        f"| {recipe} | {len(routes)} | {ok} | {len(stopped)} | "
        f"{by['chord']}, {by['dock']}, {by['eight']} | "
        f"{median([r['distance_to_goal_m'] for r in stopped], ' m')} | "
        f"{median([r['steps'] for r in stopped], digits=0)} | {ok + len(stopped)} |"
    )

print()
print("Speed along the start edge, routes that stayed on it for more than 15 frames (m/s, median):")
for recipe in sys.argv[1:]:
    speeds: dict[str, list[float]] = {"ended early": [], "succeeded": []}
    for route in routes_of(recipe):
        (edge, end_s), (start_edge, start_s) = route["ended_on"], route["start"]
        if edge != start_edge or len(route["driven"]) != 1 or route["steps"] <= 15:
            continue
        kind = "ended early" if early(route) else "succeeded" if route["success"] else None
        if kind:
            speeds[kind].append((end_s - start_s) / (route["steps"] / 15))
    print(
        f"  {recipe}: "
        + ", ".join(
            f"{kind} {statistics.median(v):.2f} ({len(v)} routes)" if v else f"{kind} none"
            for kind, v in speeds.items()
        )
    )
