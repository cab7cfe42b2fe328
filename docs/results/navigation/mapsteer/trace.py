"""One route of the map prior's driver, frame by frame: where the navigator believes the car is
(edge, metres, confidence), where it is, its cross-track error, the prior (the mapping
expert's steering under the belief) and the policy's steering (3 seeds of v18, mirror-averaged,
gain 1.15) before the blend.

    python docs/results/navigation/mapsteer/trace.py ROOM PAIR W [--every 3]

ROOM, PAIR: a validation room's seeded (start, goal) pair as ``benchmarks/navigation.py`` draws
it; W: ``map_steer``. Frames where |cte| > 0.1 m are all printed, others every ``--every``.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[4] / "benchmarks"))

import navigation as bench  # noqa: E402  (benchmarks/navigation.py: its maps and pairs)

from privnav import navigation  # noqa: E402
from privnav.config import to_mapping  # noqa: E402
from privnav.runs import load_run_config  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("room", type=int)
    parser.add_argument("pair", type=int)
    parser.add_argument("w", type=float)
    parser.add_argument("--every", type=int, default=3)
    args = parser.parse_args()
    runs = [f"runs/nav/colour-v18-s{s}" for s in range(3)]
    config = load_run_config(runs[0])
    room = {**to_mapping(config.env), "room": args.room}
    network_map = bench._map(config.hash, room, Path("runs/nav-maps-steer"))
    start, goal = bench._pairs(network_map, args.room, 4)[args.pair]
    frames: list[dict] = []
    step, drive_to = navigation.Navigator.step, navigation.drive_to

    def watched_step(self, hash, advance=1.0):
        decision = step(self, hash, advance)
        frames.append(
            {
                "believed": (decision.edge, round(decision.s_m, 2)),
                "confidence": round(self.confidence, 2),
                "prior": round(self.prior_steering(), 3),
            }
        )
        return decision

    def watched_drive(env, room, network_map, goal, act, *rest, **options):
        def watched_act(obs, info):
            action = act(obs, info)
            frames[-1].update(
                true=(info["edge"], round(info["edge_s"], 2)),
                cte=round(info["cte"], 3),
                policy=round(float(action[0]), 3),
            )
            return action

        return drive_to(env, room, network_map, goal, watched_act, *rest, **options)

    navigation.Navigator.step = watched_step
    navigation.drive_to = watched_drive
    result = navigation.navigate(
        runs, network_map, goal, start=start, max_steps=2500, room=room, symmetric=True,
        steer_gain=1.15, map_steer=args.w,
    )  # fmt: skip
    print(
        f"room {args.room} pair {args.pair}: {start} to {goal}, map_steer {args.w}: success "
        f"{result['success']}, max |cte| {result['max_abs_cte_m']} m, driven {result['driven']}"
    )
    for i, frame in enumerate(frames):
        if i % args.every == 0 or abs(frame.get("cte", 0.0)) > 0.1:
            print(i, frame)


if __name__ == "__main__":
    main()
