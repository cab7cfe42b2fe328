"""Drive privnav's ``HashPilot`` inside a real ``donkeycar.vehicle.Vehicle`` loop.

Run by ``tests/test_deploy.py`` in the separate environment that ``make test`` builds
(``.venv-donkey``: donkeycar 5.3, which pins numpy < 2, with onnxruntime; privnav's source on
``PYTHONPATH``, no torch, no MuJoCo)::

    python tests/donkey_vehicle.py POLICY.onnx FRAMES.npy OUT.json
    python tests/donkey_vehicle.py --navigate POLICY.onnx MAP.npz GOAL FRAMES.npy OUT.json
    python tests/donkey_vehicle.py --sim PORT POLICY.onnx STEPS OUT.json

With ``--sim`` the camera is a car in ``privnav sim-server`` (another process, privnav's own
environment): the loop is closed, the pilot's outputs drive the car the next frame comes from.
Otherwise a camera part replays recorded RGB frames as ``cam/image_array``, the pilot turns each into
``pilot/angle`` and ``pilot/throttle``, and a recorder part (the role of donkeycar's tub writer)
keeps what reaches it. OUT.json holds the recorded actions, what the recorder was handed, the
numpy version and which heavy modules were loaded.
"""

from __future__ import annotations

import json
import sys
from typing import Any

HASH_SPECS = (
    "patch:segment=8",
    "hline:segment=8,agc=1",
    "hvline:segment=8,regions=4,bin=8",
    "random-lines:lines=64",
    "random-circles:circles=64,bin=16",
)
"""Checked beside the pilot's own hash: one of every family, with AGC and other bins."""


class ReplayCamera:
    """A donkeycar camera part: one recorded frame per loop, then ``None`` (no frame yet)."""

    def __init__(self, frames: Any) -> None:
        self.frames = list(frames)

    def run(self) -> Any:
        return self.frames.pop(0) if self.frames else None


class Recorder:
    """A donkeycar part in the tub writer's place: records the pilot's outputs."""

    def __init__(self) -> None:
        self.rows: list[dict[str, Any]] = []

    def run(self, angle: float, throttle: float) -> None:
        self.rows.append(
            {
                "angle": angle,
                "throttle": throttle,
                "types": [type(angle).__name__, type(throttle).__name__],
            }
        )


def main(policy: str, frames_path: str, out: str) -> None:
    import numpy as np
    from donkeycar.vehicle import Vehicle

    from privnav.deploy import HashPilot

    frames = np.load(frames_path)
    vehicle = Vehicle()
    recorder = Recorder()
    vehicle.add(ReplayCamera(frames), outputs=["cam/image_array"])
    vehicle.add(
        HashPilot(policy), inputs=["cam/image_array"], outputs=["pilot/angle", "pilot/throttle"]
    )
    vehicle.add(recorder, inputs=["pilot/angle", "pilot/throttle"])
    vehicle.start(rate_hz=100, max_loop_count=len(frames))
    from privnav.hashes import make_hash

    heavy = ("torch", "mujoco", "gymnasium", "stable_baselines3", "matplotlib")
    result = {
        "actions": [[r["angle"], r["throttle"]] for r in recorder.rows],
        "recorded_types": sorted({t for r in recorder.rows for t in r["types"]}),
        "numpy": np.__version__,
        # every hash family on the first frame: the car's numpy must count as training's did
        "counts": {spec: make_hash(spec).counts(frames[0]).tolist() for spec in HASH_SPECS},
        "heavy_modules": sorted(m for m in sys.modules if m.split(".")[0] in heavy),
    }
    with open(out, "w") as handle:
        json.dump(result, handle)


class NavRecorder:
    """The tub writer's place in a navigating vehicle: what the navigator and pilot output."""

    def __init__(self) -> None:
        self.rows: list[dict[str, Any]] = []

    def run(self, command: str, arrived: bool, angle: float, throttle: float) -> None:
        self.rows.append(
            {"command": command, "arrived": bool(arrived), "angle": angle, "throttle": throttle}
        )


def navigate(policy: str, map_path: str, goal: str, frames_path: str, out: str) -> None:
    """The navigating vehicle: camera -> HashCamera -> NavigatorPart -> HashPilot."""
    import numpy as np
    from donkeycar.vehicle import Vehicle

    from privnav.deploy import HashCamera, HashPilot, NavigatorPart

    frames = np.load(frames_path)
    vehicle = Vehicle()
    recorder = NavRecorder()
    vehicle.add(ReplayCamera(frames), outputs=["cam/image_array"])
    vehicle.add(HashCamera(policy), inputs=["cam/image_array"], outputs=["cam/hash"])
    vehicle.add(
        NavigatorPart(map_path, goal=goal, policy=policy),
        inputs=["cam/hash", "nav/goal"],
        outputs=["nav/command", "nav/prior_steering", "nav/arrived", "nav/edge", "nav/s_m"],
    )
    vehicle.add(
        HashPilot(policy, from_hash=True),
        inputs=["cam/hash", "nav/command", "nav/prior_steering", "nav/arrived"],
        outputs=["pilot/angle", "pilot/throttle"],
    )
    vehicle.add(recorder, inputs=["nav/command", "nav/arrived", "pilot/angle", "pilot/throttle"])
    vehicle.start(rate_hz=100, max_loop_count=len(frames))
    heavy = ("torch", "mujoco", "gymnasium", "stable_baselines3", "matplotlib")
    result = {
        "rows": recorder.rows,
        "numpy": np.__version__,
        "heavy_modules": sorted(m for m in sys.modules if m.split(".")[0] in heavy),
    }
    with open(out, "w") as handle:
        json.dump(result, handle)


class SimRecorder:
    """The tub writer's place in a vehicle driving in ``privnav sim-server``."""

    def __init__(self) -> None:
        self.rows: list[dict[str, Any]] = []
        self.hashes: list[Any] = []

    def run(self, hashed: Any, pos: Any, cte: float, angle: float, throttle: float) -> None:
        self.hashes.append(hashed)
        self.rows.append({"pos": list(pos), "cte": cte, "angle": angle, "throttle": throttle})


class EndButton:
    """The person's button: ``end`` pressed on the last of ``frames`` loops."""

    def __init__(self, frames: int) -> None:
        self.left = frames

    def run(self) -> str | None:
        self.left -= 1
        return "end" if self.left == 0 else None


def drive_sim(port: str, policy: str, steps: str, out: str) -> None:
    """SimCamera -> HashCamera -> HashPilot, the pilot's outputs back to the car; a
    MapRecorder records the drive as a teach drive would (``OUT.drive.npz``, ``end`` marked on
    the last frame)."""
    import numpy as np
    from donkeycar.vehicle import Vehicle

    from privnav.deploy import HashCamera, HashPilot, MapRecorder, SimCamera

    vehicle = Vehicle()
    recorder = SimRecorder()
    vehicle.add(
        SimCamera(port=int(port)),
        inputs=["pilot/angle", "pilot/throttle"],
        outputs=["cam/image_array", "sim/pos", "sim/cte", "sim/hit"],
    )
    vehicle.add(HashCamera(policy), inputs=["cam/image_array"], outputs=["cam/hash"])
    vehicle.add(
        HashPilot(policy, from_hash=True),
        inputs=["cam/hash"],
        outputs=["pilot/angle", "pilot/throttle"],
    )
    vehicle.add(
        recorder, inputs=["cam/hash", "sim/pos", "sim/cte", "pilot/angle", "pilot/throttle"]
    )
    vehicle.add(EndButton(int(steps)), outputs=["user/mark"])
    vehicle.add(
        MapRecorder(out + ".drive.npz", policy),
        inputs=["cam/hash", "pilot/angle", "pilot/throttle", "user/mark"],
    )
    vehicle.start(rate_hz=200, max_loop_count=int(steps))
    np.save(out + ".hashes.npy", np.stack(recorder.hashes))
    heavy = ("torch", "mujoco", "gymnasium", "stable_baselines3", "matplotlib")
    result = {
        "rows": recorder.rows,
        "heavy_modules": sorted(m for m in sys.modules if m.split(".")[0] in heavy),
    }
    with open(out, "w") as handle:
        json.dump(result, handle)


if __name__ == "__main__":
    if sys.argv[1] == "--navigate":
        navigate(*sys.argv[2:7])
    elif sys.argv[1] == "--sim":
        drive_sim(*sys.argv[2:6])
    else:
        main(*sys.argv[1:4])
