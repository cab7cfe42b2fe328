"""Why routes fail: each failed route counted once, by the first reason in this order.

    python docs/results/navigation/colour-v6/routefail.py [--split val] ROUTES.jsonl [...]

Reasons: the lane lost before a junction (no branch taken), the wrong branch taken, a
collision, the lane lost elsewhere (|cte| > 0.2 m on an edge, the route's branches right),
stopped short or elsewhere (none of these). Only test-room routes are counted (``--split val``:
validation-room routes).
"""

from __future__ import annotations

import collections
import json
import sys
from pathlib import Path


def reason(route: dict) -> str:
    if route["success"]:
        return "success"
    junctions = route["junctions"]
    if any(j["taken"] is None for j in junctions):
        return "lane lost before a junction"
    if any(j["taken"] != j["intended"] for j in junctions):
        return "wrong branch"
    if route["hit"] != "none":
        return "collision"
    if route["max_abs_cte_m"] > 0.2:
        return "lane lost elsewhere"
    return "stopped short or elsewhere"


if __name__ == "__main__":
    args = sys.argv[1:]
    split = "test"
    if args[:1] == ["--split"]:
        split, args = args[1], args[2:]
    for path in map(Path, args):
        routes = [json.loads(line) for line in path.read_text().splitlines()]
        counts = collections.Counter(reason(r) for r in routes if r["split"] == split)
        total = sum(counts.values())
        print(
            f"{path}: {total} {split} routes: "
            + ", ".join(f"{k} {v}" for k, v in counts.most_common())
        )
