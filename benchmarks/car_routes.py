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

A job with a ``teach`` entry is a teach drive instead: the car is reset onto the drive's route
with the server's ``teacher`` on, and the vehicle runs SimCamera -> HashCamera ->
ScriptedPerson -> MapRecorder, the person's steering and throttle driving the next frame. The
person plays the human: the teacher's steering with Gaussian noise, and the marks pressed by
hand, each up to ``jitter_m`` early or late. One line goes to ``OUT.jsonl``: the recording, its
frames and marks, the speed a stopwatch would give, and why the drive failed, if it did.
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


class ScriptedPerson:
    """The person of a teach drive, in the simulator: steers as the server's teacher (the route
    expert) with Gaussian noise ``noise``, keeps its throttle, and presses ``junction`` at each
    change of edge, ``place NAME`` beside each place (on the first pass of its edge) and ``end``
    at the drive's end, each but the last up to ``jitter_m`` early or late (uniform; one mark a
    frame). Stops the vehicle at the end, or where the car leaves the lane (``max_cte_m``) or
    hits something (``failure`` says where)."""

    def __init__(self, vehicle: Any, camera: Any, teach: dict[str, Any]) -> None:
        import numpy as np

        self.vehicle, self.camera = vehicle, camera
        self.drive, self.lengths = list(teach["drive"]), dict(teach["lengths"])
        self.noise, self.max_cte_m = float(teach["noise"]), float(teach["max_cte_m"])
        self.rng = rng = np.random.default_rng(teach["seed"])
        jitter = float(teach["jitter_m"])
        due = []  # (pass of the drive, metres along that pass's edge, mark)
        for k in range(len(self.drive) - 1):
            early_late = rng.uniform(-jitter, jitter)
            if early_late < 0:  # before the car leaves edge k
                due.append((k, self.lengths[self.drive[k]] + early_late, "junction"))
            else:
                due.append((k + 1, early_late, "junction"))
        for name, edge, s_m in teach["places"]:
            at = min(max(s_m + rng.uniform(-jitter, jitter), 0.0), self.lengths[edge])
            due.append((self.drive.index(edge), at, f"place {name}"))
        self.due = sorted(due)
        self.passes, self.edge = 0, camera.telemetry["edge"]
        self.speeds: list[float] = []
        self.failure: str | None = None
        self.ended = False

    def run(self) -> tuple[float, float, str | None]:
        import numpy as np

        t = self.camera.telemetry
        if t["edge"] != self.edge:
            self.passes, self.edge = self.passes + 1, t["edge"]
        self.speeds.append(float(t["speed"]))
        angle = float(np.clip(t["teacher_steering"] + self.rng.normal(0.0, self.noise), -1, 1))
        throttle = float(t["teacher_throttle"])
        mark = None
        if self.due and (self.due[0][0], self.due[0][1]) <= (self.passes, float(t["edge_s"])):
            mark = self.due.pop(0)[2]
        elif not self.due and self.passes >= len(self.drive) - 1:
            if float(t["edge_s"]) >= self.lengths[self.drive[-1]] - 0.3:
                mark, self.ended = "end", True
        if abs(float(t["cte"])) > self.max_cte_m or t["hit"] != "none":
            self.failure = f"left the lane at {t['edge']} ({t['cte']:+.2f} m, hit {t['hit']})"
        elif self.passes >= len(self.drive):
            self.failure = f"drove past the drive's last edge, onto {t['edge']}"
        if self.ended or self.failure:
            self.vehicle.on = False
        return angle, throttle, mark


def teach(job: dict[str, Any]) -> dict[str, Any]:
    """One teach drive, recorded by :class:`privnav.deploy.MapRecorder`."""
    import numpy as np
    from donkeycar.vehicle import Vehicle

    from privnav.deploy import HashCamera, MapRecorder, SimCamera

    spec = job["teach"]
    vehicle = Vehicle()
    reset = {"route": spec["drive"], "s_m": 0.0, "teacher": True}
    camera = SimCamera(port=int(job["port"]), scene=str(job["scene"]), reset=reset)
    person = ScriptedPerson(vehicle, camera, spec)
    recorder = MapRecorder(spec["recording"], job["policy"])
    parts = [
        (camera, ["user/angle", "user/throttle"], ["cam/image_array", "sim/pos", "sim/cte", "sim/hit"]),
        (HashCamera(job["policy"]), ["cam/image_array"], ["cam/hash"]),
        (person, [], ["user/angle", "user/throttle", "nav/mark"]),
        (recorder, ["cam/hash", "user/angle", "user/throttle", "nav/mark"], []),
    ]  # fmt: skip
    for part, inputs, outputs in parts:
        vehicle.add(part, inputs=inputs, outputs=outputs)
    vehicle.start(rate_hz=1000, max_loop_count=int(job["max_steps"]))
    return {
        "recording": spec["recording"],
        "frames": len(recorder.hashes),
        "marks": len(recorder.header["marks"]),
        "ended": person.ended,
        "failure": person.failure
        or (None if person.ended else f"not done in {job['max_steps']} frames"),
        "speed_m_s": float(np.median(person.speeds[20:])) if len(person.speeds) > 20 else None,
    }


def main(job_path: str, out_path: str) -> None:
    with open(job_path) as handle:
        job = json.load(handle)
    heavy = ("torch", "mujoco", "gymnasium", "stable_baselines3")
    if "teach" in job:
        row = teach(job)
        row["heavy_modules"] = sorted(m for m in sys.modules if m.split(".")[0] in heavy)
        with open(out_path, "a") as handle:
            handle.write(json.dumps(row) + "\n")
        print(f"teach drive: {row['frames']} frames, {row['marks']} marks, {row['failure']}")
        return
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
