"""How much a driver steers into a curve, against the expert, in rooms it never saw; and the
steering gain that corrects it.

    python docs/results/navigation/ensemble/calibrate.py RUN [RUN ...] [--ensemble] [--symmetric]
        [--split val] [--rooms 16]

The expert drives every edge of the first ``--rooms`` rooms of ``--split`` (as a map is made);
on its frames from 0.5 m past a junction to 1.5 m before the next (``follow``, no command
near), the driver's steering is fitted against the expert's by least squares. Per driver (each
run, or with ``--ensemble`` the runs averaged; ``--symmetric``: each mirror-averaged): the
slope (1: steers as the expert does on average; below 1: too little), the gain ``1 / slope``
(``benchmarks/navigation.py --steer-gain``), the mean absolute error, the correlation, and the
mean |steer| of driver and expert where the expert steers more than 0.5.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

from privnav.config import to_mapping
from privnav.dagger import Mirror
from privnav.navigation import make_network_env, reset_options
from privnav.runs import load_model, load_run_config
from privnav.sim.rooms import room_ids


def expert_frames(hash: str, base: dict, split: str, rooms: int) -> tuple[np.ndarray, np.ndarray]:
    """Hashes and the expert's steering on them, mid-edge, over every edge of the rooms."""
    hashes, steering = [], []
    for room_id in room_ids(split, rooms, 0):
        room = {**base, "room": room_id}
        env = make_network_env(hash, room, max_steps=5000)
        network = env.unwrapped.network
        for k, name in enumerate(network.edges):
            edge = network.edges[name]
            route = [name, edge.successors[0]] if edge.successors else [name]
            obs, info = env.reset(seed=k, options=reset_options(room, route=route, s_m=0.0))
            expert = env.unwrapped.route_expert(0.35, 0.6)
            while True:
                action = expert.act(info["pos"], info["yaw"])
                if 0.5 < info["edge_s"] < edge.length_m - 1.5:
                    hashes.append(obs["hash"])
                    steering.append(action[0])
                obs, _, terminated, truncated, info = env.step(action)
                if terminated or truncated or env.unwrapped.tracker.junctions_passed:
                    break
        env.close()
    return np.stack(hashes), np.asarray(steering)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--ensemble", action="store_true")
    parser.add_argument("--symmetric", action="store_true")
    parser.add_argument("--split", default="val", choices=("train", "val", "test"))
    parser.add_argument("--rooms", type=int, default=16)
    args = parser.parse_args()
    config = load_run_config(args.runs[0])
    hashes, expert = expert_frames(config.hash, to_mapping(config.env), args.split, args.rooms)
    obs = {"hash": hashes, "command": np.zeros(len(hashes), np.int64)}
    mirror = Mirror(config)

    def steer(run: str) -> np.ndarray:
        model = load_model(run)

        def predict(batch: dict) -> np.ndarray:  # in chunks: a CNN's activations on 5,000
            # raw frames at once would take gigabytes
            return np.concatenate(
                [
                    model.predict(
                        {k: v[i : i + 256] for k, v in batch.items()}, deterministic=True
                    )[0][:, 0]
                    for i in range(0, len(batch["command"]), 256)
                ]
            )

        plain = predict(obs)
        if not args.symmetric:
            return plain
        return (plain - predict(mirror.obs(obs))) / 2

    each = {run: steer(run) for run in args.runs}
    drivers = (
        {" + ".join(args.runs): np.mean(list(each.values()), axis=0)} if args.ensemble else each
    )
    curve = np.abs(expert) > 0.5
    print(
        f"{args.rooms} {args.split} rooms, {len(expert)} expert frames mid-edge; expert |steer| "
        f"{np.abs(expert).mean():.3f}" + (", mirror-averaged" if args.symmetric else "")
    )
    for name, driven in drivers.items():
        slope = float(np.polyfit(expert, driven, 1)[0])
        print(
            f"{name}: slope {slope:.3f}, gain 1/slope {1 / slope:.3f}; mean |error| "
            f"{np.abs(driven - expert).mean():.3f}, correlation {np.corrcoef(expert, driven)[0, 1]:.3f}; "
            f"where the expert steers > 0.5: |steer| {np.abs(driven[curve]).mean():.3f} against "
            f"{np.abs(expert[curve]).mean():.3f}"
        )


if __name__ == "__main__":
    main()
