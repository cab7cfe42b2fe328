"""A privileged expert: pure pursuit on the ground-truth pose (never on the camera).

It proves the track is drivable and can drive demonstration or mapping laps.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from privnav.sim.car import CarConfig
from privnav.sim.track import Track


class PurePursuitDriver:
    """Steer toward the centreline point ``lookahead_m`` ahead of the rear axle.

    Pure pursuit: ``δ = atan(2 L sin α / l_d)``, with ``α`` the bearing of the target point
    from the car's heading, seen from the rear axle.

    Args:
        track: the loop to follow.
        car: the car's geometry (wheelbase, steering limit).
        lookahead_m: distance to the target point [m].
        throttle: constant throttle in [0, 1].
        offset_m: follow the line this far left of the centreline (negative: right) [m].
    """

    def __init__(
        self,
        track: Track,
        car: CarConfig,
        lookahead_m: float = 0.35,
        throttle: float = 0.6,
        offset_m: float = 0.0,
    ) -> None:
        if not lookahead_m > 0:
            raise ValueError(f"PurePursuitDriver: lookahead_m must be > 0; got {lookahead_m!r}")
        if not 0.0 <= throttle <= 1.0:
            raise ValueError(f"PurePursuitDriver: throttle must be in [0, 1]; got {throttle!r}")
        self.track = track
        self.car = car
        self.lookahead_m = lookahead_m
        self.throttle = throttle
        self.offset_m = offset_m

    def act(
        self, pos: tuple[float, float] | NDArray[np.float64], yaw_rad: float
    ) -> NDArray[np.float32]:
        """Action ``[steering, throttle]`` in the env's convention (+1 steers right)."""
        half_base = 0.5 * self.car.wheelbase_m
        rear_x = float(pos[0]) - half_base * math.cos(yaw_rad)
        rear_y = float(pos[1]) - half_base * math.sin(yaw_rad)
        s = self.track.project(rear_x, rear_y).s_m
        tx, ty, _ = self.track.pose_at(s + self.lookahead_m, self.offset_m)
        alpha = math.atan2(ty - rear_y, tx - rear_x) - yaw_rad
        distance = math.hypot(tx - rear_x, ty - rear_y)
        delta = math.atan2(2.0 * self.car.wheelbase_m * math.sin(alpha), distance)
        steering = -delta / math.radians(self.car.max_steer_deg)
        return np.array([np.clip(steering, -1.0, 1.0), self.throttle], dtype=np.float32)
