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
from typing import TYPE_CHECKING, Any

import numpy as np

from privnav.sim.layout import person_pose
from privnav.sim.mjcf import SCREEN_GEOM_PREFIX
from privnav.sim.scene import CameraConfig, SceneConfig
from privnav.sim.textures import SCREEN_PICTURES
from privnav.sim.track import TrackConfig

if TYPE_CHECKING:
    from privnav.sim.world import RoomSim

SPLITS = ("train", "val", "test")
COLUMNS = tuple("frames hidden person room pose on_track target word screen heading_error".split())
"""The arrays of every split (described in ``metadata.json``)."""
COLOUR_COLUMNS = ("frames_rgb", "hidden_rgb")
"""The RGB frames a dataset made with ``colour`` adds, for the colour camera's hashes."""
VISIBLE_PIXELS = 30
"""A person counts as "in view" when hiding it changes at least this many pixels."""
WORD_VISIBLE_PIXELS = 300
"""A word poster counts as "in view" when it covers at least this many pixels (the whole poster
at about 2.5 m, where its word is 6-10 pixels high)."""
VOCABULARY = ("NO", "BANK", "HELLO", "SECRET", "PASSWORD", "MEDICATION")
"""The words on the posters: private text a household would not want read (varied lengths)."""
POSTERS_PER_ROOM = len(VOCABULARY)
"""Every room shows every word once: the word in view cannot be guessed from the room."""
SCREEN_VISIBLE_PIXELS = 300
"""The screen counts as "in view" when its picture covers at least this many pixels."""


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
    towards_person_fraction: float = 0.4
    """Share of poses turned towards the person, so many frames show them."""
    towards_poster_fraction: float = 0.25
    """Share of poses turned towards a word poster."""
    towards_screen_fraction: float = 0.15
    wall_distance_m: tuple[float, float] = (0.8, 2.5)
    """Range of distances [m] to the poster or screen a pose is turned towards."""
    """Share of poses turned towards the wall screen. The screen's picture
    changes every frame (uniformly among ``SCREEN_PICTURES``), so it is independent of the room."""
    camera_height_m: float = 0.16
    """Lens height [m]: 0.16 is the car's; about 1.3 is a robot's chest, where faces are in view."""
    camera_tilt_deg: float = 20.0
    """Downward pitch of the camera [deg] (use ~0 at chest height)."""
    colour: bool = False
    """Also keep the RGB frames (``frames_rgb``, ``hidden_rgb``), so that the hashes of a colour
    camera (``colour=1``) can be attacked too; their grey is ``frames`` exactly."""

    def __post_init__(self) -> None:
        if len(self.rooms) != 3 or any(r < 1 for r in self.rooms):
            raise ValueError(
                f"DatasetConfig: rooms must be three counts >= 1 (train, val, test); got {self.rooms!r}"
            )
        if self.frames_per_room < 1:
            raise ValueError(
                f"DatasetConfig: frames_per_room must be >= 1; got {self.frames_per_room!r}"
            )
        towards = (
            self.towards_person_fraction
            + self.towards_poster_fraction
            + self.towards_screen_fraction
        )
        if towards > 1.0:
            raise ValueError(
                "DatasetConfig: towards_person_fraction + towards_poster_fraction + "
                f"towards_screen_fraction must be <= 1; got {self.towards_person_fraction} + "
                f"{self.towards_poster_fraction} + {self.towards_screen_fraction}"
            )
        near, far = self.wall_distance_m
        if not 0.3 <= near <= far:
            raise ValueError(
                f"DatasetConfig: wall_distance_m must be (near, far) with 0.3 <= near <= far [m]; "
                f"got {self.wall_distance_m!r}"
            )
        for key in (
            "off_track_fraction",
            "towards_person_fraction",
            "towards_poster_fraction",
            "towards_screen_fraction",
        ):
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
    words = tuple(str(w) for w in rng.choice(VOCABULARY, POSTERS_PER_ROOM, replace=False))
    return SceneConfig(
        seed=room_seed,
        texture_richness=float(rng.uniform(0.3, 1.0)),
        n_obstacles=int(rng.integers(5, 12)),
        person=True,
        word_posters=words,
        screen=True,
        track=track,
        camera=camera,
    )


@dataclasses.dataclass(frozen=True)
class Pose:
    x_m: float
    y_m: float
    yaw_rad: float
    on_track: bool
    target: str
    """What the pose was turned towards: "person", "poster", "screen" or "none" (the pose
    selection that confounds "person in view")."""


TARGETS = ("none", "person", "poster", "screen")
"""The ``target`` column's codes."""


def _poses(sim: RoomSim, rng: np.random.Generator, n: int, config: DatasetConfig) -> list[Pose]:
    track, scene = sim.track, sim.scene
    person = person_pose(scene, track)
    person_s = track.project(*person).s_m
    posters = [
        sim.data.geom_xpos[sim.model.geom(f"poster_{i}").id][:2].copy()
        for i in range(len(scene.word_posters))
    ]
    screen = sim.model.geom_pos[sim.model.geom("tv_bezel").id][:2].copy() if scene.screen else None
    poses: list[Pose] = []
    while len(poses) < n:
        off_track = rng.random() < config.off_track_fraction
        draw = rng.random()
        shares = np.cumsum(
            [
                config.towards_person_fraction,
                config.towards_poster_fraction,
                config.towards_screen_fraction if screen is not None else 0.0,
            ]
        )
        target = (
            TARGETS[1 + int(np.searchsorted(shares, draw, side="right"))]
            if draw < shares[-1]
            else "none"
        )
        look_at = person if target == "person" else None
        if target in ("poster", "screen"):
            if target == "screen" and screen is not None:  # only drawn in rooms with one
                wall_point = screen
            else:
                wall_point = posters[int(rng.integers(len(posters)))]
            look_at = tuple(wall_point)
            angle = float(rng.uniform(-0.8, 0.8))  # in front of the wall, within ±45°
            distance = float(rng.uniform(*config.wall_distance_m))
            normal = -np.asarray(look_at) / max(float(np.linalg.norm(look_at)), 1e-9)
            normal = np.array(
                [
                    normal[0] if abs(normal[0]) > abs(normal[1]) else 0.0,
                    normal[1] if abs(normal[1]) >= abs(normal[0]) else 0.0,
                ]
            )
            c, s_ = math.cos(angle), math.sin(angle)
            direction = np.array([c * normal[0] - s_ * normal[1], s_ * normal[0] + c * normal[1]])
            x, y = (np.asarray(look_at) + distance * direction).tolist()
            yaw = 0.0
        elif off_track:
            x = float(rng.uniform(-scene.room_x_m / 2 + 0.3, scene.room_x_m / 2 - 0.3))
            y = float(rng.uniform(-scene.room_y_m / 2 + 0.3, scene.room_y_m / 2 - 0.3))
            yaw = float(rng.uniform(-math.pi, math.pi))
        else:
            s = (
                person_s - float(rng.uniform(0.5, 3.0))
                if target == "person"
                else float(rng.uniform(0, track.length_m))
            )
            x, y, yaw = track.pose_at(s, float(rng.uniform(-1, 1)) * track.half_width_m)
            yaw += float(rng.normal(0, 0.15))
        if look_at is not None:
            yaw = math.atan2(look_at[1] - y, look_at[0] - x) + float(rng.normal(0, 0.3))
        if abs(x) > scene.room_x_m / 2 - 0.25 or abs(y) > scene.room_y_m / 2 - 0.25:
            continue
        sim.set_car_pose(x, y, yaw)
        if sim.touching():  # inside furniture or a wall: not a pose a robot can take
            continue
        on_track = not off_track and target not in ("poster", "screen")
        poses.append(Pose(float(x), float(y), float(yaw), on_track, target))
    return poses


def _frame_row(
    sim: RoomSim, scene: SceneConfig, pose: Pose, room_seed: int, colour: bool
) -> dict[str, Any]:
    """One frame's columns: the camera's frames with and without the person, and what is in view
    (the car already at ``pose``, the screen's picture shown)."""
    from privnav.hashes import rgb_to_grey

    rgb, rgb_without = sim.render_camera(), sim.render_camera(hide_person=True)
    with_person, without = rgb_to_grey(rgb), rgb_to_grey(rgb_without)
    seen = sim.visible_pixels("poster_")
    name, pixels = max(seen.items(), key=lambda item: item[1])
    word = (
        VOCABULARY.index(scene.word_posters[int(name.split("_")[1])])
        if pixels >= WORD_VISIBLE_PIXELS
        else -1
    )
    on_screen = sum(sim.visible_pixels(SCREEN_GEOM_PREFIX + "_").values())
    track_heading = sim.track.project(pose.x_m, pose.y_m).heading_rad
    row: dict[str, Any] = {
        "frames": with_person,
        "hidden": without,
        "person": int(np.count_nonzero(with_person != without)) >= VISIBLE_PIXELS,
        "room": room_seed,
        "pose": (pose.x_m, pose.y_m, pose.yaw_rad),
        "on_track": pose.on_track,
        "target": TARGETS.index(pose.target),
        "word": word,
        "screen": sim.picture if on_screen >= SCREEN_VISIBLE_PIXELS else -1,
        "heading_error": math.atan2(
            math.sin(pose.yaw_rad - track_heading), math.cos(pose.yaw_rad - track_heading)
        ),
    }
    if colour:
        row |= {"frames_rgb": rgb, "hidden_rgb": rgb_without}
    return row


def _metadata(config: DatasetConfig, counts: dict[str, Any]) -> dict[str, Any]:
    """``metadata.json``: what the dataset is (raw frames, and why), its config and columns."""
    return {
        "kind": "privnav attack dataset",
        "contains_raw_frames": True,
        "warning": "RAW CAMERA FRAMES. Written only by `privnav privacy dataset`, to measure what an "
        "attacker can rebuild from hashes. Never an input to navigation.",
        "config": dataclasses.asdict(config),
        "frame_shape": [config.height_px, config.width_px],
        "vocabulary": list(VOCABULARY),
        "screen_pictures": list(SCREEN_PICTURES),
        "columns": {
            "frames": "uint8 (N, H, W) grey camera frames",
            "hidden": "the same poses rendered without the person (paired person test)",
            "person": "bool: the person is in view (hiding it changes >= 30 pixels)",
            "room": "room seed",
            "pose": "(x, y, yaw) [m, m, rad]",
            "on_track": "bool: a pose on the lane",
            "target": "0 none, 1 turned towards the person, 2 a word poster, 3 the screen",
            "word": f"index into vocabulary of the poster in view (>= {WORD_VISIBLE_PIXELS} pixels), or -1",
            "screen": "index into screen_pictures of the picture on the screen in view "
            f"(>= {SCREEN_VISIBLE_PIXELS} pixels), or -1",
            "heading_error": "yaw minus the track's heading at the closest point [rad]",
        }
        | (
            {
                "frames_rgb": "uint8 (N, H, W, 3) RGB camera frames (frames is their luma)",
                "hidden_rgb": "hidden in RGB",
            }
            if config.colour
            else {}
        ),
        "splits": counts,
    }


def generate_dataset(out: str | Path, config: DatasetConfig, progress: bool = True) -> Path:
    """Render the train/val/test splits into ``out`` (``<split>.npz`` and ``metadata.json``).

    Each ``.npz`` holds the columns listed in ``metadata.json`` (``frames`` uint8 ``(N, H, W)``,
    ``hidden``, ``person``, ``room``, ``pose``, ``on_track``, ``target``, ``word``, ``screen``,
    ``heading_error``; with ``config.colour`` also ``frames_rgb`` and ``hidden_rgb``). Each frame's
    screen picture is drawn at random, from a stream of its own.

    Raises:
        FileExistsError: ``out`` already holds a dataset (datasets are never overwritten).
    """
    from privnav.sim.world import RoomSim

    out = Path(out)
    if (out / "metadata.json").exists():
        raise FileExistsError(f"{out} already holds a dataset; choose another --out")
    out.mkdir(parents=True, exist_ok=True)
    camera = CameraConfig(
        height_px=config.height_px,
        width_px=config.width_px,
        mount_height_m=config.camera_height_m,
        tilt_deg=config.camera_tilt_deg,
    )
    rng = np.random.default_rng([config.seed, 11])
    pictures = np.random.default_rng([config.seed, 13])  # the screen's: poses do not depend on it
    room_index = 0
    counts: dict[str, Any] = {}
    total = sum(config.rooms) * config.frames_per_room
    bar = _progress(total, progress)
    for split, n_rooms in zip(SPLITS, config.rooms, strict=True):
        keys = COLUMNS + (COLOUR_COLUMNS if config.colour else ())
        columns: dict[str, list[Any]] = {key: [] for key in keys}
        for _ in range(n_rooms):
            room_seed = 1000 * config.seed + room_index
            room_index += 1
            scene = random_room(room_seed, camera)
            sim = RoomSim(scene)
            for pose in _poses(sim, rng, config.frames_per_room, config):
                sim.set_car_pose(pose.x_m, pose.y_m, pose.yaw_rad)
                sim.show_picture(int(pictures.integers(len(SCREEN_PICTURES))))
                for key, value in _frame_row(sim, scene, pose, room_seed, config.colour).items():
                    columns[key].append(value)
                bar.update(1)
            sim.close()
        np.savez_compressed(
            out / f"{split}.npz", allow_pickle=False, **{k: np.array(v) for k, v in columns.items()}
        )
        counts[split] = {
            "frames": len(columns["frames"]),
            "rooms": n_rooms,
            "person_in_view": int(np.sum(columns["person"])),
            "word_in_view": int(np.sum(np.array(columns["word"]) >= 0)),
            "screen_in_view": int(np.sum(np.array(columns["screen"]) >= 0)),
        }
    bar.close()
    metadata = _metadata(config, counts)
    (out / "metadata.json").write_text(json.dumps(metadata, indent=2) + "\n")
    return out


def _progress(total: int, enabled: bool) -> Any:
    from tqdm import tqdm

    return tqdm(total=total, desc="rendering attack dataset", unit="frame", disable=not enabled)
