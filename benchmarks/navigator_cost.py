"""The navigator's cost a frame (target: <= 1 ms on one core), with the hash's
filled bins (``Features.similarity``, the default) and with the dense product over the whole
map that it replaced, in one run.

    python benchmarks/navigator_cost.py MAPS_DIR [MAPS_DIR ...] [--rooms 24]

Each MAPS_DIR is a folder of network maps (``benchmarks/navigation.py --maps``, one hash);
``Navigator.step`` on each map's own hashes (up to 300 frames), median ms a frame per map, one
core (``OPENBLAS_NUM_THREADS=1``). Prints, per folder and way, the median over maps, the
largest and how many maps exceed 1 ms.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
from pathlib import Path
from typing import Any

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")


def cost(network_map: Any, dense: bool) -> float:
    """``benchmarks/navigation.py``'s median ms a frame; ``dense``: with the product over the
    whole map that the filled bins replaced."""
    from navigation import _navigator_cost

    from privnav.navigation import Navigator

    goal = network_map.places[0].name
    if not dense:
        return _navigator_cost(network_map, goal)
    filled_bins = Navigator._scores
    Navigator._scores = lambda self, hash: self.features.map @ self.features(hash[None])[0]  # type: ignore[method-assign]
    try:
        return _navigator_cost(network_map, goal)
    finally:
        Navigator._scores = filled_bins  # type: ignore[method-assign]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("maps", nargs="+", help="folders of network maps (.npz), one hash each")
    parser.add_argument(
        "--rooms", type=int, default=24, help="maps per folder (default: %(default)s)"
    )
    args = parser.parse_args()
    if args.rooms < 1:
        parser.error(f"--rooms must be >= 1; got {args.rooms}")
    from privnav.navigation import load_network_map

    for folder in map(Path, args.maps):
        paths = sorted(folder.glob("*.npz"))[: args.rooms]
        if not paths:
            print(f"{folder}: no maps (.npz) there", file=sys.stderr)
            return 2
        costs: dict[str, list[float]] = {"filled bins": [], "dense": []}
        for path in paths:
            network_map = load_network_map(path)
            for way in costs:
                costs[way].append(cost(network_map, dense=way == "dense"))
        for way, values in costs.items():
            print(
                f"{folder.name} | {way} | {len(values)} maps | median {statistics.median(values):.2f} ms "
                f"| max {max(values):.2f} ms | above 1 ms: {sum(v > 1 for v in values)}"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
