"""Per seed: the junction trials (branch reached, told branch taken, lane lost before the
branch), the same trials without the other branch's tape, and the lane control (4 m mid-edge).

    python docs/results/navigation/v6/seeds.py DIR [DIR ...]

Each DIR is a ``benchmarks/navigation.py`` output folder (``junctions.jsonl``, ``lane.jsonl``).
"""

from __future__ import annotations

import collections
import json
import sys
from pathlib import Path


def rows(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()] if path.is_file() else []


for folder in map(Path, sys.argv[1:]):
    table: dict[tuple[str, str], list[int]] = collections.defaultdict(lambda: [0] * 6)
    for t in rows(folder / "junctions.jsonl"):
        cell = table[(t["driver"], t.get("split", "test"))]
        k = 3 if "untaped" in t else 0
        cell[k] += 1
        cell[k + 1] += t["taken"] is not None
        cell[k + 2] += t["taken"] == t["intended"]
    lane: dict[tuple[str, str], list[int]] = collections.defaultdict(lambda: [0, 0])
    for t in rows(folder / "lane.jsonl"):
        lane[(t["driver"], t["split"])][0] += 1
        lane[(t["driver"], t["split"])][1] += t["lost"]
    print(f"{folder}:")
    for (driver, split), (n, reached, told, mn, mreached, mtold) in sorted(table.items()):
        line = (
            f"  {driver} {split}: told taken / reached {told}/{reached}, reached {reached}/{n}, "
            f"lane lost before the branch {n - reached}/{n}"
        )
        if mn:
            line += f"; other branch untaped: {mtold}/{mreached}, lost {mn - mreached}/{mn}"
        if (driver, split) in lane:
            trials, lost = lane[(driver, split)]
            line += f"; lane control lost {lost}/{trials}"
        print(line)
