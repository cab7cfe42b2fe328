"""The command-conditioned policy's cost a frame, plain and averaged with its mirror image
(``navigate(symmetric=True)``: one SB3 ``predict`` on a batch of two), in one run; with more
runs, also their ensemble mirror-averaged (``navigate([RUN, ...], symmetric=True)``).

    python benchmarks/policy_cost.py RUN MAP [--ensemble RUN ...] [--frames 300]

RUN is a run trained with ``task: network``, MAP a network map of its hash
(``benchmarks/navigation.py --maps``): the policy acts on the map's own hashes (up to
``--frames``), the command cycling through all four, one core. Prints the median and the 90th
percentile in ms a frame for each way, and their ratio.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run", help="a run trained with task: network")
    parser.add_argument("map", help="a network map (.npz) of the run's hash")
    parser.add_argument(
        "--ensemble", nargs="+", default=[], metavar="RUN", help="more runs of the same hash"
    )
    parser.add_argument("--frames", type=int, default=300, help="frames (default: %(default)s)")
    args = parser.parse_args()
    if args.frames < 1:
        parser.error(f"--frames must be >= 1; got {args.frames}")
    import torch

    from privnav.navigation import ensemble_predict, load_network_map, mirror_averaged
    from privnav.sim.network import COMMANDS
    from privnav.training.dagger_data import Mirror
    from privnav.training.runs import load_model, load_run_config

    torch.set_num_threads(1)
    config = load_run_config(args.run)
    network_map = load_network_map(Path(args.map))
    if network_map.hash != config.hash:
        print(
            f"{args.map} holds {network_map.hash!r}; {args.run} sees {config.hash!r}",
            file=sys.stderr,
        )
        return 2
    models = [load_model(run) for run in [args.run, *args.ensemble]]  # each loaded once
    predict = ensemble_predict(models[:1])
    drivers = {
        "plain": lambda obs, info: predict(obs),
        "mirror-averaged": mirror_averaged(predict, Mirror(config)),
    }
    if args.ensemble:
        name = f"ensemble of {len(models)}, mirror-averaged"
        drivers[name] = mirror_averaged(ensemble_predict(models), Mirror(config))
    frames = [
        {"hash": h, "command": k % len(COMMANDS)}
        for k, h in enumerate(network_map.hashes[: args.frames])
    ]
    times: dict[str, list[float]] = {}
    for _ in range(2):  # the first pass warms up; the second is timed
        for name, act in drivers.items():
            times[name] = []
            for obs in frames:
                start = time.perf_counter()
                act(obs, {})
                times[name].append(time.perf_counter() - start)
    medians = {}
    for name, ts in times.items():
        medians[name] = 1000 * float(np.median(ts))
        print(
            f"{name:16} {medians[name]:.3f} ms a frame (median of {len(ts)}; 90th percentile "
            f"{1000 * float(np.percentile(ts, 90)):.3f} ms)"
        )
    for name in list(medians)[1:]:
        print(f"ratio, {name} to plain: {medians[name] / medians['plain']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
