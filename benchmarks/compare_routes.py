"""Two drivers on the same routes, paired route for route.

    python benchmarks/compare_routes.py NEW_ROUTES.jsonl OLD_ROUTES.jsonl [--json OUT.json]

Both files are rows of the route protocol (``privnav reproduce navigation`` or
``benchmarks/navigation.py`` write them). The routes are paired by (room, pair): the same
seeded start and goal in the same room. Prints each side's successes, the paired difference
with a 95 % bootstrap interval that resamples whole rooms, and the routes whose outcome differs.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from privnav.routes import paired, read_rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("new", type=Path, help="the new driver's routes.jsonl")
    parser.add_argument("old", type=Path, help="the driver to compare against: its routes.jsonl")
    parser.add_argument("--json", type=Path, default=None, help="also write the result here")
    args = parser.parse_args()
    result = paired(read_rows(args.new), read_rows(args.old))
    ci = result["difference"]
    print(f"{result['routes']} routes in {result['rooms']} rooms, paired by (room, pair)")
    print(f"new: {result['new_successes']}/{result['routes']}; old: {result['old_successes']}")
    print(
        f"paired difference (new minus old): {ci['estimate']:+.3f} [{ci['low']:+.3f}, {ci['high']:+.3f}]"
    )
    print(f"won {len(result['won'])}, lost {len(result['lost'])}")
    for label in ("won", "lost"):
        for room, pair in result[label]:
            print(f"  {label}: room {room} pair {pair}")
    if args.json:
        args.json.write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
