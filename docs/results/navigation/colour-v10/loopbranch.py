"""The junction trials by what the told way is: the loop's own continuation, or the branch that
leaves it (the chord, the dock's spur). Told branch taken / branch reached, per file, by command
and (for the branch) by which branch it is.

    python docs/results/navigation/colour-v10/loopbranch.py JUNCTIONS.jsonl [...]

Each file is ``benchmarks/navigation.py --junctions`` output (one trial a line). An edge named
``loop*`` or ``lobe*`` is the loop's (a figure-of-eight's lobes have no decision junction).
"""

from __future__ import annotations

import collections
import json
import sys
from pathlib import Path

for path in map(Path, sys.argv[1:]):
    cells: dict[tuple[str, str], list[int]] = collections.defaultdict(lambda: [0, 0])
    for line in path.read_text().splitlines():
        t = json.loads(line)
        if t["taken"] is None:
            continue
        way = "loop" if t["intended"].startswith(("loop", "lobe")) else "branch"
        keys = [(way, "all"), (way, t["command"])]
        if way == "branch":
            keys.append(("edge", t["intended"]))
        for key in keys:
            cells[key][0] += t["taken"] == t["intended"]
            cells[key][1] += 1
    parts = []
    for way in ("loop", "branch"):
        a, b = cells[(way, "all")]
        by = ", ".join(
            f"{c} {x}/{y}" for (w, c), (x, y) in sorted(cells.items()) if w == way and c != "all"
        )
        parts.append(f"told the {way}: {a}/{b} ({by})")
    edges = ", ".join(f"{e} {x}/{y}" for (w, e), (x, y) in sorted(cells.items()) if w == "edge")
    parts.append(f"the branch by edge: {edges}")
    print(f"{path}: " + "; ".join(parts))
