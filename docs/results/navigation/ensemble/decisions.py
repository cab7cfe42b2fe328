"""Junction decisions on routes, counted two ways.

    python docs/results/navigation/ensemble/decisions.py DIR [DIR ...]

For each folder of routes (``routes*.jsonl``, normal light): the junctions passed as planned of
all those reached (the merges, one way on, included: they cannot be missed), and of the decision
junctions alone (two ways on, from the room's cached map under ``runs/nav-maps``), as
``benchmarks/navigation.py`` counts them. The issue's 98 % target is about the second.
"""

from __future__ import annotations

import glob
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[4] / "benchmarks"))

import navigation as bench  # benchmarks/navigation.py

for folder in sys.argv[1:]:
    rows = [
        json.loads(line) for f in sorted(glob.glob(f"{folder}/routes*.jsonl")) for line in open(f)
    ]
    rows = [r for r in rows if r["condition"] == "normal"]
    decisions = bench._decision_edges(rows, Path("runs/nav-maps"))
    passed = [j for r in rows for j in r["junctions"] if j["taken"] is not None]
    chosen = [
        j
        for r in rows
        for j in r["junctions"]
        if j["taken"] is not None and j["from"] in decisions.get(r["room"], set())
    ]
    right = sum(j["taken"] == j["intended"] for j in chosen)
    print(
        f"{folder}: {len(rows)} routes; every junction reached {sum(j['taken'] == j['intended'] for j in passed)}"
        f"/{len(passed)}; decision junctions {right}/{len(chosen)} ({right / max(1, len(chosen)):.2f})"
    )
