"""Routes that lose the lane at a chord's end: the last 1.5 m of the chord or the first 0.3 m
of the loop past it (where v18's failures were traced, PLAN.md), per folder of routes.

    python docs/results/navigation/v19/chord_end.py DIR [DIR ...]

A route counts when it failed with ``max_abs_cte_m`` above 0.2 m and ended there (the episode
ends when the car is 0.4 m off the lane), read from the room's cached map under
``runs/nav-maps`` for the chord's length. Printed: the count, and the (room, pair) of each.
"""

from __future__ import annotations

import functools
import glob
import json
import sys
from pathlib import Path

import numpy as np

HASH_DIR = "hvline_bin-8_regions-1_agc-1_grid_rows-3_grid_cols-7_band_top_pct-40_colour-1_segment-4"


@functools.cache  # a room's map, read once
def chord_length(room: int) -> float:
    maps = glob.glob(f"runs/nav-maps/*/{room}.npz")
    with np.load(sorted(maps, key=lambda m: HASH_DIR not in m)[0], allow_pickle=False) as f:
        header = json.loads(str(f["header"]))
    return float(header["edges"]["chord"]["length_m"])


def at_chord_end(route: dict) -> bool:
    if route["success"] or route["max_abs_cte_m"] <= 0.2 or route["network"] != "chord":
        return False
    edge, s = route["ended_on"]
    if edge == "chord":
        return s >= chord_length(route["room"]) - 1.5
    return edge == "loop-a" and s <= 0.3 and route["driven"][-2:-1] == ["chord"]


for folder in sys.argv[1:]:
    rows = [
        json.loads(line) for p in sorted(Path(folder).glob("routes*.jsonl")) for line in open(p)
    ]
    hits = [(r["room"], r["pair"]) for r in rows if at_chord_end(r)]
    print(f"{folder}: {len(hits)} of {len(rows)} routes: {hits}")
