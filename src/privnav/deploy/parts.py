"""donkeycar parts for navigating from hashes: the camera that hashes, and the navigator.

numpy and networkx only (no torch, no MuJoCo, no Gymnasium): they run beside donkeycar 5.3 on
the car. In a vehicle (``manage.py``)::

    from privnav.deploy import HashCamera, HashPilot, NavigatorPart

    V.add(HashCamera("driver.onnx"), inputs=["cam/image_array"], outputs=["cam/hash"])
    V.add(NavigatorPart("room.npz", goal="sofa", policy="driver.onnx"),
          inputs=["cam/hash", "nav/goal"],
          outputs=["nav/command", "nav/prior_steering", "nav/arrived", "nav/edge", "nav/s_m"])
    V.add(HashPilot("driver.onnx", from_hash=True),
          inputs=["cam/hash", "nav/command", "nav/prior_steering", "nav/arrived"],
          outputs=["pilot/angle", "pilot/throttle"], run_condition="run_pilot")

The camera's frame goes no further than :class:`HashCamera`: every later part, and anything a
tub records, sees the hash.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray


def _policy_metadata(policy: str | Path | None) -> dict[str, Any]:
    if policy is None:
        return {}
    from privnav.deploy.pilot import read_metadata

    return read_metadata(policy)


TURNS = ("left", "right", "straight")


def _is_turns(goal: str) -> bool:
    return str(goal).endswith(".txt")


def read_turns(path: str | Path) -> list[str]:
    """A goal's turns: one of :data:`TURNS` a line (blank lines and ``#`` comments skipped).

    Raises:
        ValueError: an unknown turn (names its line), or no turn at all.
    """
    turns = []
    for number, line in enumerate(Path(path).read_text().splitlines(), 1):
        turn = line.split("#", 1)[0].strip().lower()
        if not turn:
            continue
        if turn not in TURNS:
            raise ValueError(f"{path} line {number}: a turn must be one of {TURNS}; got {turn!r}")
        turns.append(turn)
    if not turns:
        raise ValueError(f"{path} lists no turn; one of {TURNS} a line")
    return turns


class HashCamera:
    """A donkeycar part: ``cam/image_array`` (H, W, 3) uint8 RGB in, ``cam/hash`` out; the frame
    is hashed at once and dropped (nothing image-sized is kept).

    Args:
        source: a policy exported by ``privnav export`` (its hash and camera size), or a hash
            spec (any frame size).
    """

    def __init__(self, source: str | Path) -> None:
        from privnav.hashes import make_hash

        self.frame_shape: tuple[int, int] | None = None
        if str(source).endswith(".onnx"):
            metadata = _policy_metadata(source)
            spec = metadata["hash"]
            self.frame_shape = (metadata["camera_height_px"], metadata["camera_width_px"])
        else:
            spec = str(source)
        self.hash = make_hash(spec)

    def run(self, image_array: NDArray[np.uint8] | None) -> NDArray[np.uint8] | None:
        """The frame's hash (``None`` while the camera has no frame yet).

        Raises:
            ValueError: a frame of another size than the policy's camera.
        """
        from privnav.hashes import to_grey

        if image_array is None:
            return None
        frame = np.asarray(image_array)
        if self.frame_shape is not None and tuple(frame.shape[:2]) != self.frame_shape:
            raise ValueError(
                f"HashCamera: the policy was trained on {self.frame_shape[0]}x"
                f"{self.frame_shape[1]} frames; got {frame.shape}"
            )
        return self.hash.encode(frame if self.hash.reads_colour else to_grey(frame, "HashCamera"))


class MapRecorder:
    """A donkeycar part for teaching a map: during a person's drive it records, each frame,
    the camera's hash (``cam/hash``), their steering and throttle (``user/angle``,
    ``user/throttle``) and their mark (``nav/mark``: ``junction``, ``place NAME`` or ``end``,
    from a button or a key; None most frames). It never records a frame: a row that is not the
    camera's hash is refused. :meth:`shutdown` (donkeycar calls it when the drive stops)
    writes ``path`` whole or not at all, never over another file; ``privnav navmap
    --from-drive`` makes the map.

    Args:
        path: the recording to write (``.npz``).
        source: the policy or hash spec the car's :class:`HashCamera` hashes by.
        fps: the vehicle loop's rate (metres come from the frame count at the taught speed).
        camera_px: (height, width) of the camera's frames where ``source`` is a hash spec
            (a policy says its own; default 120 x 160).
    """

    def __init__(
        self,
        path: str | Path,
        source: str | Path,
        fps: float = 15.0,
        camera_px: tuple[int, int] | None = None,
    ) -> None:
        from privnav.navigation.teach import DRIVE_FORMAT

        self.path = Path(path)
        if self.path.exists():
            raise FileExistsError(f"{self.path} exists; recordings are never overwritten")
        camera = HashCamera(source)
        height, width = camera.frame_shape or camera_px or (120, 160)
        self.shape = camera.hash.output_shape(height, width)
        self.header: dict[str, Any] = {
            "format": DRIVE_FORMAT,
            "hash": camera.hash.spec,
            "camera_height_px": height,
            "camera_width_px": width,
            "fps": float(fps),
            "marks": [],
        }
        self.hashes: list[NDArray[np.uint8]] = []
        self.controls: list[tuple[float, float]] = []

    def run(
        self,
        hash: NDArray[np.uint8] | None,
        angle: float | None,
        throttle: float | None,
        mark: str | None = None,
    ) -> None:
        """Record one frame (a frame without a hash yet is skipped; a mark with it too).

        Raises:
            ValueError: a row that is not the camera's hash (a frame, say).
        """
        if hash is None:
            return
        row = np.asarray(hash)
        if row.shape != self.shape or row.dtype != np.uint8:
            raise ValueError(
                f"MapRecorder: records the camera's uint8 hash {self.shape}, never a frame; "
                f"got {row.dtype} {row.shape}"
            )
        if mark:
            self.header["marks"].append([len(self.hashes), str(mark)])
        self.hashes.append(row.copy())
        self.controls.append((float(angle or 0.0), float(throttle or 0.0)))

    def shutdown(self) -> Path:
        """Write the recording (the drive so far)."""
        from privnav.waypoints.mapfile import write_map_file

        controls = np.asarray(self.controls, np.float32).reshape(-1, 2)
        return write_map_file(
            self.path,
            self.header,
            hashes=np.stack(self.hashes) if self.hashes else np.zeros((0, *self.shape), np.uint8),
            angle=controls[:, 0],
            throttle=controls[:, 1],
        )


class NavigatorPart:
    """A donkeycar part: the navigator on a map of hashes. ``cam/hash`` and ``nav/goal`` in;
    ``nav/command`` (for the pilot), ``nav/prior_steering`` (the map's steering where the car
    is believed to be; None on a map without it), ``nav/arrived``, and the pose estimate
    ``nav/edge`` and ``nav/s_m`` out.

    The goal is a place name on the map, or a text file of turns (``left``, ``right`` or
    ``straight``, one a line, one for each decision junction in the order the car meets them;
    the car stops before the junction after the last); it may change while driving (the belief
    of where the car is stays). With no goal the navigator only localises and commands
    ``follow``. Once it
    announces arrival it says ``arrived`` until the goal changes, and :class:`HashPilot`
    stops the car.

    Args:
        map_path: a map made by ``privnav navmap`` (of this room, with this hash).
        goal: the first goal (or None: wait for ``nav/goal``).
        policy: the exported policy the car drives by: the map must hold its hash, and the
            commands come as far before a junction as it was trained with.
        on_announcement: called with what the navigator says when its plan changes.
    """

    def __init__(
        self,
        map_path: str | Path,
        goal: str | None = None,
        policy: str | Path | None = None,
        on_announcement: Any = None,
    ) -> None:
        from privnav.navigation.map import load_network_map
        from privnav.navigation.navigator import Navigator
        from privnav.sim.network import ANNOUNCE_M

        self.map = load_network_map(map_path)
        metadata = _policy_metadata(policy)
        if metadata and metadata["hash"] != self.map.hash:
            raise ValueError(
                f"NavigatorPart: the map holds {self.map.hash!r} hashes; the policy sees "
                f"{metadata['hash']!r}: make the map with the driver's hash (privnav navmap)"
            )
        announce_m = float(metadata.get("announce_m", ANNOUNCE_M))
        first = goal if goal is not None and not _is_turns(goal) else self.map.places[0].name
        self.navigator = Navigator(self.map, first, announce_m=announce_m)
        self.goal: str | None = None
        self.turns: list[str] | None = None
        """The turns of a goal given as a list of them (None: a place, or no goal)."""
        self._turns_done = 0
        self.arrived = False
        if goal is not None:
            self._set_goal(goal)
        self.on_announcement = on_announcement
        self.said: list[str] = []

    def run(
        self, hash: NDArray[np.uint8] | None, goal: str | None = None
    ) -> tuple[str, float | None, bool, str | None, float | None]:
        """One control step: (command, prior steering, arrived, edge, metres along it).

        Raises:
            ValueError: a goal the map has no place of (the message lists them).
        """
        if goal is not None and goal != self.goal:
            self._set_goal(goal)
        if hash is None:
            return "follow", None, self.arrived, None, None
        if self.goal is None:
            edge, s_m = self.navigator.localise(hash)
            return "follow", self._prior(), False, edge, s_m
        if self.turns is not None:
            decision, self._turns_done = self.navigator.step_turns(
                hash, self.turns, self._turns_done
            )
        else:
            decision = self.navigator.step(hash)
        if decision.announcement:
            self.said.append(decision.announcement)
            if self.on_announcement is not None:
                self.on_announcement(decision.announcement)
        self.arrived = self.arrived or decision.arrived
        command = "follow" if self.arrived else decision.command
        return command, self._prior(), self.arrived, decision.edge, decision.s_m

    def _set_goal(self, goal: str) -> None:
        if _is_turns(goal):
            self.turns, self._turns_done = read_turns(goal), 0
        else:
            self.navigator.set_goal(goal)
            self.turns = None
        self.goal, self.arrived = goal, False

    def _prior(self) -> float | None:
        return self.navigator.prior_steering() if self.map.steering is not None else None


__all__ = ["TURNS", "HashCamera", "MapRecorder", "NavigatorPart", "read_turns"]
