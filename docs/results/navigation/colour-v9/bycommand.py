"""The junction trials by command: told branch taken / branch reached, per file.

    python docs/results/navigation/colour-v9/bycommand.py JUNCTIONS.jsonl [...]

Each file is ``benchmarks/navigation.py --junctions`` output (one trial a line).
"""

from __future__ import annotations

import collections
import json
import sys
from pathlib import Path

for path in map(Path, sys.argv[1:]):
    taken: dict[str, list[int]] = collections.defaultdict(lambda: [0, 0, 0])
    for line in path.read_text().splitlines():
        t = json.loads(line)
        cell = taken[t["command"]]
        cell[0] += t["taken"] == t["intended"]
        cell[1] += t["taken"] is not None
        cell[2] += 1
    parts = [f"{c} {a}/{b} (of {n} trials)" for c, (a, b, n) in sorted(taken.items())]
    print(f"{path}: " + ", ".join(parts))
