"""An ensemble's routes against its members' own, route for route.

    python docs/results/navigation/ensemble/paired.py [--split val] [--any] ENSEMBLE_DIR[+DIR ...] SINGLES_DIR[+DIR ...]

ENSEMBLE_DIR holds ``routes.jsonl`` of ensemble drivers (``benchmarks/navigation.py
--ensemble``: a driver's name is its runs joined by ``+``); SINGLES_DIR the routes of single
runs (one driver a run), on the same rooms and pairs; ``+`` pools folders (thirds of the test
rooms). For each ensemble: its success, and the paired difference on each route: the ensemble's
success minus the mean of its members' success on the same (room, pair) (or, where SINGLES_DIR
holds the same ensemble driven another way, its own success there), with a 95 % interval
that resamples rooms (2,000 times, seed 0). Routes that any member lacks are left out, and
counted. ``--any``: against whatever drivers SINGLES_DIR holds (another hash's policies, say),
their mean on the route. Routes are read from every ``routes*.jsonl`` of a folder. With more
than one ensemble, the differences are also pooled over them.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

RESAMPLES = 2000


def routes(folders: str, split: str) -> list[dict]:
    out = []
    for folder in folders.split("+"):
        for line in (
            line for path in sorted(Path(folder).glob("routes*.jsonl")) for line in open(path)
        ):
            row = json.loads(line)
            if row["split"] == split and row["condition"] == "normal":
                out.append(row)
    return out


def interval(diffs: list[float], rooms: list[int]) -> tuple[float, float, float]:
    """The mean of ``diffs`` and a 95 % interval, resampling whole rooms."""
    by_room: dict[int, list[float]] = {}
    for d, room in zip(diffs, rooms, strict=True):
        by_room.setdefault(room, []).append(d)
    groups = list(by_room.values())
    rng = np.random.default_rng(0)
    means = []
    for _ in range(RESAMPLES):
        pick = [groups[i] for i in rng.integers(len(groups), size=len(groups))]
        means.append(np.mean([d for g in pick for d in g]))
    low, high = np.percentile(means, [2.5, 97.5])
    return float(np.mean(diffs)), float(low), float(high)


def main(argv: list[str]) -> None:
    split, any_driver = "test", "--any" in argv
    argv = [a for a in argv if a != "--any"]
    if argv[:1] == ["--split"]:
        split, argv = argv[1], argv[2:]
    if len(argv) != 2:
        raise SystemExit(__doc__)
    ensembles, singles = routes(argv[0], split), routes(argv[1], split)
    single = {(r["driver"], r["room"], r["pair"]): float(r["success"]) for r in singles}
    others = list(dict.fromkeys(r["driver"] for r in singles))
    pooled: tuple[list[float], list[int]] = ([], [])
    for driver in dict.fromkeys(r["driver"] for r in ensembles):
        members = others if any_driver else driver.split("+")
        diffs, rooms, wins, missing = [], [], [], 0
        for row in (r for r in ensembles if r["driver"] == driver):
            same = single.get((driver, row["room"], row["pair"]))  # the same driver, changed
            theirs = (
                [same]
                if same is not None
                else [single.get((m, row["room"], row["pair"])) for m in members]
            )
            if None in theirs:
                missing += 1
                continue
            diffs.append(float(row["success"]) - float(np.mean(theirs)))
            rooms.append(row["room"])
            wins.append(float(row["success"]))
        mean, low, high = interval(diffs, rooms)
        names = " + ".join(Path(m).name for m in driver.split("+"))
        against = (
            ", ".join(" + ".join(Path(x).name for x in m.split("+")) for m in others)
            if any_driver
            else "its members"
        )
        print(
            f"{names}: {int(sum(wins))}/{len(wins)} {split} routes ({len(set(rooms))} rooms); "
            f"{against} on the same routes {np.mean(wins) - mean:.3f} on average; paired "
            f"difference {mean:+.3f} [{low:+.3f}, {high:+.3f}]"
            + (f"; {missing} routes left out (a member lacks them)" if missing else "")
        )
        pooled[0].extend(diffs)
        pooled[1].extend(rooms)
    if len({r["driver"] for r in ensembles}) > 1:
        mean, low, high = interval(*pooled)
        print(f"pooled over the ensembles: {mean:+.3f} [{low:+.3f}, {high:+.3f}]")


if __name__ == "__main__":
    main(sys.argv[1:])
