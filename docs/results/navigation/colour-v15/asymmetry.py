"""How far v15's policies are from mirror-symmetric: on map frames of test rooms, the steering
for a frame against the steering for its mirror (negated back), under each command.

    python docs/results/navigation/colour-v15/asymmetry.py MAPS_DIR RUN [RUN ...] [--rooms 4] [--split val]

Per run: the mean |steer(h, c) + steer(mirror h, swap c)| / 2 (0: symmetric; the half-difference
the mirror-averaged driver removes), the mean signed lean (steer + mirrored steer) / 2, and the
mean |steer| for scale; over the first frames (200 a map) of the first ``--rooms`` maps of the test rooms (or
``--split val``: the validation rooms).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from privnav.dagger import Mirror
from privnav.navigation import load_network_map
from privnav.runs import load_model, load_run_config
from privnav.sim.network import COMMANDS

args = sys.argv[1:]
rooms = 4
if "--rooms" in args:
    k = args.index("--rooms")
    rooms, args = int(args[k + 1]), args[:k] + args[k + 2 :]
split = "test"
if "--split" in args:
    k = args.index("--split")
    split, args = args[k + 1], args[:k] + args[k + 2 :]
maps = sorted(Path(args[0]).glob(("2" if split == "test" else "1") + "*.npz"))[:rooms]
hashes = np.concatenate([load_network_map(m).hashes[:200] for m in maps])
for run in args[1:]:
    config, model = load_run_config(run), load_model(run)
    mirror = Mirror(config)
    gaps, leans, scale = [], [], []
    for c in range(len(COMMANDS)):
        obs = {"hash": hashes, "command": np.full(len(hashes), c)}
        plain = model.predict(obs, deterministic=True)[0][:, 0]
        flipped = model.predict(mirror.obs(obs), deterministic=True)[0][:, 0]
        gaps.append(np.abs(plain + flipped) / 2)
        leans.append((plain + flipped) / 2)
        scale.append(np.abs(plain))
    print(
        f"{run}: {len(maps)} {split}-room maps, {len(hashes)} frames x {len(COMMANDS)} commands: "
        f"asymmetry |s + s_mirror|/2 {np.mean(gaps):.3f}, lean (s + s_mirror)/2 "
        f"{np.mean(leans):+.3f}, |steer| {np.mean(scale):.3f}"
    )
