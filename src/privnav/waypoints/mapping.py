"""The robot's private map: the hashes of one reference lap and where along the loop each was.

:func:`drive_lap` drives one lap of ``privnav/RoomLoop-v0`` with the privileged pure-pursuit
expert (or any policy) and keeps only what the env emits — hashes — with the arc length and the
car's odometry (distance travelled per frame, as wheel encoders measure it). The map file
(:func:`save_map`) holds those arrays and a JSON header; never a frame.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.waypoints.mapfile import read_map_file, write_map_file
from privnav.waypoints.places import Waypoint

MAP_FORMAT = "privnav place map v1"


@dataclasses.dataclass(frozen=True)
class Lap:
    """What one driven lap leaves: hashes, true arc lengths and odometry, one row per frame."""

    hashes: NDArray[np.uint8]
    """``(N, C, H, W)`` the env's observations (the hash; never the frame)."""
    s_m: NDArray[np.float64]
    """True arc length of the car at each frame [m] (ground truth; a query lap's answer key)."""
    odometry_m: NDArray[np.float64]
    """Distance driven since the previous frame [m] (speed x frame time; 0 for the first)."""
    cte_m: NDArray[np.float64]
    completed: bool
    """The lap closed (progress >= 1) before the step limit, without leaving the lane."""


@dataclasses.dataclass(frozen=True)
class DriveSpec:
    """How a lap is driven: where it starts, which line it holds and how fast."""

    start: float = 0.0
    """Arc-length fraction of the start, in [0, 1)."""
    offset_m: float = 0.0
    """Lateral offset of the line driven (left positive) [m]."""
    throttle: float = 0.6
    """Constant throttle of the expert (0.6: about 1 m/s)."""
    max_steps: int = 3000


Policy = Callable[[NDArray[np.uint8], dict[str, Any]], NDArray[np.float32]]


def drive_lap(
    hash: str,
    env_config: Mapping[str, Any] | None = None,
    drive: DriveSpec | None = None,
    policy: Policy | None = None,
) -> Lap:
    """Drive one lap and keep its hashes; ``policy`` None is the expert on ``drive``'s line.

    Args:
        hash: the camera's hash spec (what the map and every query use).
        env_config: ``RoomLoopConfig`` fields (``preset``, ``scene`` overrides, ...).
        drive: start, line and speed (see :class:`DriveSpec`).
        policy: observation, info → action; for a trained policy instead of the expert.
    """
    import gymnasium as gym

    from privnav.envs import ROOM_LOOP_ID
    from privnav.sim import PurePursuitDriver

    drive = drive or DriveSpec()
    config = {"max_cte_m": 0.6, **dict(env_config or {}), "max_steps": drive.max_steps}
    env = gym.make(ROOM_LOOP_ID, hash=hash, **config)
    room = env.unwrapped
    expert = PurePursuitDriver(
        room.track,  # type: ignore[attr-defined]
        room.scene_config.car,  # type: ignore[attr-defined]
        throttle=drive.throttle,
        offset_m=drive.offset_m,
    )
    act = policy or (lambda obs, info: expert.act(info["pos"], info["yaw"]))
    dt = room.dt_s  # type: ignore[attr-defined]
    try:
        obs, info = env.reset(options={"start": drive.start, "lateral_m": drive.offset_m})
        hashes, s, odometry, cte = [obs], [info["s"]], [0.0], [info["cte"]]
        completed = False
        while True:
            obs, _, terminated, truncated, info = env.step(act(obs, info))
            if info["progress"] >= 1.0:
                completed = True
                break
            hashes.append(obs)
            s.append(info["s"])
            odometry.append(info["speed"] * dt)
            cte.append(info["cte"])
            if terminated or truncated:
                break
    finally:
        env.close()
    return Lap(
        np.stack(hashes),
        np.array(s),
        np.array(odometry),
        np.array(cte),
        completed,
    )


@dataclasses.dataclass(frozen=True)
class PlaceMap:
    """A reference lap's hashes and arc lengths, the loop's length, and the named waypoints."""

    hash: str
    hashes: NDArray[np.uint8]
    s_m: NDArray[np.float64]
    track_length_m: float
    waypoints: tuple[Waypoint, ...]
    room: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    """The ``RoomLoopConfig`` fields of the room it was made in."""

    def __post_init__(self) -> None:
        if len(self.hashes) != len(self.s_m) or len(self.s_m) < 2:
            raise ValueError(
                f"PlaceMap: needs >= 2 places and one arc length per hash; got {len(self.hashes)} "
                f"hashes and {len(self.s_m)} arc lengths"
            )


def save_map(place_map: PlaceMap, path: str | Path) -> Path:
    """Write ``path`` (``.npz``: ``hashes``, ``s_m`` and a JSON ``header``); never overwrites."""
    header = {
        "format": MAP_FORMAT,
        "hash": place_map.hash,
        "track_length_m": place_map.track_length_m,
        "room": dict(place_map.room),
        "waypoints": [dataclasses.asdict(w) for w in place_map.waypoints],
    }
    return write_map_file(path, header, hashes=place_map.hashes, s_m=place_map.s_m)


def load_map(path: str | Path) -> PlaceMap:
    """Read a map written by :func:`save_map`."""
    header, arrays = read_map_file(path, MAP_FORMAT)
    return PlaceMap(
        hash=header["hash"],
        hashes=arrays["hashes"],
        s_m=arrays["s_m"],
        track_length_m=float(header["track_length_m"]),
        waypoints=tuple(Waypoint(**w) for w in header["waypoints"]),
        room=header["room"],
    )
