"""The DAgger dataset's memory and minibatch cost: hashes stored dense or sparse.

    python tools/dagger_dataset.py [--frames 200] [--hash SPEC] [--steps 81920]

Drives the pure-pursuit expert on road networks for ``--frames`` frames of ``--hash`` (default:
the colour grid hash, 126 x 32 x 32), stores them in a :class:`privnav.training.dagger_data.Dataset` dense
and sparse, and prints bytes per sample, what a ``--steps`` run's dataset would hold (with
counterfactual rows, ~1.16 a step), and the median time to add one step's two rows and to draw a
256-row minibatch (dense rows, as the update trains on).
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np

import privnav.envs  # noqa: F401
from privnav.envs import RANDOM_NETWORKS_ID
from privnav.training.dagger_data import Dataset
from privnav.training.expert import expert as _expert
from privnav.training.train_config import TrainConfig

COLOUR = "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40,colour=1"


def frames(spec: str, n: int) -> np.ndarray:
    """``n`` hashes along the routes DAgger's expert drives on road networks (its own expert)."""
    config = TrainConfig(task="network", hash=spec)
    env = gym.make(RANDOM_NETWORKS_ID, hash=spec)
    obs, info = env.reset(seed=0)
    expert = _expert(env, config)
    out = []
    while len(out) < n:
        out.append(obs["hash"])
        obs, _, terminated, truncated, info = env.step(expert.act(info["pos"], info["yaw"]))
        if terminated or truncated:
            obs, info = env.reset()
            expert = _expert(env, config)
    env.close()
    return np.stack(out)


def median_ms(times: list[float]) -> float:
    return 1000 * float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=200)
    parser.add_argument("--hash", default=COLOUR)
    parser.add_argument("--steps", type=int, default=81_920)
    args = parser.parse_args()
    hashes = frames(args.hash, args.frames)
    commands = np.zeros(len(hashes), np.int64)
    actions = np.zeros((len(hashes), 2), np.float32)
    shape = {"hash": hashes.shape[1:], "command": ()}
    print(f"{args.hash}: {hashes.shape[1:]}, {100 * (hashes > 0).mean():.2f} % of bins non-zero")
    rng = np.random.default_rng(0)
    for sparse in (False, True):
        data = Dataset(len(hashes), shape, sparse=sparse)
        adds = []
        for i in range(0, len(hashes) - 1, 2):  # one step of two envs at a time, as DAgger adds
            start = time.perf_counter()
            data.add(
                {"hash": hashes[i : i + 2], "command": commands[i : i + 2]}, actions[i : i + 2]
            )
            adds.append(time.perf_counter() - start)
        store = data.obs["hash"]
        per_sample = store.nbytes / data.size if sparse else hashes[0].nbytes
        draws = []
        for _ in range(30):
            start = time.perf_counter()
            data.rows(rng.integers(data.size, size=256))
            draws.append(time.perf_counter() - start)
        add, batch = median_ms(adds), median_ms(draws)
        print(
            f"{'sparse' if sparse else 'dense '}: {per_sample / 1024:7.1f} KiB a sample, "
            f"{per_sample * args.steps * 1.16 / 2**30:5.2f} GiB for {args.steps} steps, "
            f"add 2 rows {add:.3f} ms, minibatch of 256 {batch:.2f} ms"
        )


if __name__ == "__main__":
    main()
