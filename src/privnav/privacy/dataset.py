"""Attack datasets: raw grey frames from many procedurally different rooms, split by room.

These are the only files privnav ever writes raw frames to. They exist to measure what an
attacker could rebuild from a hash, and their ``metadata.json`` says so. Hashes are computed
from the frames when an attack runs, so one dataset serves every hash.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.sim.layout import person_pose
from privnav.sim.scene import CameraConfig, SceneConfig
from privnav.sim.track import TrackConfig
from privnav.sim.world import RoomSim

SPLITS = ("train", "val", "test")
VISIBLE_PIXELS = 30
"""A person counts as "in view" when hiding it changes at least this many pixels."""


@dataclasses.dataclass(frozen=True)
class DatasetConfig:
    """How many rooms and frames, and the camera that takes them."""

    rooms: tuple[int, int, int] = (24, 4, 6)
    """Rooms in the train, validation and test splits (disjoint)."""
    frames_per_room: int = 200
    seed: int = 0
    """Seeds the rooms (room i of the dataset is room seed ``1000·seed + i``) and the poses."""
    height_px: int = 120
    width_px: int = 160
    off_track_fraction: float = 0.3
    """Share of poses anywhere in the free space of the room instead of on the lane."""
    towards_person_fraction: float = 0.5
    """Share of poses turned towards the person, so about half the frames show them."""

    def __post_init__(self) -> None:
        if len(self.rooms) != 3 or any(r < 1 for r in self.rooms):
            raise ValueError(
                f"DatasetConfig: rooms must be three counts >= 1 (train, val, test); got {self.rooms!r}"
            )
        if self.frames_per_room < 1:
            raise ValueError(
                f"DatasetConfig: frames_per_room must be >= 1; got {self.frames_per_room!r}"
            )
        for key in ("off_track_fraction", "towards_person_fraction"):
            if not 0.0 <= getattr(self, key) <= 1.0:
                raise ValueError(
                    f"DatasetConfig: {key} must be in [0, 1]; got {getattr(self, key)!r}"
                )


def random_room(room_seed: int, camera: CameraConfig) -> SceneConfig:
    """A procedurally different room: loop shape, furniture, textures and the person all vary."""
    rng = np.random.default_rng([room_seed, 7])
    track = TrackConfig(
        scale_x_m=float(rng.uniform(2.7, 3.1)),
        scale_y_m=float(rng.uniform(2.0, 2.35)),
        harmonics=(
            (2, float(rng.uniform(0.0, 0.12)), float(rng.uniform(0, 2 * math.pi))),
            (3, float(rng.uniform(0.1, 0.2)), float(rng.uniform(0, 2 * math.pi))),
        ),
    )
    return SceneConfig(
        seed=room_seed,
        texture_richness=float(rng.uniform(0.3, 1.0)),
        n_obstacles=int(rng.integers(5, 12)),
        person=True,
        track=track,
        camera=camera,
    )


def _poses(
    sim: RoomSim, rng: np.random.Generator, n: int, config: DatasetConfig
) -> list[tuple[float, float, float, bool]]:
    track, scene = sim.track, sim.scene
    person = person_pose(scene, track)
    person_s = track.project(*person).s_m
    poses: list[tuple[float, float, float, bool]] = []
    while len(poses) < n:
        off_track = rng.random() < config.off_track_fraction
        towards = rng.random() < config.towards_person_fraction
        if off_track:
            x = float(rng.uniform(-scene.room_x_m / 2 + 0.3, scene.room_x_m / 2 - 0.3))
            y = float(rng.uniform(-scene.room_y_m / 2 + 0.3, scene.room_y_m / 2 - 0.3))
            yaw = float(rng.uniform(-math.pi, math.pi))
        else:
            s = (
                person_s - float(rng.uniform(0.5, 3.0))
                if towards
                else float(rng.uniform(0, track.length_m))
            )
            x, y, yaw = track.pose_at(s, float(rng.uniform(-1, 1)) * track.half_width_m)
            yaw += float(rng.normal(0, 0.15))
        if towards:
            yaw = math.atan2(person[1] - y, person[0] - x) + float(rng.normal(0, 0.3))
        sim.set_car_pose(x, y, yaw)
        if sim.touching():  # inside furniture or a wall: not a pose a robot can take
            continue
        poses.append((x, y, yaw, off_track))
    return poses


def generate_dataset(out: str | Path, config: DatasetConfig, progress: bool = True) -> Path:
    """Render the train/val/test splits into ``out`` (``<split>.npz`` and ``metadata.json``).

    Each ``.npz`` holds ``frames`` uint8 ``(N, H, W)``, ``person`` bool ``(N,)`` (a person is in
    view), ``room`` int ``(N,)``, ``pose`` float ``(N, 3)`` (x, y, yaw) and ``on_track`` bool.

    Raises:
        FileExistsError: ``out`` already holds a dataset (datasets are never overwritten).
    """
    from privnav.hashes import rgb_to_grey

    out = Path(out)
    if (out / "metadata.json").exists():
        raise FileExistsError(f"{out} already holds a dataset; choose another --out")
    out.mkdir(parents=True, exist_ok=True)
    camera = CameraConfig(height_px=config.height_px, width_px=config.width_px)
    rng = np.random.default_rng([config.seed, 11])
    room_index = 0
    counts: dict[str, Any] = {}
    total = sum(config.rooms) * config.frames_per_room
    bar = _progress(total, progress)
    for split, n_rooms in zip(SPLITS, config.rooms, strict=True):
        frames, person, rooms, poses, on_track = [], [], [], [], []
        for _ in range(n_rooms):
            room_seed = 1000 * config.seed + room_index
            room_index += 1
            sim = RoomSim(random_room(room_seed, camera))
            for x, y, yaw, off in _poses(sim, rng, config.frames_per_room, config):
                sim.set_car_pose(x, y, yaw)
                with_person = rgb_to_grey(sim.render_camera())
                without = rgb_to_grey(sim.render_camera(hide_person=True))
                frames.append(with_person)
                person.append(int(np.count_nonzero(with_person != without)) >= VISIBLE_PIXELS)
                rooms.append(room_seed)
                poses.append((x, y, yaw))
                on_track.append(not off)
                bar.update(1)
            sim.close()
        np.savez_compressed(
            out / f"{split}.npz",
            frames=np.stack(frames),
            person=np.array(person),
            room=np.array(rooms),
            pose=np.array(poses),
            on_track=np.array(on_track),
        )
        counts[split] = {
            "frames": len(frames),
            "rooms": n_rooms,
            "person_in_view": int(np.sum(person)),
        }
    bar.close()
    metadata = {
        "kind": "privnav attack dataset",
        "contains_raw_frames": True,
        "warning": "RAW CAMERA FRAMES. Written only by `privnav privacy dataset`, to measure what an "
        "attacker can rebuild from hashes. Never an input to navigation.",
        "config": dataclasses.asdict(config),
        "frame_shape": [config.height_px, config.width_px],
        "splits": counts,
    }
    (out / "metadata.json").write_text(json.dumps(metadata, indent=2) + "\n")
    return out


def _progress(total: int, enabled: bool) -> Any:
    from tqdm import tqdm

    return tqdm(total=total, desc="rendering attack dataset", unit="frame", disable=not enabled)


@dataclasses.dataclass(frozen=True)
class Split:
    frames: NDArray[np.uint8]
    person: NDArray[np.bool_]
    room: NDArray[np.int64]


def load_dataset(
    folder: str | Path, frame_shape: tuple[int, int] | None = None
) -> dict[str, Split]:
    """The three splits of a dataset folder.

    Raises:
        FileNotFoundError: the folder holds no dataset (no ``metadata.json`` or a split missing).
        ValueError: the dataset was made for another frame size than ``frame_shape``.
    """
    folder = Path(folder)
    meta_path = folder / "metadata.json"
    if not meta_path.is_file():
        raise FileNotFoundError(
            f"{folder} holds no privnav attack dataset (no metadata.json); make one with `privnav privacy dataset`"
        )
    metadata = json.loads(meta_path.read_text())
    shape = tuple(metadata["frame_shape"])
    if frame_shape is not None and shape != tuple(frame_shape):
        raise ValueError(
            f"{folder}: the dataset has {shape[0]}x{shape[1]} frames; expected {frame_shape[0]}x{frame_shape[1]}"
        )
    splits = {}
    for split in SPLITS:
        path = folder / f"{split}.npz"
        if not path.is_file():
            raise FileNotFoundError(f"{folder} is missing {split}.npz")
        with np.load(path) as data:
            splits[split] = Split(
                frames=data["frames"], person=data["person"].astype(bool), room=data["room"]
            )
        if len(splits[split].frames) == 0:
            raise ValueError(f"{path} holds no frames")
    return splits
