"""Scene configuration, presets, furniture placement and the MJCF of the room."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.sim.car import CarConfig
from privnav.sim.textures import floor_texture, wall_texture
from privnav.sim.track import Track, TrackConfig

# MJCF names, used by the simulator instead of indices.
CAR_BODY = "car"
CAR_JOINT = "car_free"
CAR_GEOM = "car_body"
FRONT_CAMERA = "front"
TOP_CAMERA = "top"
FLOOR = "floor"
WALLS = ("wall_north", "wall_east", "wall_south", "wall_west")
CAR_GEOM_GROUP = 2
"""Geom group of the car's own parts: hidden from its camera, shown from above."""
PERSON_GEOM_PREFIX = "person"
PERSON_GEOM_GROUP = 1
"""Geom group of the person-like figure, so a render can leave it out (visibility labels)."""


@dataclasses.dataclass(frozen=True)
class CameraConfig:
    """The car's forward camera. Defaults follow gym-donkeycar (120×160)."""

    height_px: int = 120
    width_px: int = 160
    fovy_deg: float = 60.0
    """Vertical field of view [deg] (horizontal ≈ 75° at 120×160)."""
    mount_height_m: float = 0.16
    """Height of the lens above the floor [m]."""
    mount_forward_m: float = 0.18
    """Lens position ahead of the car's centre [m]."""
    tilt_deg: float = 20.0
    """Downward pitch [deg]."""
    fps: float = 15.0
    """Frames per second; one frame per control step [Hz]."""

    def __post_init__(self) -> None:
        for key in ("height_px", "width_px"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1 or value > 1024:
                raise ValueError(f"CameraConfig: {key} must be an int in 1..1024; got {value!r}")
        if not 1.0 <= self.fovy_deg <= 170.0:
            raise ValueError(f"CameraConfig: fovy_deg must be in [1, 170]; got {self.fovy_deg!r}")
        if not self.mount_height_m > 0 or not self.fps > 0:
            raise ValueError(
                "CameraConfig: mount_height_m and fps must be > 0; "
                f"got mount_height_m={self.mount_height_m!r}, fps={self.fps!r}"
            )
        if not -89.0 <= self.tilt_deg <= 89.0:
            raise ValueError(f"CameraConfig: tilt_deg must be in [-89, 89]; got {self.tilt_deg!r}")


@dataclasses.dataclass(frozen=True)
class Obstacle:
    """A piece of furniture: a box (``size`` = half-extents x, y, z) or a cylinder (r, half-z)."""

    name: str
    kind: str
    x_m: float
    y_m: float
    yaw_rad: float
    size: tuple[float, ...]
    rgb: tuple[float, float, float]

    @property
    def half_height_m(self) -> float:
        return self.size[-1]

    def footprint(self, n: int = 24) -> NDArray[np.float64]:
        """Closed outline on the floor, ``(n, 2)`` [m]."""
        if self.kind == "cylinder":
            angle = np.linspace(0, 2 * math.pi, n, endpoint=False)
            return np.stack(
                [self.x_m + self.size[0] * np.cos(angle), self.y_m + self.size[0] * np.sin(angle)],
                1,
            )
        hx, hy = self.size[0], self.size[1]
        corners = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return corners @ np.array([[c, s], [-s, c]]) + [self.x_m, self.y_m]

    def _fill(self, n: int = 7) -> NDArray[np.float64]:
        """Points covering the footprint (outline and interior), for clearance tests."""
        u = np.linspace(-1, 1, n)
        grid = np.stack(np.meshgrid(u, u), -1).reshape(-1, 2)
        if self.kind == "cylinder":
            grid = grid[np.linalg.norm(grid, axis=1) <= 1.0] * self.size[0]
        else:
            grid = grid * [self.size[0], self.size[1]]
            c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
            grid = grid @ np.array([[c, s], [-s, c]])
        return np.vstack([grid + [self.x_m, self.y_m], self.footprint()])


# (name, kind, half sizes [m], rgb): 1/1 scale furniture of a living room / small warehouse.
FURNITURE: tuple[tuple[str, str, tuple[float, ...], tuple[float, float, float]], ...] = (
    ("sofa", "box", (0.85, 0.4, 0.4), (0.25, 0.35, 0.6)),
    ("table", "box", (0.55, 0.35, 0.37), (0.55, 0.35, 0.2)),
    ("shelf", "box", (0.5, 0.18, 0.9), (0.8, 0.78, 0.72)),
    ("plant", "cylinder", (0.2, 0.5), (0.2, 0.55, 0.25)),
    ("armchair", "box", (0.4, 0.4, 0.42), (0.6, 0.2, 0.2)),
    ("bin", "cylinder", (0.15, 0.25), (0.15, 0.15, 0.15)),
    ("cabinet", "box", (0.4, 0.25, 0.5), (0.9, 0.9, 0.88)),
    ("crate", "box", (0.25, 0.25, 0.25), (0.7, 0.55, 0.3)),
    ("lamp", "cylinder", (0.12, 0.8), (0.95, 0.85, 0.5)),
    ("stool", "cylinder", (0.18, 0.23), (0.3, 0.3, 0.35)),
    ("desk", "box", (0.6, 0.3, 0.38), (0.4, 0.4, 0.45)),
    ("pouf", "cylinder", (0.25, 0.2), (0.75, 0.5, 0.6)),
)


@dataclasses.dataclass(frozen=True)
class SceneConfig:
    """Everything that defines a room; the same config and seed always give the same room."""

    seed: int = 0
    """Draws furniture placement, colours and textures."""
    room_x_m: float = 8.4
    """Room length along x [m]."""
    room_y_m: float = 6.6
    """Room width along y [m]."""
    wall_height_m: float = 2.4
    texture_richness: float = 1.0
    """0 = flat colours everywhere (the thesis's uniform scene) … 1 = planks, wallpaper, posters."""
    n_obstacles: int = 8
    """Pieces of furniture (at most len(FURNITURE))."""
    obstacle_clearance_m: float = 0.12
    """Least gap between a lane edge and any furniture [m]."""
    person: bool = False
    """Place a person-like figure (for privacy tests) beside the track."""
    floor_px_per_m: float = 200.0
    """Floor texture resolution [px/m]."""
    track: TrackConfig = dataclasses.field(default_factory=TrackConfig)
    car: CarConfig = dataclasses.field(default_factory=CarConfig)
    camera: CameraConfig = dataclasses.field(default_factory=CameraConfig)

    def __post_init__(self) -> None:
        for key in ("room_x_m", "room_y_m", "wall_height_m", "floor_px_per_m"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
                raise ValueError(f"SceneConfig: {key} must be a number > 0; got {value!r}")
        if not 0.0 <= self.texture_richness <= 1.0:
            raise ValueError(
                f"SceneConfig: texture_richness must be in [0, 1]; got {self.texture_richness!r}"
            )
        if not 0 <= self.n_obstacles <= len(FURNITURE):
            raise ValueError(
                f"SceneConfig: n_obstacles must be in 0..{len(FURNITURE)}; got {self.n_obstacles!r}"
            )
        if self.obstacle_clearance_m < 0:
            raise ValueError(
                f"SceneConfig: obstacle_clearance_m must be >= 0; got {self.obstacle_clearance_m!r}"
            )


PRESETS: dict[str, SceneConfig] = {
    "default": SceneConfig(),
    "plain": SceneConfig(texture_richness=0.0),
    "cluttered": SceneConfig(n_obstacles=12, obstacle_clearance_m=0.08),
    "empty": SceneConfig(n_obstacles=0),
}
"""Named rooms: ``default`` (rich textures, 8 pieces of furniture), ``plain`` (flat colours, as
the thesis's uniform scene), ``cluttered`` (12 pieces, closer to the lane), ``empty``."""


def _replace_checked(config: Any, overrides: Mapping[str, Any], where: str) -> Any:
    fields = {f.name: f for f in dataclasses.fields(config)}
    unknown = sorted(set(overrides) - set(fields))
    if unknown:
        raise ValueError(
            f"{where}: unknown key(s) {', '.join(unknown)}; valid keys: {', '.join(fields)}"
        )
    changes = {}
    for key, value in overrides.items():
        current = getattr(config, key)
        if dataclasses.is_dataclass(current) and isinstance(value, Mapping):
            changes[key] = _replace_checked(current, value, f"{where}.{key}")
        else:
            if isinstance(current, tuple) and isinstance(value, list):
                value = tuple(tuple(v) if isinstance(v, list) else v for v in value)
            changes[key] = value
    return dataclasses.replace(config, **changes)


def make_scene(preset: str = "default", overrides: Mapping[str, Any] | None = None) -> SceneConfig:
    """A preset room, with nested overrides (``{"camera": {"width_px": 64}}``) checked by name.

    Raises:
        ValueError: an unknown preset (lists the valid ones), an unknown key, or a bad value.
    """
    if preset not in PRESETS:
        raise ValueError(
            f"make_scene: unknown preset {preset!r}; valid presets: {', '.join(PRESETS)}"
        )
    return _replace_checked(PRESETS[preset], overrides or {}, "SceneConfig")


def place_obstacles(scene: SceneConfig, track: Track) -> list[Obstacle]:
    """Furniture at seeded random places: inside the room, clear of the lane, not overlapping.

    Every other piece is placed within 0.6 m of a lane edge, so the loop runs *beside* things.
    """
    rng = np.random.default_rng([scene.seed, 1])
    clear_m = track.half_width_m + scene.obstacle_clearance_m
    order = rng.permutation(len(FURNITURE))[: scene.n_obstacles]
    placed: list[Obstacle] = []
    for count, index in enumerate(order):
        name, kind, size, rgb = FURNITURE[index]
        tone = np.clip(np.asarray(rgb) * rng.uniform(0.8, 1.2), 0, 1)
        for _ in range(2000):
            yaw = float(rng.choice([0.0, 0.5 * math.pi])) + float(rng.normal(0, 0.1))
            candidate = Obstacle(
                name=name,
                kind=kind,
                x_m=float(rng.uniform(-scene.room_x_m / 2, scene.room_x_m / 2)),
                y_m=float(rng.uniform(-scene.room_y_m / 2, scene.room_y_m / 2)),
                yaw_rad=yaw,
                size=size,
                rgb=(float(tone[0]), float(tone[1]), float(tone[2])),
            )
            fill = candidate._fill()
            if np.any(np.abs(fill[:, 0]) > scene.room_x_m / 2 - 0.03) or np.any(
                np.abs(fill[:, 1]) > scene.room_y_m / 2 - 0.03
            ):
                continue
            gap = np.min(np.linalg.norm(fill[:, None, :] - track.points[None, ::4, :], axis=2))
            if gap < clear_m or (count % 2 == 0 and gap > clear_m + 0.6):
                continue
            if any(_overlap(candidate, other) for other in placed):
                continue
            placed.append(candidate)
            break
    return placed


def _overlap(a: Obstacle, b: Obstacle) -> bool:
    reach_a = math.hypot(a.size[0], a.size[1] if a.kind == "box" else 0.0)
    reach_b = math.hypot(b.size[0], b.size[1] if b.kind == "box" else 0.0)
    return math.hypot(a.x_m - b.x_m, a.y_m - b.y_m) < reach_a + reach_b + 0.05


def person_pose(scene: SceneConfig, track: Track) -> tuple[float, float]:
    """Where the person-like figure stands: beside the lane, at a seeded point of the loop."""
    rng = np.random.default_rng([scene.seed, 2])
    s = rng.uniform(0, track.length_m)
    side = rng.choice([-1.0, 1.0])
    x, y, _ = track.pose_at(s, side * (track.half_width_m + scene.obstacle_clearance_m + 0.2))
    return x, y


def _f(values: Any) -> str:
    return " ".join(f"{float(v):.6g}" for v in values)


@dataclasses.dataclass(frozen=True)
class BuiltScene:
    """The MJCF text of a room and the texture images to write into the compiled model."""

    xml: str
    textures: dict[str, NDArray[np.uint8]]
    obstacles: list[Obstacle]


def build_scene(scene: SceneConfig, track: Track) -> BuiltScene:
    """MJCF and textures of the room: floor with the taped track, four walls, furniture, car."""
    rng = np.random.default_rng([scene.seed, 3])
    rich = scene.texture_richness
    obstacles = place_obstacles(scene, track)
    hx, hy, hz = scene.room_x_m / 2, scene.room_y_m / 2, scene.wall_height_m / 2
    textures = {
        FLOOR: floor_texture(
            rng, track, (scene.room_x_m, scene.room_y_m), scene.floor_px_per_m, rich
        )
    }
    wall_px_per_m = 64
    wall_bases = [(206, 196, 176), (180, 196, 206), (214, 200, 190), (190, 206, 184)]
    if rich == 0:
        wall_bases = [(200, 200, 200)] * 4
    # (name, centre, inward normal, half length along the wall)
    walls = [
        (WALLS[0], (0.0, hy, hz), (0.0, -1.0, 0.0), hx),
        (WALLS[1], (hx, 0.0, hz), (-1.0, 0.0, 0.0), hy),
        (WALLS[2], (0.0, -hy, hz), (0.0, 1.0, 0.0), hx),
        (WALLS[3], (-hx, 0.0, hz), (1.0, 0.0, 0.0), hy),
    ]
    assets = [
        f'<texture name="{FLOOR}" type="2d" builtin="flat" rgb1="1 1 1" '
        f'width="{textures[FLOOR].shape[1]}" height="{textures[FLOOR].shape[0]}"/>',
        f'<material name="{FLOOR}" texture="{FLOOR}" texrepeat="1 1" specular="0" reflectance="0"/>',
    ]
    # A plane's third size is its rendering grid spacing: 0.1 m drew thousands of quads
    # (1.44 ms/frame); 10 m draws one (0.72 ms), with no visible difference (no shadows).
    geoms = [
        f'<geom name="{FLOOR}" type="plane" size="{_f((hx, hy, 10.0))}" material="{FLOOR}" '
        'contype="0" conaffinity="0"/>'
    ]
    for (name, centre, normal, half_len), base in zip(walls, wall_bases, strict=True):
        size_px = (round(2 * hz * wall_px_per_m), round(2 * half_len * wall_px_per_m))
        textures[name] = wall_texture(rng, size_px, rich, base)
        x_axis = (-normal[1], normal[0], 0.0)  # up × normal: horizontal, along the wall
        assets.append(
            f'<texture name="{name}" type="2d" builtin="flat" rgb1="1 1 1" '
            f'width="{size_px[1]}" height="{size_px[0]}"/>'
        )
        assets.append(f'<material name="{name}" texture="{name}" texrepeat="1 1" specular="0"/>')
        geoms.append(
            f'<geom name="{name}" type="plane" pos="{_f(centre)}" size="{_f((half_len, hz, 10.0))}" '
            f'xyaxes="{_f(x_axis)} 0 0 1" material="{name}" contype="0" conaffinity="1"/>'
        )
    for i, obstacle in enumerate(obstacles):
        pattern = "checker" if rich > 0 and i % 3 == 0 else "flat"
        rgb2 = np.asarray(obstacle.rgb) * (1 - 0.35 * rich)
        assets.append(
            f'<texture name="tex_{obstacle.name}" type="2d" builtin="{pattern}" width="64" '
            f'height="64" rgb1="{_f(obstacle.rgb)}" rgb2="{_f(rgb2)}"/>'
        )
        assets.append(
            f'<material name="mat_{obstacle.name}" texture="tex_{obstacle.name}" '
            'texrepeat="2 2" specular="0.1"/>'
        )
        kind_size = obstacle.size
        geoms.append(
            f'<geom name="{obstacle.name}" type="{obstacle.kind}" size="{_f(kind_size)}" '
            f'pos="{_f((obstacle.x_m, obstacle.y_m, obstacle.half_height_m))}" '
            f'euler="0 0 {obstacle.yaw_rad:.6g}" material="mat_{obstacle.name}" '
            'contype="0" conaffinity="1"/>'
        )
    if scene.person:
        px, py = person_pose(scene, track)
        shirt = _f(rng.uniform(0.1, 0.9, 3))
        trousers = _f(rng.uniform(0.05, 0.5, 3))
        common = f'group="{PERSON_GEOM_GROUP}" contype="0" conaffinity="1"'
        geoms += [
            f'<geom name="{PERSON_GEOM_PREFIX}_leg_left" type="capsule" size="0.07" '
            f'fromto="{_f((px, py - 0.1, 0.07))} {_f((px, py - 0.1, 0.85))}" rgba="{trousers} 1" {common}/>',
            f'<geom name="{PERSON_GEOM_PREFIX}_leg_right" type="capsule" size="0.07" '
            f'fromto="{_f((px, py + 0.1, 0.07))} {_f((px, py + 0.1, 0.85))}" rgba="{trousers} 1" {common}/>',
            f'<geom name="{PERSON_GEOM_PREFIX}_body" type="capsule" size="0.18" '
            f'fromto="{_f((px, py, 0.95))} {_f((px, py, 1.4))}" rgba="{shirt} 1" {common}/>',
            f'<geom name="{PERSON_GEOM_PREFIX}_head" type="sphere" size="0.12" '
            f'pos="{_f((px, py, 1.68))}" rgba="0.9 0.72 0.6 1" {common}/>',
        ]
    car, cam = scene.car, scene.camera
    chz = car.height_m / 2
    tilt = math.radians(cam.tilt_deg)
    wheel_r = 0.04
    wheels = "\n".join(
        f'<geom type="cylinder" size="{wheel_r} 0.02" pos="{_f((wx, wy, wheel_r - chz - 0.01))}" '
        f'euler="1.5708 0 0" rgba="0.1 0.1 0.1 1" group="{CAR_GEOM_GROUP}" contype="0" conaffinity="0"/>'
        for wx in (-car.wheelbase_m / 2, car.wheelbase_m / 2)
        for wy in (-car.width_m / 2, car.width_m / 2)
    )
    top_span_m = max(scene.room_y_m, scene.room_x_m * 3 / 4) + 0.2
    xml = f"""<mujoco model="privnav_room">
  <compiler angle="radian"/>
  <visual>
    <global offwidth="1024" offheight="1024"/>
    <quality shadowsize="0" offsamples="0"/>
    <!-- Only the headlight: each extra light costs ~0.1-0.2 ms/frame under llvmpipe. -->
    <headlight ambient="0.7 0.7 0.7" diffuse="0.3 0.3 0.3" specular="0 0 0"/>
    <map znear="0.005" zfar="40"/>
  </visual>
  <asset>
    {chr(10).join(assets)}
  </asset>
  <worldbody>
    {chr(10).join(geoms)}
    <camera name="{TOP_CAMERA}" pos="0 0 8" xyaxes="1 0 0 0 1 0" projection="orthographic" fovy="{top_span_m:.6g}"/>
    <body name="{CAR_BODY}" pos="0 0 {chz + 0.01:.6g}">
      <freejoint name="{CAR_JOINT}"/>
      <geom name="{CAR_GEOM}" type="box" size="{_f((car.length_m / 2, car.width_m / 2, chz))}"
            rgba="0.85 0.15 0.1 1" group="{CAR_GEOM_GROUP}" contype="1" conaffinity="0"/>
      <geom type="box" size="{_f((car.length_m / 8, car.width_m / 2.5, 0.005))}"
            pos="{_f((car.length_m / 4, 0, chz + 0.005))}" rgba="1 0.9 0.1 1" group="{CAR_GEOM_GROUP}"
            contype="0" conaffinity="0"/>
      {wheels}
      <camera name="{FRONT_CAMERA}" fovy="{cam.fovy_deg:.6g}"
              pos="{_f((cam.mount_forward_m, 0, cam.mount_height_m - chz - 0.01))}"
              xyaxes="0 -1 0 {math.sin(tilt):.6g} 0 {math.cos(tilt):.6g}"/>
    </body>
  </worldbody>
</mujoco>
"""
    return BuiltScene(xml=xml, textures=textures, obstacles=obstacles)
