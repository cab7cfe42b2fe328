"""Scene configuration: the camera, the room and its named presets (no MuJoCo here)."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from privnav.config import replace_checked
from privnav.sim.car import CarConfig
from privnav.sim.furniture import FURNITURE
from privnav.sim.track import TrackConfig

RGB = tuple[int, int, int]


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
class LightConfig:
    """The room's lighting: the camera-mounted headlight and an optional directional "sun"."""

    ambient: float = 0.7
    """Headlight ambient intensity (0..1): lights every surface evenly."""
    diffuse: float = 0.3
    """Headlight diffuse intensity (0..1): shading by surface angle to the camera."""
    sun: float = 0.0
    """Intensity of a directional light (0 = none; each light costs ~0.1-0.2 ms/frame)."""
    sun_azimuth_deg: float = 45.0
    """Compass direction the sun light comes from [deg], 0 = from +x, anticlockwise."""
    sun_elevation_deg: float = 50.0
    """Height of the sun light above the horizon [deg]."""

    def scaled(self, factor: float) -> dict[str, float]:
        """Overrides that dim (``factor`` < 1) or brighten the headlight, capped at 1.

        >>> LightConfig().scaled(0.5)
        {'ambient': 0.35, 'diffuse': 0.15}
        """
        return {
            "ambient": min(1.0, self.ambient * factor),
            "diffuse": min(1.0, self.diffuse * factor),
        }

    def __post_init__(self) -> None:
        for key in ("ambient", "diffuse", "sun"):
            value = getattr(self, key)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"LightConfig: {key} must be in [0, 1]; got {value!r}")
        if not 0.0 < self.sun_elevation_deg <= 90.0:
            raise ValueError(
                f"LightConfig: sun_elevation_deg must be in (0, 90]; got {self.sun_elevation_deg!r}"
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
    walkers: int = 0
    """People walking to and fro beside the lane (never onto it); touching one is a collision."""
    walker_speed_mps: float = 0.5
    """Walking speed of the people [m/s]."""
    floor_rgb: RGB = (150, 118, 84)
    """Base colour of the (wooden) floor."""
    tape_edge_rgb: RGB = (245, 245, 245)
    """Colour of the two edge tapes."""
    tape_centre_rgb: RGB = (250, 205, 30)
    """Colour of the dashed centre line."""
    wall_tint: tuple[float, float, float] = (1.0, 1.0, 1.0)
    """Multiplies the walls' base colours (per channel)."""
    light: LightConfig = dataclasses.field(default_factory=LightConfig)
    word_posters: tuple[str, ...] = ()
    """Words printed on white posters hung low on the walls (black text, Pillow's font): the
    private text an attacker might read (privacy tests)."""
    screen: bool = False
    """A wall screen (a 70x40 cm TV, low on a wall) whose picture changes: one of
    ``privnav.sim.textures.SCREEN_PICTURES`` at a time, set with ``RoomSim.show_picture``
    (privacy tests)."""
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
        if not 0 <= self.walkers <= 8 or not self.walker_speed_mps > 0:
            raise ValueError(
                "SceneConfig: walkers must be in 0..8 and walker_speed_mps > 0; got "
                f"walkers={self.walkers!r}, walker_speed_mps={self.walker_speed_mps!r}"
            )
        for key in ("floor_rgb", "tape_edge_rgb", "tape_centre_rgb"):
            value = getattr(self, key)
            if len(value) != 3 or any(not 0 <= c <= 255 for c in value):
                raise ValueError(f"SceneConfig: {key} must be 3 values in 0..255; got {value!r}")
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


def make_scene(preset: str = "default", overrides: Mapping[str, Any] | None = None) -> SceneConfig:
    """A preset room, with nested overrides (``{"camera": {"width_px": 64}}``) checked by name.

    Raises:
        ValueError: an unknown preset (lists the valid ones), an unknown key, or a bad value.
    """
    if preset not in PRESETS:
        raise ValueError(
            f"make_scene: unknown preset {preset!r}; valid presets: {', '.join(PRESETS)}"
        )
    return replace_checked(PRESETS[preset], overrides, "SceneConfig")
