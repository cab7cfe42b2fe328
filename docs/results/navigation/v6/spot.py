"""Where v5 seed 0 leaves the lane 1.2-1.7 m before a junction in validation rooms 1000005 and
1000006, whatever it is told and with or without the other branch's tape: a top-down picture
of each room (a debug view: the simulator's, never the policy's) with the car's trail, started
3 m before the junction as the trials are.

    MUJOCO_GL=egl python docs/results/navigation/v6/spot.py OUT_DIR
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from PIL import Image

from privnav.navigation import make_network_env, reset_options
from privnav.runs import load_model, load_run_config

RUN = "runs/nav/useful-v5-s0"
model, hash = load_model(RUN), load_run_config(RUN).hash
out = Path(sys.argv[1])
for room in (1000005, 1000006):
    env = make_network_env(hash, {"room": room}, max_steps=400)
    length = env.unwrapped.network.edges["loop-a"].length_m
    obs, info = env.reset(options=reset_options({"room": room}, edge="loop-a", s_m=length - 3.0))
    trail = [info["pos"]]
    for _ in range(400):
        action, _ = model.predict(obs, deterministic=True)
        obs, _, terminated, truncated, info = env.step(action)
        trail.append(info["pos"])
        if terminated or truncated:
            break
    print(
        f"room {room}: left the lane on {info['edge']} at {info['edge_s']:.2f} m, cte {info['cte']:+.3f}"
    )
    Image.fromarray(env.unwrapped.sim.render_top(np.array(trail))).save(
        out / f"junction-loss-{room}.png"
    )
    env.close()
