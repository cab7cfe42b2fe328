"""The pooled summary of route folders (thirds or halves gathered into one routes.jsonl):
success with its 95 % bootstrap CI clustered by room, decisions, localisation near junctions.

    python docs/results/navigation/navigator2/summary.py DIR [DIR ...]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[4] / "benchmarks"))

from navigation import summarise, table  # noqa: E402

for folder in sys.argv[1:]:
    rows = [json.loads(line) for line in open(Path(folder) / "routes.jsonl")]
    print(f"{folder}: {len(rows)} routes")
    print(table(summarise(rows, Path("runs/nav-maps"))))
