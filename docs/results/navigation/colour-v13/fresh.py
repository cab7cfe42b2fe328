"""Recipes side by side on sets of rooms, with 95 % bootstrap CIs clustered by room.

    python docs/results/navigation/colour-v13/fresh.py LABEL=DIR[+DIR ...] [LABEL=DIR ...]

Each DIR is a results folder: junction trials (``junctions.jsonl`` and ``lane.jsonl``, every
seed's trials) or routes (``routes*.jsonl``, a file a seed); a ``+`` pools folders (sets of
rooms) under one label. Per label: the told branch taken of those reached and of all trials, the
lane lost before the branch, the lane control lost (4 m mid-edge), and the routes that
succeeded. With two labels or more, the first two are also compared trial for trial (the same
seed, room, junction, branch and start; for routes the same seed, room and pair): the
difference, with its CI (rooms resampled, each room's trials together, 2,000 times, seed 0); for
junction trials also the lane lost before the branch and in the lane control, paired the same way.
"""

from __future__ import annotations

import json
import math
import re
import sys
from pathlib import Path
from typing import Any

import numpy as np

RESAMPLES = 2000


def rows(folder: Path, pattern: str) -> list[dict]:
    return [json.loads(line) for path in sorted(folder.glob(pattern)) for line in open(path)]


def seed(row: dict) -> str:
    match = re.search(r"-s(\d+)$", row["driver"])
    return match.group(1) if match else row["driver"]


def trial_key(t: dict) -> tuple:
    """A junction trial's pairing: the same seed, room, junction, branch and start."""
    return seed(t), t["room"], t["edge"], t["intended"], t["before_m"]


def route_key(t: dict) -> tuple:
    """A route's pairing: the same seed, room and (start, goal) pair."""
    return seed(t), t["room"], t["pair"]


def lane_key(t: dict) -> tuple:
    """A lane-control trial's pairing: the same seed, room, edge and start."""
    return seed(t), t["room"], t["edge"], t["start_s_m"]


def by_room(trials: list[dict], columns: list[str]) -> tuple[list[int], np.ndarray]:
    """Each room's sums of ``columns`` (booleans or counts per trial): rooms, array [rooms, k]."""
    rooms = sorted({t["room"] for t in trials})
    index = {room: i for i, room in enumerate(rooms)}
    sums = np.zeros((len(rooms), len(columns)))
    for t in trials:
        sums[index[t["room"]]] += [float(t[c]) for c in columns]
    return rooms, sums


def ratio_ci(sums: np.ndarray, rng: np.random.Generator) -> tuple[float, float, float]:
    """sum(col 0) / sum(col 1) and its room-bootstrap 95 % CI (NaN with no rows)."""
    if not len(sums) or not sums[:, 1].sum():
        return math.nan, math.nan, math.nan
    picks = rng.integers(len(sums), size=(RESAMPLES, len(sums)))
    totals = sums[picks].sum(axis=1)
    ok = totals[:, 1] > 0
    boot = totals[ok, 0] / totals[ok, 1]
    low, high = np.percentile(boot, [2.5, 97.5])
    return sums[:, 0].sum() / max(sums[:, 1].sum(), 1.0), float(low), float(high)


def paired(a: list[dict], b: list[dict], key: Any, value: str, rng: np.random.Generator) -> str:
    """The mean of ``value`` in ``a`` minus in ``b`` over rows paired by ``key``, with its CI."""
    b_of = {key(t): t for t in b}
    diffs = [
        {"room": x["room"], "d": float(x[value]) - float(b_of[key(x)][value])}
        for x in a
        if key(x) in b_of
    ]
    if not diffs:
        return "no paired rows"
    _, d = by_room(diffs, ["d"])
    picks = rng.integers(len(d), size=(RESAMPLES, len(d)))
    low, high = np.percentile(d[picks, 0].sum(axis=1) / len(diffs), [2.5, 97.5])
    return f"{len(diffs)} paired in {len(d)} rooms: {d.sum() / len(diffs):+.3f} [{low:+.3f}, {high:+.3f}]"


def fmt(value: tuple[float, float, float], num: float, den: float) -> str:
    if not den:
        return "-"
    return f"{num:.0f}/{den:.0f} ({value[0]:.2f} [{value[1]:.2f}, {value[2]:.2f}])"


def main() -> None:
    sets: dict[str, list[Path]] = {}
    for arg in sys.argv[1:]:
        label, _, folders = arg.partition("=")
        if not folders:
            sys.exit(f"fresh.py: expected LABEL=DIR[+DIR ...]; got {arg!r}")
        sets[label] = [Path(f) for f in folders.split("+")]
    rng = np.random.default_rng(0)
    junctions: dict[str, list[dict]] = {}
    routes: dict[str, list[dict]] = {}
    for label, folders in sets.items():
        trials = [t for f in folders for t in rows(f, "junctions*.jsonl") if "untaped" not in t]
        for t in trials:
            t.update(reached=t["taken"] is not None, told=t["taken"] == t["intended"], one=1)
            t["lost"] = not t["reached"]
        junctions[label] = trials
        routes[label] = [{**r, "one": 1} for f in folders for r in rows(f, "routes*.jsonl")]
    if any(junctions.values()):
        print(
            "| recipe | seeds | rooms | told taken / reached | told taken / trials "
            "| lane lost before the branch | lane control lost |"
        )
        print("|---|---:|---:|---|---|---|---|")
    for label, trials in junctions.items():
        if not trials:
            continue
        lane = [{**t, "one": 1} for f in sets[label] for t in rows(f, "lane.jsonl")]
        _, s = by_room(trials, ["told", "reached", "one", "lost"])
        _, c = by_room(lane, ["lost", "one"])
        print(
            f"| {label} | {len({seed(t) for t in trials})} | {len(s)} "
            f"| {fmt(ratio_ci(s[:, [0, 1]], rng), s[:, 0].sum(), s[:, 1].sum())} "
            f"| {fmt(ratio_ci(s[:, [0, 2]], rng), s[:, 0].sum(), s[:, 2].sum())} "
            f"| {fmt(ratio_ci(s[:, [3, 2]], rng), s[:, 3].sum(), s[:, 2].sum())} "
            f"| {fmt(ratio_ci(c, rng), c[:, 0].sum(), c[:, 1].sum())} |"
        )
    if any(routes.values()):
        print("\n| recipe | seeds | rooms | routes succeeded |\n|---|---:|---:|---|")
    for label, done in routes.items():
        if done:
            _, r = by_room(done, ["success", "one"])
            seeds = len({seed(t) for t in done})
            print(f"| {label} | {seeds} | {len(r)} | {fmt(ratio_ci(r, rng), *r.sum(axis=0))} |")
    labels = list(sets)
    if len(labels) < 2:
        return
    a, b = labels[:2]
    if junctions[a] and junctions[b]:
        told = paired(junctions[a], junctions[b], trial_key, "told", rng)
        print(f"\n{a} minus {b}, told branch taken of all trials, {told}")
        lost = paired(junctions[a], junctions[b], trial_key, "lost", rng)
        print(f"{a} minus {b}, lane lost before the branch, {lost}")
        lanes = [[t for f in sets[x] for t in rows(f, "lane.jsonl")] for x in (a, b)]
        if all(lanes):
            mid = paired(*lanes, lane_key, "lost", rng)
            print(f"{a} minus {b}, lane control lost, {mid}")
    if routes[a] and routes[b]:
        succeeded = paired(routes[a], routes[b], route_key, "success", rng)
        print(f"\n{a} minus {b}, routes succeeded, {succeeded}")


if __name__ == "__main__":
    main()
