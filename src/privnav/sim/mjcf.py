"""The MJCF of a room: floor with the taped track, four walls, furniture, the person, the car."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.sim.layout import Obstacle, person_pose, place_obstacles, walker_paths
from privnav.sim.scene import SceneConfig
from privnav.sim.textures import (
    SCREEN_PICTURES,
    floor_texture,
    screen_picture,
    wall_texture,
    word_texture,
)
from privnav.sim.track import Track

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
POSTER_GEOM_PREFIX = "poster"
"""Geoms ``poster_<i>`` of the word posters (``SceneConfig.word_posters``)."""
SCREEN_GEOM_PREFIX = "screen"
"""Geoms ``screen_<k>``, one per picture of ``SCREEN_PICTURES``; the one on sits on the wall, the
others under the floor (``RoomSim.show_picture`` moves them)."""
SCREEN_OFF_Z_M = -2.0
"""Height of the screens that are off: under the floor, out of every camera's view."""
WALKER_BODY_PREFIX = "walker"
"""Mocap bodies ``walker_<i>`` of the people walking beside the lane."""


def _tint(base: tuple[int, int, int], tint: tuple[float, float, float]) -> tuple[int, int, int]:
    r, g, b = (int(min(255, max(0, round(c * t)))) for c, t in zip(base, tint, strict=True))
    return r, g, b


def _f(values: Any) -> str:
    return " ".join(f"{float(v):.6g}" for v in values)


@dataclasses.dataclass(frozen=True)
class BuiltScene:
    """The MJCF text of a room and the texture images to write into the compiled model."""

    xml: str
    textures: dict[str, NDArray[np.uint8]]
    obstacles: list[Obstacle]


@dataclasses.dataclass
class _Parts:
    """The MJCF pieces of a room as they are made: textures (by name), assets and geoms."""

    textures: dict[str, NDArray[np.uint8]]
    assets: list[str]
    geoms: list[str]

    def textured_plane(self, name: str, image: NDArray[np.uint8], material: str) -> None:
        """A texture of ``image``'s size and its material (``material``: its extra attributes)."""
        self.textures[name] = image
        rows, cols = image.shape[:2]
        self.assets.append(
            f'<texture name="{name}" type="2d" builtin="flat" rgb1="1 1 1" '
            f'width="{cols}" height="{rows}"/>'
        )
        self.assets.append(f'<material name="{name}" texture="{name}" {material}/>')


Wall = tuple[str, tuple[float, float, float], tuple[float, float, float], float]
"""(name, centre, inward normal, half length along the wall)."""


def _floor(scene: SceneConfig, track: Track, rng: np.random.Generator) -> _Parts:
    hx, hy = scene.room_x_m / 2, scene.room_y_m / 2
    image = floor_texture(
        rng,
        track,
        (scene.room_x_m, scene.room_y_m),
        scene.floor_px_per_m,
        scene.texture_richness,
        base=scene.floor_rgb,
        tape_edge_rgb=scene.tape_edge_rgb,
        tape_centre_rgb=scene.tape_centre_rgb,
    )
    parts = _Parts({}, [], [])
    parts.textured_plane(FLOOR, image, 'texrepeat="1 1" specular="0" reflectance="0"')
    # A plane's third size is its rendering grid spacing: 0.1 m drew thousands of quads
    # (1.44 ms/frame); 10 m draws one (0.72 ms), with no visible difference (no shadows).
    parts.geoms.append(
        f'<geom name="{FLOOR}" type="plane" size="{_f((hx, hy, 10.0))}" material="{FLOOR}" '
        'contype="0" conaffinity="0"/>'
    )
    return parts


def _walls(scene: SceneConfig, rng: np.random.Generator, parts: _Parts) -> list[Wall]:
    rich = scene.texture_richness
    hx, hy, hz = scene.room_x_m / 2, scene.room_y_m / 2, scene.wall_height_m / 2
    wall_px_per_m = 64
    wall_bases = [(206, 196, 176), (180, 196, 206), (214, 200, 190), (190, 206, 184)]
    if rich == 0:
        wall_bases = [(200, 200, 200)] * 4
    wall_bases = [_tint(base, scene.wall_tint) for base in wall_bases]
    walls: list[Wall] = [
        (WALLS[0], (0.0, hy, hz), (0.0, -1.0, 0.0), hx),
        (WALLS[1], (hx, 0.0, hz), (-1.0, 0.0, 0.0), hy),
        (WALLS[2], (0.0, -hy, hz), (0.0, 1.0, 0.0), hx),
        (WALLS[3], (-hx, 0.0, hz), (1.0, 0.0, 0.0), hy),
    ]
    for (name, centre, normal, half_len), base in zip(walls, wall_bases, strict=True):
        size_px = (round(2 * hz * wall_px_per_m), round(2 * half_len * wall_px_per_m))
        x_axis = (-normal[1], normal[0], 0.0)  # up × normal: horizontal, along the wall
        parts.textured_plane(
            name, wall_texture(rng, size_px, rich, base), 'texrepeat="1 1" specular="0"'
        )
        parts.geoms.append(
            f'<geom name="{name}" type="plane" pos="{_f(centre)}" size="{_f((half_len, hz, 10.0))}" '
            f'xyaxes="{_f(x_axis)} 0 0 1" material="{name}" contype="0" conaffinity="1"/>'
        )
    return walls


def _furniture(obstacles: list[Obstacle], rich: float, parts: _Parts) -> None:
    for i, obstacle in enumerate(obstacles):
        pattern = "checker" if rich > 0 and i % 3 == 0 else "flat"
        rgb2 = np.asarray(obstacle.rgb) * (1 - 0.35 * rich)
        parts.assets.append(
            f'<texture name="tex_{obstacle.name}" type="2d" builtin="{pattern}" width="64" '
            f'height="64" rgb1="{_f(obstacle.rgb)}" rgb2="{_f(rgb2)}"/>'
        )
        parts.assets.append(
            f'<material name="mat_{obstacle.name}" texture="tex_{obstacle.name}" '
            'texrepeat="2 2" specular="0.1"/>'
        )
        parts.geoms.append(
            f'<geom name="{obstacle.name}" type="{obstacle.kind}" size="{_f(obstacle.size)}" '
            f'pos="{_f((obstacle.x_m, obstacle.y_m, obstacle.half_height_m))}" '
            f'euler="0 0 {obstacle.yaw_rad:.6g}" material="mat_{obstacle.name}" '
            'contype="0" conaffinity="1"/>'
        )


def _person(scene: SceneConfig, track: Track, rng: np.random.Generator) -> list[str]:
    px, py = person_pose(scene, track)
    shirt = _f(rng.uniform(0.1, 0.9, 3))
    trousers = _f(rng.uniform(0.05, 0.5, 3))
    common = f'group="{PERSON_GEOM_GROUP}" contype="0" conaffinity="1"'
    return [
        f'<geom name="{PERSON_GEOM_PREFIX}_leg_left" type="capsule" size="0.07" '
        f'fromto="{_f((px, py - 0.1, 0.07))} {_f((px, py - 0.1, 0.85))}" rgba="{trousers} 1" {common}/>',
        f'<geom name="{PERSON_GEOM_PREFIX}_leg_right" type="capsule" size="0.07" '
        f'fromto="{_f((px, py + 0.1, 0.07))} {_f((px, py + 0.1, 0.85))}" rgba="{trousers} 1" {common}/>',
        f'<geom name="{PERSON_GEOM_PREFIX}_body" type="capsule" size="0.18" '
        f'fromto="{_f((px, py, 0.95))} {_f((px, py, 1.4))}" rgba="{shirt} 1" {common}/>',
        f'<geom name="{PERSON_GEOM_PREFIX}_head" type="sphere" size="0.12" '
        f'pos="{_f((px, py, 1.68))}" rgba="0.9 0.72 0.6 1" {common}/>',
    ]


def _posters(
    scene: SceneConfig, walls: list[Wall], rng: np.random.Generator, parts: _Parts
) -> None:
    for i, word in enumerate(scene.word_posters):  # low on the walls, where a car camera looks
        _, centre, normal, half_len = walls[int(rng.integers(4))]
        along = (-normal[1], normal[0], 0.0)
        u = (i + 0.5) / len(scene.word_posters) * 2 - 1 + float(rng.uniform(-0.15, 0.15))
        u *= half_len - 0.5
        pos = (
            centre[0] + along[0] * u + normal[0] * 0.012,
            centre[1] + along[1] * u + normal[1] * 0.012,
            0.32,  # 12-52 cm above the floor: in view of a camera 16 cm high from ~1 m away
        )
        name = f"{POSTER_GEOM_PREFIX}_{i}"
        parts.textured_plane(name, word_texture(word), 'texrepeat="1 1" specular="0"')
        parts.geoms.append(
            f'<geom name="{name}" type="plane" pos="{_f(pos)}" size="0.4 0.2 1" '
            f'xyaxes="{_f(along)} 0 0 1" material="{name}" contype="0" conaffinity="0"/>'
        )


def _walkers(scene: SceneConfig, track: Track, rng: np.random.Generator) -> list[str]:
    bodies = []
    for i, path in enumerate(walker_paths(scene, track)):
        wx, wy = path.position(track, 0.0)
        shirt = _f(rng.uniform(0.1, 0.9, 3))
        common = 'contype="0" conaffinity="1"'
        bodies.append(
            f'<body name="{WALKER_BODY_PREFIX}_{i}" mocap="true" pos="{_f((wx, wy, 0.0))}">'
            f'<geom type="capsule" size="0.07" fromto="0 -0.1 0.07 0 -0.1 0.85" rgba="0.2 0.2 0.3 1" {common}/>'
            f'<geom type="capsule" size="0.07" fromto="0 0.1 0.07 0 0.1 0.85" rgba="0.2 0.2 0.3 1" {common}/>'
            f'<geom type="capsule" size="0.18" fromto="0 0 0.95 0 0 1.4" rgba="{shirt} 1" {common}/>'
            f'<geom type="sphere" size="0.12" pos="0 0 1.68" rgba="0.9 0.72 0.6 1" {common}/></body>'
        )
    return bodies


def _screen(walls: list[Wall], rng: np.random.Generator, parts: _Parts) -> None:
    _, centre, normal, half_len = walls[int(rng.integers(4))]
    along = (-normal[1], normal[0], 0.0)
    u = float(rng.uniform(-1, 1)) * (half_len - 0.6)
    x, y = centre[0] + along[0] * u, centre[1] + along[1] * u
    parts.geoms.append(  # the TV's dark bezel, just in front of the wall
        f'<geom name="tv_bezel" type="box" size="0.38 0.23 0.01" '
        f'pos="{_f((x + normal[0] * 0.015, y + normal[1] * 0.015, 0.3))}" '
        f'xyaxes="{_f(along)} 0 0 1" rgba="0.05 0.05 0.05 1" contype="0" conaffinity="0"/>'
    )
    for k, picture in enumerate(SCREEN_PICTURES):
        name = f"{SCREEN_GEOM_PREFIX}_{k}"
        image = screen_picture(picture)
        rows, cols = image.shape[:2]
        parts.textures[name] = image
        parts.assets.append(
            f'<texture name="{name}" type="2d" builtin="flat" rgb1="0 0 0" '
            f'width="{cols}" height="{rows}"/>'
        )
        parts.assets.append(
            f'<material name="{name}" texture="{name}" texrepeat="1 1" specular="0" '
            'emission="0.6"/>'  # a screen gives light: less dependent on the room's
        )
        z = 0.3 if k == 0 else SCREEN_OFF_Z_M
        parts.geoms.append(
            f'<geom name="{name}" type="plane" size="0.35 0.2 1" '
            f'pos="{_f((x + normal[0] * 0.027, y + normal[1] * 0.027, z))}" '
            f'xyaxes="{_f(along)} 0 0 1" material="{name}" contype="0" conaffinity="0"/>'
        )


def _sun(scene: SceneConfig) -> str:
    light = scene.light
    if light.sun <= 0:
        return ""
    az, el = math.radians(light.sun_azimuth_deg), math.radians(light.sun_elevation_deg)
    direction = (-math.cos(el) * math.cos(az), -math.cos(el) * math.sin(az), -math.sin(el))
    return (
        f'<light name="sun" directional="true" castshadow="false" pos="0 0 5" '
        f'dir="{_f(direction)}" diffuse="{_f((light.sun,) * 3)}" specular="0 0 0"/>'
    )


def _car(scene: SceneConfig) -> str:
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
    return f"""<body name="{CAR_BODY}" pos="0 0 {chz + 0.01:.6g}">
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
    </body>"""


def build_scene(scene: SceneConfig, track: Track) -> BuiltScene:
    """MJCF and textures of the room: floor with the taped track, four walls, furniture, car.

    One random stream draws, in order, the floor, the walls, the person, the posters, the
    walkers and the screen (drawn last, so that rooms without one keep their stream)."""
    rng = np.random.default_rng([scene.seed, 3])
    obstacles = place_obstacles(scene, track)
    parts = _floor(scene, track, rng)
    walls = _walls(scene, rng, parts)
    _furniture(obstacles, scene.texture_richness, parts)
    if scene.person:
        parts.geoms += _person(scene, track, rng)
    _posters(scene, walls, rng, parts)
    bodies = _walkers(scene, track, rng)
    if scene.screen:
        _screen(walls, rng, parts)
    light = scene.light
    top_span_m = max(scene.room_y_m, scene.room_x_m * 3 / 4) + 0.2
    xml = f"""<mujoco model="privnav_room">
  <compiler angle="radian"/>
  <visual>
    <global offwidth="1024" offheight="1024"/>
    <quality shadowsize="0" offsamples="0"/>
    <!-- Only the headlight: each extra light costs ~0.1-0.2 ms/frame under llvmpipe. -->
    <headlight ambient="{_f((light.ambient,) * 3)}" diffuse="{_f((light.diffuse,) * 3)}" specular="0 0 0"/>
    <map znear="0.005" zfar="40"/>
  </visual>
  <asset>
    {chr(10).join(parts.assets)}
  </asset>
  <worldbody>
    {_sun(scene)}
    {chr(10).join(parts.geoms)}
    {chr(10).join(bodies)}
    <camera name="{TOP_CAMERA}" pos="0 0 8" xyaxes="1 0 0 0 1 0" projection="orthographic" fovy="{top_span_m:.6g}"/>
    {_car(scene)}
  </worldbody>
</mujoco>
"""
    return BuiltScene(xml=xml, textures=parts.textures, obstacles=obstacles)
