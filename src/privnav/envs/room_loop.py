"""``privnav/RoomLoop-v0``: drive a closed taped loop in an indoor room from a camera hash."""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from collections.abc import Mapping
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from privnav.config import from_mapping
from privnav.envs.config import RoomLoopConfig
from privnav.envs.rewards import REWARDS
from privnav.hashes import HashHistory, ImageHash, make_hash, rgb_to_grey
from privnav.sim.car import BicycleModel, CarState
from privnav.sim.scene import SceneConfig
from privnav.sim.world import RoomSim

NETWORK_ONLY = ("junction_starts", "merge_starts", "off_loop_share", "untaped_share")
"""The :class:`RoomLoopConfig` fields only a road network reads (the loop refuses them)."""


class RoomLoopEnv(gym.Env[NDArray[np.uint8], NDArray[np.float32]]):
    """A 1/10-scale car follows a taped closed loop in a furnished room, seeing only a hash.

    ## Action Space
    ``Box([-1, 0], [1, 1], float32)``: steering (−1 sharpest left, +1 sharpest right) and
    throttle (0 stopped, 1 full speed), as gym-donkeycar. One action per camera frame (15 Hz).

    ## Observation Space
    ``hash=None``: the grey camera frame ``uint8 (1, H, W)`` (default 120×160). With a hash spec:
    ``h.encode(frame)``, ``uint8 (C, L, L)``; the frame itself never leaves the env. With
    ``frame_stack=k``: the last ``k`` of these, oldest first, ``(k * C, L, L)``.

    ## Rewards
    ``donkey`` (default): :func:`~privnav.envs.rewards.donkey_reward` on the car's forward speed
    (eq. 5.4); ``progress``: the same on its speed along the loop.

    ## Starting State
    A random point of the loop (arc-length fraction uniform in [0, 1)), heading ±5° and offset
    ±5 cm; ``reset(options={"start": s})`` starts exactly on the centreline at fraction ``s``
    (``lateral_m`` and ``heading_deg`` add an exact offset).

    ## Episode End
    Terminated when ``|cte| > max_cte_m`` or the car touches a wall or furniture; truncated after
    ``max_steps`` steps.

    ## Info
    ``cte`` (m, positive left of the centreline), ``pos`` (x, y m), ``yaw`` (rad), ``speed``,
    ``forward_vel`` and ``track_vel`` (m/s), ``hit`` (name touched or "none"), ``s`` (arc length
    m), ``progress`` (signed fraction of the loop since the start), ``laps`` (whole forward laps).

    ## Arguments
    ``hash``: a hash spec (or ``ImageHash``; ``None`` = the raw grey frame), built once here; the
    fields of :class:`RoomLoopConfig` (unknown names fail listing the valid ones); ``render_mode`` (``"rgb_array"``: a top-down view
    of the room with the car's trail — never the camera's view) and ``debug_view`` (allow
    :meth:`debug_camera_frame`, which returns raw pixels; off by default).

    ## Version History
    * v0: initial version.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 15}  # noqa: RUF012 (Gymnasium API)
    network_task: ClassVar[bool] = False
    """Whether this env drives a road network (the network-only settings need one)."""

    def __init__(
        self,
        hash: str | Mapping[str, Any] | ImageHash | None = None,
        render_mode: str | None = None,
        debug_view: bool = False,
        **kwargs: Any,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"RoomLoopEnv: render_mode must be None or one of {self.metadata['render_modes']}; "
                f"got {render_mode!r}"
            )
        self.config = from_mapping(RoomLoopConfig, kwargs, "RoomLoopEnv")
        if not self.network_task:
            self._refuse_network_settings()
        self.hash: ImageHash = make_hash(hash)
        self.render_mode = render_mode
        self.debug_view = debug_view
        self._use_room(self._first_room())
        self._reward = REWARDS[self.config.reward]
        cam = self.scene_config.camera
        channels, height, width = self.hash.output_shape(cam.height_px, cam.width_px)
        self._history = HashHistory(self.config.frame_stack)
        self.observation_space = spaces.Box(
            0, 255, (channels * self.config.frame_stack, height, width), dtype=np.uint8
        )
        self.action_space = spaces.Box(
            np.array([-1.0, 0.0], np.float32), np.array([1.0, 1.0], np.float32), dtype=np.float32
        )
        self._state = CarState(0.0, 0.0, 0.0)
        self._s_m = 0.0
        self._progress_m = 0.0
        self._steps = 0
        self._trail: deque[tuple[float, float]] = deque(maxlen=self.config.trail_length)

    def _refuse_network_settings(self) -> None:
        """Fail on a road network's settings given to the loop, which would ignore them."""
        defaults = {f.name: f.default for f in dataclasses.fields(RoomLoopConfig)}
        given = {
            name: getattr(self.config, name)
            for name in NETWORK_ONLY
            if getattr(self.config, name) != defaults[name]
        }
        if given:
            settings = ", ".join(f"{name}={value!r}" for name, value in given.items())
            raise ValueError(
                f"{type(self).__name__}: {', '.join(NETWORK_ONLY)} are for road networks "
                f"(privnav/RoadNetwork-v0, privnav/RandomNetworks-v0), and the loop would "
                f"ignore them; got {settings}"
            )

    # -- the room ---------------------------------------------------------------------------
    def _first_room(self) -> SceneConfig:
        return self.config.scene_config()

    def _use_room(self, scene: SceneConfig, sim: RoomSim | None = None) -> None:
        """Drive in ``scene`` from now on (its compiled ``sim`` if one is at hand)."""
        self.scene_config = scene
        self.sim = sim or RoomSim(scene)
        self.track = self.sim.track
        self.car = BicycleModel(scene.car)
        self.dt_s = 1.0 / scene.camera.fps

    # -- the camera: the only place raw pixels exist --------------------------------------------
    def _observe(self, first: bool = False) -> NDArray[np.uint8]:
        """The camera's output: the hash of this frame (with ``frame_stack`` > 1, behind the
        last hashes; ``first``: of a new episode, which fills the history)."""
        hashed = self.hash.encode(self.sim.render_camera())  # a grey hash takes its luma
        return self._history.start(hashed) if first else self._history.push(hashed)

    def debug_camera_frame(self) -> NDArray[np.uint8]:
        """The raw grey camera frame ``(H, W)``. Only with ``debug_view=True``: it breaks privacy."""
        if not self.debug_view:
            raise PermissionError(
                "RoomLoopEnv: raw camera frames are private; create the env with debug_view=True "
                "to look at them"
            )
        return rgb_to_grey(self.sim.render_camera())

    # -- the Gymnasium API ------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.uint8], dict[str, Any]]:
        super().reset(seed=seed)
        options = dict(options or {})
        self._reset_room(options)
        start = options.pop("start", None)
        lateral_m = float(options.pop("lateral_m", 0.0))
        heading_deg = float(options.pop("heading_deg", 0.0))
        if options:
            raise ValueError(
                f"{type(self).__name__}.reset: unknown option(s) {sorted(options)}; valid: "
                f"{sorted(self.reset_options)}"
            )
        if start is None:
            fraction = self._random_start()
            offset = float(self.np_random.uniform(-1, 1)) * self.config.start_lateral_noise_m
            heading_noise = math.radians(self.config.start_heading_noise_deg)
            heading_noise *= float(self.np_random.uniform(-1, 1))
        else:
            if (
                isinstance(start, bool)
                or not isinstance(start, int | float)
                or not 0.0 <= start < 1.0
            ):
                raise ValueError(
                    f"RoomLoopEnv.reset: options['start'] must be in [0, 1); got {start!r}"
                )
            fraction, offset, heading_noise = float(start), lateral_m, math.radians(heading_deg)
        x, y, heading = self.track.pose_at(fraction * self.track.length_m, offset)
        self._state = CarState(x, y, heading + heading_noise)
        self.sim.set_car_pose(x, y, self._state.yaw_rad)
        projection = self.track.project(x, y)
        self._s_m = projection.s_m
        self._progress_m = 0.0
        self._steps = 0
        self._trail.clear()
        self._trail.append((x, y))
        self.sim.set_time(0.0)
        return self._observe(first=True), self._info(projection.cte_m, "none", 0.0)

    reset_options = frozenset({"start", "lateral_m", "heading_deg"})
    """``start``: arc-length fraction in [0, 1) (else a random start with the configured noise);
    ``lateral_m`` / ``heading_deg``: an exact offset from that centreline point."""

    def _random_start(self) -> float:
        """A random start's arc-length fraction: uniform, or (``bend_starts``) before a bend."""
        share = self.config.bend_starts
        if share > 0 and self.np_random.random() < share:
            track = self.track
            i = int(self.np_random.choice(len(track.bend_weights), p=track.bend_weights))
            lead_m = float(self.np_random.uniform(0.5, 2.0))
            return float((track.s_m[i] - lead_m) % track.length_m / track.length_m)
        return float(self.np_random.uniform(0.0, 1.0))

    def _reset_room(self, options: dict[str, Any]) -> None:
        """Choose the room of the next episode (one room here; see ``RandomRoomsEnv``)."""

    def _untape(self, edges: tuple[str, ...]) -> None:
        """Drive on in this room with ``edges`` untaped: only rooms drawn per episode are
        redrawn (``RandomRoomsEnv``)."""
        raise NotImplementedError(f"{type(self).__name__}: one room, drawn once")

    def step(
        self, action: NDArray[np.float32]
    ) -> tuple[NDArray[np.uint8], float, bool, bool, dict[str, Any]]:
        steering, throttle = (float(a) for a in np.asarray(action, dtype=np.float64).reshape(2))
        # act and simulate
        self._state = self.car.step(self._state, steering, throttle, self.dt_s)
        state = self._state
        self.sim.set_time((self._steps + 1) * self.dt_s)  # people walking beside the lane
        self.sim.set_car_pose(state.x_m, state.y_m, state.yaw_rad)
        touching = self.sim.touching()
        hit = touching[0] if touching else "none"
        cte_m, delta_m = self._follow(state.x_m, state.y_m)
        self._progress_m += delta_m
        self._steps += 1
        self._trail.append((state.x_m, state.y_m))
        # observe
        observation = self._observe()
        # reward, terminated, truncated, info
        track_vel = delta_m / self.dt_s
        info = self._info(cte_m, hit, track_vel)
        terminated = abs(cte_m) > self.config.max_cte_m or hit != "none"
        truncated = self._steps >= self.config.max_steps or self._at_end()
        reward = self._reward.fn(
            cte_m, self.config.max_cte_m, info[self._reward.speed], hit, terminated
        )
        return observation, float(reward), terminated, truncated, info

    def _follow(self, x_m: float, y_m: float) -> tuple[float, float]:
        """Where the car now is on the lane: its cross-track error and the metres it moved along
        it since the last step (the road-network task follows its edges instead)."""
        projection = self.track.project(x_m, y_m)
        delta_m = self.track.progress_delta(self._s_m, projection.s_m)
        self._s_m = projection.s_m
        return projection.cte_m, delta_m

    def _at_end(self) -> bool:
        """Whether the lane has ended (a loop never does; a road network's dead end does)."""
        return False

    def _info(self, cte: float, hit: str, track_vel: float) -> dict[str, Any]:
        state = self._state
        progress = self._progress_m / self.track.length_m
        return {
            "cte": float(cte),
            "pos": (float(state.x_m), float(state.y_m)),
            "yaw": float(state.yaw_rad),
            "speed": float(state.speed_mps),
            "forward_vel": float(state.forward_speed_mps),
            "track_vel": float(track_vel),
            "hit": hit,
            "s": float(self._s_m),
            "progress": float(progress),
            "laps": max(0, math.floor(progress)),
        }

    def render(self) -> NDArray[np.uint8] | None:
        """Top-down view ``(480, 640, 3)`` with the trail; never the car camera's frame."""
        if self.render_mode != "rgb_array":
            return None
        return self.sim.render_top(np.array(self._trail))

    def close(self) -> None:
        self.sim.close()
        super().close()
