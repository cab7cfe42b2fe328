"""A 1/10-scale Ackermann car as a kinematic bicycle model (no MuJoCo here).

The reference point is the middle of the wheelbase (HighwayEnv's ``kinematics.py`` form):
``β = atan(tan(δ) / 2)``, ``ẋ = v cos(ψ + β)``, ``ẏ = v sin(ψ + β)``, ``ψ̇ = 2 v sin(β) / L``.
Steering follows its command at a limited rate; speed follows the throttle to first order.
"""

from __future__ import annotations

import dataclasses
import math


def slip_angle(steer_rad: float) -> float:
    """Angle β between the heading and the velocity of the wheelbase's middle [rad].

    ``β = atan(tan(δ) / 2)`` for front-wheel angle ``δ`` (kinematic bicycle, reference point
    halfway between the axles).
    """
    return math.atan(0.5 * math.tan(steer_rad))


@dataclasses.dataclass(frozen=True)
class CarConfig:
    """Geometry and dynamics of the car."""

    wheelbase_m: float = 0.25
    """Distance between the axles [m]."""
    length_m: float = 0.40
    """Body length [m] (collision box)."""
    width_m: float = 0.20
    """Body width [m] (collision box)."""
    height_m: float = 0.12
    """Body height [m]."""
    max_steer_deg: float = 25.0
    """Steering angle at full lock [deg]."""
    steer_rate_deg_s: float = 300.0
    """Fastest the steering angle can change [deg/s]."""
    max_speed_mps: float = 1.0
    """Speed at full throttle [m/s]."""
    speed_time_constant_s: float = 0.3
    """First-order time constant of the speed response [s]."""
    substeps: int = 4
    """Integration steps per control step."""

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
                raise ValueError(f"CarConfig: {field.name} must be a number > 0; got {value!r}")
        if self.max_steer_deg >= 90:
            raise ValueError(f"CarConfig: max_steer_deg must be < 90; got {self.max_steer_deg}")


@dataclasses.dataclass
class CarState:
    """Pose and internal state of the car."""

    x_m: float
    y_m: float
    yaw_rad: float
    speed_mps: float = 0.0
    steer_rad: float = 0.0
    """Current front-wheel angle [rad]; positive turns left."""

    @property
    def forward_speed_mps(self) -> float:
        """Speed along the car's heading [m/s] (the velocity is ``β`` off the heading)."""
        return self.speed_mps * math.cos(slip_angle(self.steer_rad))


class BicycleModel:
    """Advance a :class:`CarState` under (steering, throttle) commands.

    Args:
        config: car geometry and limits.

    >>> model = BicycleModel(CarConfig())
    >>> state = CarState(0.0, 0.0, 0.0)
    >>> for _ in range(30):
    ...     state = model.step(state, steering=0.0, throttle=1.0, dt_s=1 / 15)
    >>> round(state.speed_mps, 2), round(state.y_m, 6)
    (1.0, 0.0)
    """

    def __init__(self, config: CarConfig) -> None:
        self.config = config
        self.max_steer_rad = math.radians(config.max_steer_deg)

    def step(self, state: CarState, steering: float, throttle: float, dt_s: float) -> CarState:
        """Integrate one control interval.

        Args:
            state: the state at the start of the interval (not modified).
            steering: −1 (sharpest left) … +1 (sharpest right), as gym-donkeycar.
            throttle: 0 (stop) … 1 (full speed).
            dt_s: control interval [s].
        """
        cfg = self.config
        target_steer = -float(min(max(steering, -1.0), 1.0)) * self.max_steer_rad
        target_speed = float(min(max(throttle, 0.0), 1.0)) * cfg.max_speed_mps
        h = dt_s / cfg.substeps
        max_steer_change = math.radians(cfg.steer_rate_deg_s) * h
        speed_gain = 1.0 - math.exp(-h / cfg.speed_time_constant_s)
        x, y, yaw, v, steer = state.x_m, state.y_m, state.yaw_rad, state.speed_mps, state.steer_rad
        for _ in range(cfg.substeps):
            steer += min(max(target_steer - steer, -max_steer_change), max_steer_change)
            v += (target_speed - v) * speed_gain
            slip = slip_angle(steer)
            x += v * math.cos(yaw + slip) * h
            y += v * math.sin(yaw + slip) * h
            yaw += 2.0 * v * math.sin(slip) / cfg.wheelbase_m * h
        yaw = math.atan2(math.sin(yaw), math.cos(yaw))
        return CarState(x, y, yaw, v, steer)
