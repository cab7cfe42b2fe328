"""Hash speed: µs/frame and frames/s for every hash, single frames and batches.

Compares against a thesis-style implementation written here: one frame at a time, segments by
``reshape(...).min(axis)``, counts by ``np.add.at``. One core (numpy runs these single-threaded).

    python benchmarks/hashes.py [--batch 256] [--repeats 7]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from privnav.hashes import make_hash

HASH_SPECS = [
    "hline:segment=16,bin=4",
    "vline:segment=16,bin=4",
    "hvline:segment=16,bin=4",
    "hvline:segment=16,bin=4,regions=2",
    "hvline:segment=16,bin=4,regions=4",
    "patch:segment=16,bin=4",
    "random-lines:lines=256",
    "random-circles:circles=256",
    # grid and band hashes: a grid of cells over the lower half, the floor ahead
    "hvline:segment=8,bin=8,grid_rows=2,grid_cols=6,band_top_pct=50",
    "hvline:segment=8,bin=8,grid_rows=2,grid_cols=6,band_top_pct=50,agc=1",
    # the designed lane hash in grey and on the colour camera (RGB frames in)
    "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40",
    "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40,colour=1",
    # the Taras et al. reconstruction-challenge form: 2000 circles, redrawn every frame
    "challenge-circles",
]
SIZES = [(120, 160), (256, 256)]


def thesis_counts(grey: np.ndarray, name: str, k: int = 16, b: int = 4) -> np.ndarray:
    """Thesis-style per-frame hash (cropping to whole segments, as privnav does)."""
    h, w = grey.shape
    levels = 256 // b

    def hist(mn: np.ndarray, mx: np.ndarray) -> np.ndarray:
        counts = np.zeros((levels, levels), np.int64)
        np.add.at(counts, (mn.ravel() // b, mx.ravel() // b), 1)
        return counts

    if name == "patch":
        blocks = grey[: h // k * k, : w // k * k].reshape(h // k, k, w // k, k)
        return hist(blocks.min(axis=(1, 3)), blocks.max(axis=(1, 3)))[None]
    rows = grey[:, : w // k * k].reshape(h, w // k, k)
    cols = grey[: h // k * k].reshape(h // k, k, w).transpose(0, 2, 1)
    if name == "hline":
        return hist(rows.min(-1), rows.max(-1))[None]
    if name == "vline":
        return hist(cols.min(-1), cols.max(-1))[None]
    return np.stack([hist(rows.min(-1), rows.max(-1)), hist(cols.min(-1), cols.max(-1))])


def median_time(fn, repeats: int) -> float:
    fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=256, help="batch size (default: 256)")
    parser.add_argument("--repeats", type=int, default=7, help="timed repeats, median reported")
    parser.add_argument(
        "--hash", action="append", default=None, help="only this spec (repeatable; default: all)"
    )
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    print(
        f"{'hash':66s} {'size':>8s} {'single µs':>10s} {'batch µs/f':>11s} {'batch f/s':>10s} "
        f"{'thesis µs':>10s} {'speed-up':>9s}"
    )
    for height, width in SIZES:
        greys = rng.integers(0, 256, (args.batch, height, width), dtype=np.uint8)
        rgb = rng.integers(0, 256, (args.batch, height, width, 3), dtype=np.uint8)
        n_single = 200
        for spec in args.hash or HASH_SPECS:
            h = make_hash(spec)
            frames = rgb if h.reads_colour else greys  # a colour hash reads the RGB frame
            # histogram hashes: the counts; the challenge form has no histogram: its encoding
            one = getattr(h, "counts", h.encode)
            many = getattr(h, "counts_batch", h.encode_batch)
            single = median_time(lambda: [one(f) for f in frames[:n_single]], args.repeats)
            single /= n_single
            batch = median_time(lambda: many(frames), args.repeats) / args.batch
            thesis_name = (
                h.name
                if h.name in ("hline", "vline", "hvline", "patch")
                and getattr(h, "n_regions", 1) == 1
                and not h.reads_colour
                and (getattr(h, "band_top_pct", 0), getattr(h, "band_bottom_pct", 100)) == (0, 100)
                else None
            )
            if thesis_name:
                for f in frames[:4]:
                    np.testing.assert_array_equal(thesis_counts(f, thesis_name), h.counts(f))
                thesis = (
                    median_time(
                        lambda: [thesis_counts(f, thesis_name) for f in frames[:n_single]],
                        args.repeats,
                    )
                    / n_single
                )
                thesis_text, ratio_text = f"{thesis * 1e6:10.1f}", f"{thesis / batch:8.1f}×"
            else:
                thesis_text, ratio_text = f"{'-':>10s}", f"{'-':>9s}"
            print(
                f"{h.spec:66s} {height:>3d}x{width:<4d} {single * 1e6:10.1f} {batch * 1e6:11.1f} "
                f"{1 / batch:10.0f} {thesis_text} {ratio_text}"
            )
    print("speed-up = thesis-style per-frame µs / privnav batch µs per frame")


if __name__ == "__main__":
    main()
