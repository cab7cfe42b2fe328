"""The junction trials by the kind of junction: the room's network (chord, dock), which way its
loop runs (clockwise: the branches off it turn right, into the loop; anticlockwise: left), the
told way (the branch off the loop, or the loop's own continuation) and its command. Told way
taken / way reached, and the lane lost before it, per file and pooled.

    python docs/results/navigation/colour-v13/bykind.py JUNCTIONS.jsonl [...]

Each file is ``benchmarks/navigation.py --junctions`` output (one trial a line; ``taken`` is None
where the lane was lost before the branch). The network is the room's, drawn again from its id
(:func:`privnav.sim.rooms.random_scene` with the road-network rooms' distribution). A set of
rooms is a few junctions of each kind, so a set's total leans on its mix: this splits it.
"""

from __future__ import annotations

import collections
import functools
import json
import sys
from pathlib import Path

from privnav.sim.rooms import RoomDistribution, random_scene

NETWORKS = RoomDistribution(networks=("chord", "dock", "eight"))


@functools.cache
def network(room: int) -> str:
    """The room's network and its loop's direction: ``dock cw``."""
    track = random_scene(room, dist=NETWORKS).track
    return f"{track.network} {'cw' if track.clockwise else 'ccw'}"


def cells_of(trials: list[dict]) -> dict[tuple[str, str, str], list[int]]:
    """(network and direction, way, command) → [told way taken, way reached, trials]."""
    cells: dict[tuple[str, str, str], list[int]] = collections.defaultdict(lambda: [0, 0, 0])
    for t in trials:
        way = "loop" if t["intended"].startswith(("loop", "lobe")) else "off loop"
        cell = cells[(network(t["room"]), way, t["command"])]
        cell[0] += t["taken"] == t["intended"]
        cell[1] += t["taken"] is not None
        cell[2] += 1
    return cells


def show(name: str, trials: list[dict]) -> None:
    rooms = collections.Counter(network(room) for room in {t["room"] for t in trials})
    print(f"{name} (rooms: {', '.join(f'{n} {k}' for k, n in sorted(rooms.items()))})")
    print(
        "| network, loop | told way | command | told taken / reached | lane lost before / trials |"
    )
    print("|---|---|---|---:|---:|")
    for (kind, way, command), (taken, reached, n) in sorted(cells_of(trials).items()):
        print(f"| {kind} | {way} | {command} | {taken}/{reached} | {n - reached}/{n} |")
    print()


def main() -> None:
    pooled = []
    for path in map(Path, sys.argv[1:]):
        trials = [json.loads(line) for line in path.read_text().splitlines()]
        show(str(path), trials)
        pooled += trials
    if len(sys.argv) > 2:
        show("all files", pooled)


if __name__ == "__main__":
    main()
