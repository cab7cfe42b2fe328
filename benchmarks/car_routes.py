"""Routes driven by a donkeycar ``Vehicle`` against ``privnav sim-server``: the car side of
``benchmarks/teach_repeat.py --vehicle``, in donkeycar's own environment (``.venv-donkey``:
numpy, networkx, onnxruntime; privnav's source on ``PYTHONPATH``, no torch, MuJoCo or
Gymnasium).

    .venv-donkey/bin/python benchmarks/car_routes.py JOB.json OUT.jsonl

``JOB.json`` names the server's ``port`` and ``scene``, the exported ``policy``, ``max_steps``
and the ``routes`` (each a ``map``, a ``goal`` place and a ``start`` [edge, metres]). For each
route the car is reset to its start and the vehicle runs SimCamera -> HashCamera ->
NavigatorPart -> HashPilot, the pilot's outputs driving the next frame, until the navigator
says the car has arrived (the pilot stops it) or ``max_steps``. One line a route goes to
``OUT.jsonl``: the simulator's telemetry at the last frame (position, edges driven), the
largest cross-track error and any collision on the way, what the navigator said, and each
part's median time a frame from donkeycar's own part profiler.
"""

from __future__ import annotations

import json
import sys
from typing import Any


class RouteLog:
    """The tub writer's place: keeps what the judge needs, and ends the drive on arrival."""

    def __init__(self, vehicle: Any, camera: Any, max_steps: int) -> None:
        self.vehicle, self.camera, self.max_steps = vehicle, camera, max_steps
        self.frames, self.max_cte, self.hit = 0, 0.0, "none"
        self.arrived, self.commands = False, []

    def run(self, command: str, arrived: bool) -> None:
        telemetry = self.camera.telemetry
        self.frames += 1
        self.max_cte = max(self.max_cte, abs(float(telemetry["cte"])))
        if telemetry["hit"] != "none":
            self.hit = telemetry["hit"]
        if not self.commands or self.commands[-1] != command:
            self.commands.append(command)
        if arrived or self.frames >= self.max_steps:
            self.arrived = bool(arrived)
            self.vehicle.on = False  # the loop ends after this frame; the pilot stopped the car


def drive(job: dict[str, Any], route: dict[str, Any]) -> dict[str, Any]:
    import numpy as np
    from donkeycar.vehicle import Vehicle

    from privnav.deploy import HashCamera, HashPilot, NavigatorPart, SimCamera

    vehicle = Vehicle()
    start = (str(route["start"][0]), float(route["start"][1]))
    camera = SimCamera(port=int(job["port"]), scene=str(job["scene"]), start=start)
    log = RouteLog(vehicle, camera, int(job["max_steps"]))
    parts = [
        (
            camera,
            ["pilot/angle", "pilot/throttle"],
            ["cam/image_array", "sim/pos", "sim/cte", "sim/hit"],
        ),
        (HashCamera(job["policy"]), ["cam/image_array"], ["cam/hash"]),
        (
            NavigatorPart(route["map"], goal=route["goal"], policy=job["policy"]),
            ["cam/hash"],
            ["nav/command", "nav/prior_steering", "nav/arrived", "nav/edge", "nav/s_m"],
        ),
        (
            HashPilot(job["policy"], from_hash=True),
            ["cam/hash", "nav/command", "nav/prior_steering", "nav/arrived"],
            ["pilot/angle", "pilot/throttle"],
        ),
        (log, ["nav/command", "nav/arrived"], []),
    ]
    for part, inputs, outputs in parts:
        vehicle.add(part, inputs=inputs, outputs=outputs)
    vehicle.start(rate_hz=1000)
    end = dict(camera.telemetry)
    part_ms = {
        type(part).__name__: round(float(np.median(record["times"][1:-1])) * 1e3, 3)
        for part, record in vehicle.profiler.records.items()
        if len(record["times"]) > 2
    }
    return {
        **{k: route[k] for k in route if k != "map"},
        "arrived": log.arrived,
        "frames": log.frames,
        "end_xy": [end["pos_x"], end["pos_z"]],
        "edges_driven": end["edges_driven"],
        "max_abs_cte_m": round(log.max_cte, 4),
        "hit": log.hit,
        "commands": log.commands,
        "part_ms": part_ms,
    }


def main(job_path: str, out_path: str) -> None:
    with open(job_path) as handle:
        job = json.load(handle)
    heavy = ("torch", "mujoco", "gymnasium", "stable_baselines3")
    for route in job["routes"]:
        row = drive(job, route)
        row["heavy_modules"] = sorted(m for m in sys.modules if m.split(".")[0] in heavy)
        with open(out_path, "a") as handle:
            handle.write(json.dumps(row) + "\n")
        print(
            f"{route.get('id', '')}: arrived {row['arrived']} in {row['frames']} frames", flush=True
        )


if __name__ == "__main__":
    main(*sys.argv[1:3])
