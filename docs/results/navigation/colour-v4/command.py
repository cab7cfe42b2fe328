"""Does a policy steer by the command where the command matters? On the expert's own drive
through every decision junction of the validation rooms (the expert drives, so every policy sees
the same frames), each frame where the told branch's label and another branch's differ by more
than 0.2 in steering: the policy's steering under the told command and under the other one.

Reports, per run: the command's effect, mean |policy(told) - policy(other)| over mean
|label(told) - label(other)| (1: the policy moves as far as the expert's labels, 0: it ignores
the command), and the share of frames where the policy under the told command is closer to the
told label than to the other label.

    MUJOCO_GL=egl python docs/results/navigation/colour-v4/command.py RUN [RUN ...]
"""

from __future__ import annotations

import glob
import sys

import numpy as np

from privnav.config import to_mapping
from privnav.navigation import load_network_map, make_network_env, reset_options
from privnav.runs import load_model, load_run_config

ROOMS = range(1000000, 1000016)

for run in sys.argv[1:]:
    model, config = load_model(run), load_run_config(run)
    base = to_mapping(config.env)
    moved, asked, closer, frames = [], [], 0, 0
    for room_id in ROOMS:
        edges = load_network_map(glob.glob(f"runs/nav-maps/*/{room_id}.npz")[0]).edges
        room = {**base, "room": room_id}
        env = make_network_env(config.hash, room, max_steps=400)
        for edge, spec in edges.items():
            if len(spec["successors"]) < 2:
                continue
            for branch in spec["successors"]:
                s_m = max(0.0, spec["length_m"] - 3.0)
                obs, info = env.reset(options=reset_options(room, route=[edge, branch], s_m=s_m))
                expert = env.unwrapped.route_expert()
                for _ in range(120):
                    told = expert.act(info["pos"], info["yaw"])
                    for command, label in expert.alternatives(info["pos"], info["yaw"]):
                        if abs(float(label[0]) - float(told[0])) <= 0.2:
                            continue
                        mine, _ = model.predict(obs, deterministic=True)
                        other, _ = model.predict({**obs, "command": command}, deterministic=True)
                        moved.append(abs(float(mine[0]) - float(other[0])))
                        asked.append(abs(float(told[0]) - float(label[0])))
                        closer += abs(mine[0] - told[0]) < abs(mine[0] - label[0])
                        frames += 1
                    obs, _, terminated, truncated, info = env.step(told)
                    if terminated or truncated:
                        break
        env.close()
    effect = np.mean(moved) / np.mean(asked) if frames else float("nan")
    print(
        f"{run} ({config.hash}): {frames} frames where the command matters; the command's "
        f"effect {effect:.2f} of the labels'; closer to the told label on {closer}/{frames} "
        f"({closer / max(frames, 1):.2f})",
        flush=True,
    )
