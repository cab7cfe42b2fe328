"""Rooms drawn from a distribution, split into disjoint train / validation / test sets.

A room id is a plain integer; :func:`room_ids` gives each split its own range of ids, so no room
of one split can appear in another. :func:`random_scene` turns an id into a full
:class:`~privnav.sim.scene.SceneConfig`: loop shape and driving direction, lane width,
furniture (some of it close to the tape, so that cutting a corner can hit something), floor,
wall and tape colours, lighting, and a few mm / degrees of camera jitter. The same id always
gives the same room.
"""

from __future__ import annotations

import colorsys
import dataclasses
import functools
import math
from typing import Literal

import numpy as np

from privnav.config import replace_checked
from privnav.sim.network import network_of
from privnav.sim.scene import SceneConfig
from privnav.sim.track import Track, TrackConfig

Split = Literal["train", "val", "test"]
SPLIT_OFFSETS: dict[str, int] = {"train": 0, "val": 1_000_000, "test": 2_000_000}
"""First room id of each split; a split holds at most 1,000,000 rooms, so they never overlap."""
MAX_ROOMS_PER_SPLIT = 1_000_000

TAPE_EDGE_COLOURS = ((245, 245, 245), (235, 225, 120), (90, 150, 235), (120, 210, 120))
"""Edge tape colours a room draws from (white, pale yellow, blue, green), before jitter."""
TAPE_CENTRE_COLOURS = ((250, 205, 30), (250, 140, 40), (240, 240, 240))
TapeColours = Literal["palette", "any"]


def room_ids(split: Split, n_rooms: int, skip: int = 0) -> list[int]:
    """The ids of ``n_rooms`` rooms of a split, after its first ``skip``.

    >>> room_ids("test", 2), room_ids("val", 2, skip=16)
    ([2000000, 2000001], [1000016, 1000017])
    """
    if split not in SPLIT_OFFSETS:
        raise ValueError(
            f"room_ids: unknown split {split!r}; valid splits: {', '.join(SPLIT_OFFSETS)}"
        )
    if not 1 <= n_rooms <= MAX_ROOMS_PER_SPLIT:
        raise ValueError(f"room_ids: n_rooms must be in 1..{MAX_ROOMS_PER_SPLIT}; got {n_rooms!r}")
    if not 0 <= skip <= MAX_ROOMS_PER_SPLIT - n_rooms:
        raise ValueError(
            f"room_ids: skip must be in 0..{MAX_ROOMS_PER_SPLIT - n_rooms} for {n_rooms} rooms; "
            f"got {skip!r}"
        )
    start = SPLIT_OFFSETS[split] + skip
    return list(range(start, start + n_rooms))


def split_of(room_id: int) -> str:
    """Which split a room id belongs to."""
    for split, start in SPLIT_OFFSETS.items():
        if start <= room_id < start + MAX_ROOMS_PER_SPLIT:
            return split
    raise ValueError(f"split_of: room id {room_id} belongs to no split")


@dataclasses.dataclass(frozen=True)
class RoomDistribution:
    """Ranges of everything a room draws (uniform unless noted)."""

    lane_width_m: tuple[float, float] = (0.5, 0.75)
    obstacle_clearance_m: tuple[float, float] = (0.03, 0.15)
    """Gap between a lane edge and furniture: as little as 3 cm, so corners can be cut into it."""
    n_obstacles: tuple[int, int] = (6, 12)
    texture_richness: tuple[float, float] = (0.3, 1.0)
    clockwise_probability: float = 0.5
    harmonic_amplitude_sum: tuple[float, float] = (0.15, 0.45)
    min_turn_radius_m: float = 0.8
    """Loops with a tighter bend are redrawn (the car turns no tighter than ~0.55 m)."""
    wall_margin_m: float = 0.7
    """Least distance between the centreline and a wall [m]."""
    floor_rgb: tuple[int, int] = (70, 200)
    """Each floor channel uniform in ``[low, high)``; with the tape's palettes (``tape_colours``)
    this sets how close in grey the floor comes to the tape."""
    ambient: tuple[float, float] = (0.5, 0.85)
    diffuse: tuple[float, float] = (0.15, 0.45)
    sun: tuple[float, float] = (0.0, 0.35)
    tape_colours: TapeColours = "palette"
    """Where the tape's colours come from: "palette" (:data:`TAPE_EDGE_COLOURS` and
    :data:`TAPE_CENTRE_COLOURS`, a few % of jitter: every room of earlier versions) or "any"
    (hue uniform on the colour wheel, saturation ``tape_saturation``, value ``tape_value``, for
    edge and centre tape apart), so that a tape's hue does not name the room it lies in. "any"
    draws them from a generator of their own: everything else in the room stays as "palette"
    draws it."""
    tape_saturation: tuple[float, float] = (0.0, 0.9)
    """With ``tape_colours="any"``: the tape's HSV saturation, uniform in ``[low, high]``."""
    tape_value: tuple[float, float] = (0.7, 1.0)
    """With ``tape_colours="any"``: the tape's HSV value (brightness), uniform in ``[low, high]``."""
    networks: tuple[str, ...] = ("loop",)
    """Taped layouts a room draws from (:mod:`privnav.sim.network`); the loop alone by default
    (rooms are then exactly those of earlier versions)."""
    camera_height_jitter_m: float = 0.005
    camera_tilt_jitter_deg: float = 1.5

    def __post_init__(self) -> None:
        if self.tape_colours not in ("palette", "any"):
            raise ValueError(
                "RoomDistribution: tape_colours must be 'palette' or 'any'; "
                f"got {self.tape_colours!r}"
            )
        for key in ("tape_saturation", "tape_value"):
            bounds = tuple(getattr(self, key))
            if len(bounds) != 2 or not 0.0 <= bounds[0] <= bounds[1] <= 1.0:
                raise ValueError(
                    f"RoomDistribution: {key} must be (low, high) with 0 <= low <= high <= 1; "
                    f"got {getattr(self, key)!r}"
                )


def _track(rng: np.random.Generator, base: SceneConfig, dist: RoomDistribution) -> TrackConfig:
    network = "loop"
    if tuple(dist.networks) != ("loop",):  # drawn once, so every kind is as likely
        network = str(dist.networks[int(rng.integers(len(dist.networks)))])
    for _ in range(200):
        total = rng.uniform(*dist.harmonic_amplitude_sum)
        weights = rng.dirichlet(np.ones(3))
        harmonics = tuple(
            (order, round(float(total * w), 4), round(float(rng.uniform(0, 2 * math.pi)), 4))
            for order, w in zip((2, 3, 4), weights, strict=True)
        )
        config = dataclasses.replace(
            base.track,
            harmonics=harmonics,
            scale_x_m=round(float(rng.uniform(2.3, 3.1)), 3),
            scale_y_m=round(float(rng.uniform(1.8, 2.4)), 3),
            lane_width_m=round(float(rng.uniform(*dist.lane_width_m)), 3),
            clockwise=bool(rng.random() < dist.clockwise_probability),
        )
        if network != "loop":  # a road network: where its junctions lie
            config = dataclasses.replace(
                config,
                network=network,
                junction_fraction=round(float(rng.uniform(0.0, 1.0)), 4),
                chord_fraction=round(float(rng.uniform(0.35, 0.55)), 4),
            )
        track = Track(config)
        if config.network != "loop":
            try:
                misfit = network_of(track).check(
                    base.room_x_m, base.room_y_m, dist.wall_margin_m - 0.2
                )
            except ValueError as error:
                misfit = str(error)
            if misfit is not None:
                continue
        radius = 1.0 / max(float(np.max(np.abs(track.curvature))), 1e-9)
        reach_x = float(np.max(np.abs(track.points[:, 0])))
        reach_y = float(np.max(np.abs(track.points[:, 1])))
        if (
            radius >= dist.min_turn_radius_m
            and reach_x <= base.room_x_m / 2 - dist.wall_margin_m
            and reach_y <= base.room_y_m / 2 - dist.wall_margin_m
        ):
            return config
    raise RuntimeError("random_scene: no loop fits the room after 200 draws; widen the ranges")


def _colour(rng: np.random.Generator, palette: tuple[tuple[int, int, int], ...]) -> list[int]:
    base = np.asarray(palette[int(rng.integers(len(palette)))], float)
    return [int(c) for c in np.clip(base * rng.uniform(0.88, 1.05, 3), 0, 255)]


def _any_colour(rng: np.random.Generator, dist: RoomDistribution) -> list[int]:
    """A colour of any hue: HSV with hue uniform, saturation and value in the ranges of ``dist``."""
    hue, sat, val = (
        rng.uniform(0, 1),
        rng.uniform(*dist.tape_saturation),
        rng.uniform(*dist.tape_value),
    )
    rgb = np.array(colorsys.hsv_to_rgb(hue, sat, val)) * 255
    return [int(c) for c in np.clip(np.round(rgb), 0, 255)]


def random_scene(
    room_id: int, base: SceneConfig | None = None, dist: RoomDistribution | None = None
) -> SceneConfig:
    """The room with this id: ``base`` (camera size, car, room size) with everything else drawn.

    >>> a, b = random_scene(7), random_scene(7)
    >>> a == b, a == random_scene(8)
    (True, False)
    """
    base = base or SceneConfig()
    dist = dist or RoomDistribution()
    try:  # drawn once per process: the loop's draws take ~30 ms, and suites ask for a room often
        return _cached_scene(int(room_id), base, dist)
    except TypeError:  # a config holding a list cannot be a key: drawn anew
        return _draw_scene(int(room_id), base, dist)


def _draw_scene(room_id: int, base: SceneConfig, dist: RoomDistribution) -> SceneConfig:
    rng = np.random.default_rng([room_id, 77])
    camera = base.camera
    drawn = {
        "seed": int(room_id),
        "track": dataclasses.asdict(_track(rng, base, dist)),
        "n_obstacles": int(rng.integers(dist.n_obstacles[0], dist.n_obstacles[1] + 1)),
        "obstacle_clearance_m": float(rng.uniform(*dist.obstacle_clearance_m)),
        "texture_richness": float(rng.uniform(*dist.texture_richness)),
        "floor_rgb": [int(c) for c in rng.integers(*dist.floor_rgb, 3)],
        "tape_edge_rgb": _colour(rng, TAPE_EDGE_COLOURS),
        "tape_centre_rgb": _colour(rng, TAPE_CENTRE_COLOURS),
        "wall_tint": [float(t) for t in rng.uniform(0.8, 1.15, 3)],
        "light": {
            "ambient": float(rng.uniform(*dist.ambient)),
            "diffuse": float(rng.uniform(*dist.diffuse)),
            "sun": float(rng.uniform(*dist.sun)),
            "sun_azimuth_deg": float(rng.uniform(0, 360)),
            "sun_elevation_deg": float(rng.uniform(25, 80)),
        },
        "camera": {
            "mount_height_m": camera.mount_height_m
            + float(rng.uniform(-1, 1)) * dist.camera_height_jitter_m,
            "tilt_deg": camera.tilt_deg + float(rng.uniform(-1, 1)) * dist.camera_tilt_jitter_deg,
        },
    }
    if dist.tape_colours == "any":  # a generator of its own: every other draw as "palette"'s
        tape_rng = np.random.default_rng([room_id, 78])
        for key in ("tape_edge_rgb", "tape_centre_rgb"):
            drawn[key] = _any_colour(tape_rng, dist)
    return replace_checked(base, drawn, f"random_scene(room {room_id})")


_cached_scene = functools.lru_cache(maxsize=1024)(_draw_scene)


__all__ = [
    "SPLIT_OFFSETS",
    "RoomDistribution",
    "Split",
    "random_scene",
    "room_ids",
    "split_of",
]
