"""Re-drive routes the navigator ended early and trace, frame by frame, where it believed the
car was against where the car was (validation routes: a diagnosis, not a result).

    python docs/results/navigation/arrival/trace.py ROUTES.jsonl MAPS OUT.jsonl [--all]
    python docs/results/navigation/arrival/trace.py --summary OUT.jsonl

ROUTES.jsonl: a benchmarks/navigation.py routes file; MAPS: its --maps folder. Each early route
(arrival.py's rule; ``--all``: every route) is driven again, the same start, goal, policy and
seed (the drive is deterministic), and one line per route is written: per frame the true edge,
metres and cross-track error, the estimate's edge and metres, and the navigator's confidence.
"""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, "benchmarks")

import numpy as np
from navigation import _map

import privnav.navigation as nav


def early(route: dict) -> bool:
    """arrival.py's rule: arrival announced more than 0.5 m from the goal, the lane kept, no
    wrong branch, no collision."""
    return (
        route["arrived"]
        and route["distance_to_goal_m"] > 0.5
        and route["max_abs_cte_m"] <= 0.2
        and route["hit"] == "none"
        and all(j["taken"] in (None, j["intended"]) for j in route["junctions"])
    )


def trace(row: dict, maps: Path) -> dict:
    import torch

    from privnav.runs import load_model, load_run_config

    config = load_run_config(row["driver"])
    from privnav.config import to_mapping

    room = {**to_mapping(config.env), "room": row["room"]}
    network_map = _map(config.hash, room, maps)
    model = load_model(row["driver"])
    torch.set_num_threads(1)
    frames: list[dict] = []
    truth: list[dict] = []

    class Traced(nav.Navigator):
        def step(self, hash, advance=1.0):
            decision = super().step(hash, advance)
            frames.append(
                {"est": [decision.edge, round(decision.s_m, 3)], "conf": round(self.confidence, 3)}
            )
            return decision

    def act(obs, info):
        truth.append(
            {
                "edge": info["edge"],
                "s": round(float(info["edge_s"]), 3),
                "cte": round(float(info["cte"]), 3),
            }
        )
        action, _ = model.predict(obs, deterministic=True)
        return np.asarray(action, np.float32)

    env = nav.make_network_env(config.hash, room, max_steps=2500, announce_m=config.env.announce_m)
    original, nav.Navigator = nav.Navigator, Traced
    try:
        result = nav.drive_to(
            env, room, network_map, row["goal"], act, tuple(row["start"]), 0, 2500
        )
    finally:
        nav.Navigator = original
        env.close()
    goal = network_map.place(row["goal"])
    return {
        "room": row["room"],
        "pair": row["pair"],
        "driver": row["driver"],
        "network": row["network"],
        "goal": [goal.edge, round(goal.s_m, 3)],
        "same_as_logged": result["distance_to_goal_m"] == row["distance_to_goal_m"],
        "distance_to_goal_m": result["distance_to_goal_m"],
        "frames": [
            {**f, **t}
            for f, t in zip(
                frames,
                truth + [{"edge": result["ended_on"][0], "s": result["ended_on"][1], "cte": None}],
                strict=False,
            )
        ],
    }


def summary(path: Path) -> None:
    """Per traced route: frames, the estimate's last move, and how far past the goal it lay
    when arrival was announced."""
    past = []
    print("| room | pair | network | frames | last move of the estimate | estimate past the goal |")
    print("|---|---:|---|---:|---:|---:|")
    for line in path.read_text().splitlines():
        t = json.loads(line)
        last, prev = t["frames"][-1], t["frames"][-2]
        move = last["est"][1] - prev["est"][1] if last["est"][0] == prev["est"][0] else math.nan
        past.append(last["est"][1] - t["goal"][1] if last["est"][0] == t["goal"][0] else math.nan)
        print(
            f"| {t['room']} | {t['pair']} | {t['network']} | {len(t['frames'])} | {move:+.2f} m "
            f"| {past[-1]:+.2f} m |"
        )
    print(
        f"\n{len(past)} routes, reproduced as logged: the estimate lay more than 0.5 m past the "
        f"goal on {sum(p > 0.5 for p in past)}; median {float(np.nanmedian(past)):.2f} m"
    )


def main() -> None:
    if sys.argv[1] == "--summary":
        summary(Path(sys.argv[2]))
        return
    routes, maps, out = Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3])
    rows = [json.loads(line) for line in routes.read_text().splitlines()]
    chosen = rows if "--all" in sys.argv else [r for r in rows if early(r)]
    done = set()
    if out.is_file():
        done = {(t["room"], t["pair"]) for t in map(json.loads, out.read_text().splitlines())}
    with out.open("a") as log:
        for row in chosen:
            if (row["room"], row["pair"]) in done:
                continue
            log.write(json.dumps(trace(row, maps)) + "\n")
            log.flush()
            print(row["room"], row["pair"], flush=True)


if __name__ == "__main__":
    main()
