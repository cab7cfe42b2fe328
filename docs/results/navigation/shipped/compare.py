"""The shipped driver's test routes against the recipe's first training on the same routes.

    python docs/results/navigation/shipped/compare.py NEW_ROUTES.jsonl [OLD_ROUTES.jsonl]

Pairs the routes by (room, pair): the same seeded start and goal in the same room. Prints each
side's successes, the paired difference with a 95 % bootstrap interval over rooms, and the
routes whose outcome differs.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
OLD = HERE.parent / "fresh-test" / "fresh-sides0.6" / "routes.jsonl"


def rows(path: Path) -> dict[tuple[int, int], dict]:
    return {(r["room"], r["pair"]): r for r in map(json.loads, path.read_text().splitlines())}


def main() -> None:
    new = rows(Path(sys.argv[1]))
    old = rows(Path(sys.argv[2]) if len(sys.argv) > 2 else OLD)
    keys = sorted(set(new) & set(old))
    a = np.array([new[k]["success"] for k in keys], float)
    b = np.array([old[k]["success"] for k in keys], float)
    rooms = np.array([k[0] for k in keys])
    print(f"{len(keys)} routes in {len(set(rooms))} rooms, paired by (room, pair)")
    print(f"shipped driver: {int(a.sum())}/{len(keys)}; recipe's first training: {int(b.sum())}/{len(keys)}")
    same_start = all(new[k]["start"] == old[k]["start"] and new[k]["goal"] == old[k]["goal"] for k in keys)
    print(f"the same starts and goals on every route: {same_start}")
    rng = np.random.default_rng(0)
    ids = np.unique(rooms)
    diffs = []
    for _ in range(5000):
        pick = rng.choice(ids, len(ids))
        mask = np.concatenate([np.flatnonzero(rooms == r) for r in pick])
        diffs.append(a[mask].mean() - b[mask].mean())
    low, high = np.percentile(diffs, [2.5, 97.5])
    print(f"paired difference (shipped minus first): {a.mean() - b.mean():+.3f} [{low:+.3f}, {high:+.3f}]")
    for k in keys:
        if new[k]["success"] != old[k]["success"]:
            print(f"  room {k[0]} pair {k[1]}: shipped {'ok' if new[k]['success'] else 'FAIL'}, "
                  f"first {'ok' if old[k]['success'] else 'FAIL'} "
                  f"(shipped drove {' > '.join(new[k]['driven'])}, max |cte| {new[k]['max_abs_cte_m']})")


if __name__ == "__main__":
    main()
