"""Place recognition cost per frame on one core: a 300-place map, each matcher and input.

    python benchmarks/waypoints.py

Prints the median time per query frame of ``WaypointRecogniser.update`` (hash features,
similarities, sequence search, waypoint lookup) for each hash, and of the ORB bag-of-words
baseline (feature extraction included). Target: <= 1 ms on one core for a 300-place map.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core: numpy's BLAS with one thread
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MUJOCO_GL", "egl")

import dataclasses
import time

import numpy as np

from privnav.waypoints import DriveSpec, WaypointRecogniser, drive_lap
from privnav.waypoints.evaluate import build_map

PLACES = 300


def per_frame_ms(recogniser: WaypointRecogniser, hashes: np.ndarray, odometry: np.ndarray) -> float:
    times = []
    recogniser.reset()
    for h, d in zip(hashes, odometry, strict=True):
        start = time.perf_counter()
        recogniser.update(h, float(d))
        times.append(time.perf_counter() - start)
    return 1000 * float(np.median(times))


def main() -> None:
    print(f"place recognition per frame, {PLACES}-place map, one core (median ms)")
    for spec in ("hline", "hvline:regions=4", "random-lines", "none:height=16,width=16"):
        full = build_map(spec)
        keep = np.linspace(0, len(full.s_m) - 1, PLACES).astype(int)
        place_map = dataclasses.replace(full, hashes=full.hashes[keep], s_m=full.s_m[keep])
        lap = drive_lap(full.hash, drive=DriveSpec(start=0.37))
        for matcher in ("nn", "sequence"):
            ms = per_frame_ms(WaypointRecogniser(place_map, matcher), lap.hashes, lap.odometry_m)
            print(f"  {full.hash:<45} {matcher:<9} {ms:6.3f} ms")
    try:
        from privnav.waypoints.matchers import OrbBow
    except ImportError:
        return
    raw = build_map("none")
    keep = np.linspace(0, len(raw.s_m) - 1, PLACES).astype(int)
    raw = dataclasses.replace(raw, hashes=raw.hashes[keep], s_m=raw.s_m[keep])
    features = OrbBow(raw.hashes)
    lap = drive_lap("none", drive=DriveSpec(start=0.37))
    for matcher in ("nn", "sequence"):
        recogniser = WaypointRecogniser(raw, matcher, features=features)
        ms = per_frame_ms(recogniser, lap.hashes, lap.odometry_m)
        print(f"  {'ORB bag of words (raw 120x160)':<45} {matcher:<9} {ms:6.3f} ms")


if __name__ == "__main__":
    main()
