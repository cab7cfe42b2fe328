"""Furniture and the person-like figure: what stands in the room and where (no MuJoCo here)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import NDArray

from privnav.sim.curves import nearest_distances
from privnav.sim.furniture import FURNITURE, ObstacleKind
from privnav.sim.network import network_of
from privnav.sim.scene import SceneConfig
from privnav.sim.track import Track


@dataclasses.dataclass(frozen=True)
class Obstacle:
    """A piece of furniture: a box (``size`` = half-extents x, y, z) or a cylinder (r, half-z)."""

    name: str
    kind: ObstacleKind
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


def place_obstacles(scene: SceneConfig, track: Track) -> list[Obstacle]:
    """Furniture at seeded random places: inside the room, clear of the lane, not overlapping.

    Every other piece is placed within 0.6 m of a lane edge, so the loop runs *beside* things.
    """
    rng = np.random.default_rng([scene.seed, 1])
    clear_m = track.half_width_m + scene.obstacle_clearance_m
    tape_points = (  # every taped edge of a road network, the loop alone as it always was
        track.points[::4] if track.config.network == "loop" else network_of(track).all_points()[::4]
    )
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
            gap = np.min(nearest_distances(fill, tape_points))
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


WALKER_LANE_GAP_M = 0.25
"""Gap between a lane edge and a walker's path [m]: they walk beside the lane, never on it."""
WALKER_SPAN_M = 1.6
"""Length of the stretch each walker paces to and fro [m]."""


@dataclasses.dataclass(frozen=True)
class WalkerPath:
    """A person pacing along the lane: arc length ``s0_m ± span/2`` at a fixed lateral offset."""

    s0_m: float
    offset_m: float
    """Signed distance from the centreline [m] (positive: left of the driving direction)."""
    phase: float
    speed_mps: float

    def position(self, track: Track, time_s: float) -> tuple[float, float]:
        """Where the walker stands at ``time_s`` (a smooth to-and-fro, peak speed ``speed_mps``)."""
        omega = self.speed_mps / (WALKER_SPAN_M / 2)
        s = self.s0_m + (WALKER_SPAN_M / 2) * math.sin(omega * time_s + self.phase)
        x, y, _ = track.pose_at(s, self.offset_m)
        return x, y


def walker_paths(scene: SceneConfig, track: Track) -> list[WalkerPath]:
    """The seeded paths of ``scene.walkers`` people, spread along the loop, on either side."""
    rng = np.random.default_rng([scene.seed, 4])
    offset = track.half_width_m + WALKER_LANE_GAP_M
    paths = []
    for i in range(scene.walkers):
        s0 = (i + rng.uniform(0.2, 0.8)) * track.length_m / max(scene.walkers, 1)
        side = float(rng.choice([-1.0, 1.0]))
        path = WalkerPath(
            s0, side * offset, float(rng.uniform(0, 2 * math.pi)), scene.walker_speed_mps
        )
        if track.config.network != "loop":  # a road network: never pace across another edge
            for _ in range(50):
                if _clear_of_network(path, track):
                    break
                path = dataclasses.replace(path, s0_m=float(rng.uniform(0, track.length_m)))
            else:
                continue
        paths.append(path)
    return paths


def _clear_of_network(path: WalkerPath, track: Track) -> bool:
    points = network_of(track).all_points()[::3]
    for s in np.linspace(-WALKER_SPAN_M / 2, WALKER_SPAN_M / 2, 9):
        x, y, _ = track.pose_at(path.s0_m + s, path.offset_m)
        if np.min(np.hypot(points[:, 0] - x, points[:, 1] - y)) < track.half_width_m + 0.15:
            return False
    return True


def person_pose(scene: SceneConfig, track: Track) -> tuple[float, float]:
    """Where the person-like figure stands: beside the lane, at a seeded point of the loop."""
    rng = np.random.default_rng([scene.seed, 2])
    s = rng.uniform(0, track.length_m)
    side = rng.choice([-1.0, 1.0])
    x, y, _ = track.pose_at(s, side * (track.half_width_m + scene.obstacle_clearance_m + 0.2))
    return x, y
