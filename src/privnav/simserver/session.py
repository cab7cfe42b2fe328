"""A client's session with the simulator: the scene it loaded and the car's episode in it."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from privnav.simserver.protocol import PROTOCOL_VERSION, check_scene, encode_image, error_message

log = logging.getLogger(__name__)


def make_scene_env(
    name: str,
    camera_px: tuple[int, int] = (120, 160),
    condition: str | None = None,
    **fields: Any,
) -> Any:
    """The env of scene ``name`` with raw grey observations (the server renders the RGB frame
    itself), a ``camera_px`` (height, width) camera, and no lane limit or time limit: the
    client decides when an episode ends. ``condition``: a road-network room under one of
    :data:`privnav.routes.CONDITIONS` (other light, or people).

    Raises:
        ValueError: an unknown scene or condition, or a condition on a loop scene.
    """
    import gymnasium as gym

    import privnav.envs  # noqa: F401  (registers the envs)
    from privnav.sim.rooms import SPLIT_OFFSETS, split_of

    check_scene(name)
    camera: dict[str, Any] = {"camera": {"height_px": camera_px[0], "width_px": camera_px[1]}}
    from privnav.routes import condition_fields

    check_condition(condition, [name])
    extra = condition_fields(condition)
    camera |= extra.get("scene", {})
    if "distribution" in extra:
        fields = {**fields, "distribution": extra["distribution"]}
    fields = {"max_cte_m": 1e3, "max_steps": 10**9, "scene": camera, **fields}
    if name in ("loop", "plain"):
        return gym.make("privnav/RoomLoop-v0", hash=None, preset=_preset(name), **fields)
    if name.startswith("loop-"):
        room_id = int(name.removeprefix("loop-"))
        split = split_of(room_id)
        return gym.make(
            "privnav/RandomRooms-v0",
            hash=None,
            rooms=split,
            n_rooms=room_id - SPLIT_OFFSETS[split] + 1,
            cache_size=1,
            **fields,
        )
    from privnav.navigation.mapping import make_network_env

    return make_network_env(None, {"room": int(name)}, **fields)


def check_condition(condition: str | None, scenes: Sequence[str]) -> str | None:
    """``condition`` itself, once known and served on road-network rooms only.

    Raises:
        ValueError: an unknown condition, or a scene that is not a road-network room.
    """
    from privnav.routes import condition_fields

    if condition is None:
        return None
    condition_fields(condition)  # a known one
    loops = [scene for scene in scenes if not scene.isdigit()]
    if loops:
        raise ValueError(f"condition {condition!r} is for road-network rooms; got scenes {loops}")
    return condition


def _preset(name: str) -> str:
    return "plain" if name == "plain" else "default"


@dataclass
class DonkeySession:
    """One client's session: the scene it loaded, and the car's episode in it."""

    scenes: Sequence[str]
    seed: int = 0
    camera_px: tuple[int, int] = (120, 160)
    condition: str | None = None
    env: Any = None
    scene: str | None = None
    steps: int = 0
    control: tuple[float, float] = (0.0, 0.0)
    info: dict[str, Any] = field(default_factory=dict)
    _envs: dict[str, Any] = field(default_factory=dict)
    _episodes: int = 0
    _teacher: Any = None

    def greeting(self) -> list[dict[str, Any]]:
        return [{"msg_type": "scene_selection_ready", "loaded": "1"}]

    def handle(self, message: dict[str, Any]) -> list[dict[str, Any]]:
        """The replies to one client message; a message it cannot act on gets an ``error``."""
        kind = message.get("msg_type")
        handler = self._HANDLERS.get(kind) if isinstance(kind, str) else None
        if handler is None:
            return [
                error_message(
                    f"unknown msg_type {kind!r}; expected one of {sorted(self._HANDLERS)}"
                )
            ]
        try:
            return handler(self, message)
        except (KeyError, TypeError, ValueError) as error:
            return [error_message(f"{kind}: {error}")]
        except Exception as error:  # the room failed: say so, and keep serving
            log.exception("%s failed", kind)
            return [error_message(f"{kind} failed in the simulator: {error!r}")]

    def _scene_names(self, message: dict[str, Any]) -> list[dict[str, Any]]:
        return [{"msg_type": "scene_names", "scene_names": list(self.scenes)}]

    def _load_scene(self, message: dict[str, Any]) -> list[dict[str, Any]]:
        name = message["scene_name"]
        if name not in self.scenes:
            raise ValueError(f"scene_name {name!r} is not served; served: {list(self.scenes)}")
        if name not in self._envs:
            log.info("building scene %s", name)
            self._envs[name] = make_scene_env(name, self.camera_px, self.condition)
        self.env, self.scene = self._envs[name], name
        self._reset()
        return [{"msg_type": "car_loaded"}]

    def _reset_car(self, message: dict[str, Any]) -> list[dict[str, Any]]:
        """Put the car at the scene's start. On a road network privnav's own fields place it:
        ``edge`` and ``s_m`` (metres along it), or a ``route`` (the edges to drive, in order:
        the commands follow it; ``s_m`` along its first edge, default 0); ``teacher: true``
        adds the route expert's steering and throttle to every telemetry until the next reset
        (a scripted person's eyes in the simulator: a real car has no such field)."""
        self._require_scene()
        start: dict[str, Any] = {k: message[k] for k in ("edge", "s_m", "route") if k in message}
        teacher = message.get("teacher", False)
        if not isinstance(teacher, bool):
            raise ValueError(f"teacher must be true or false; got {teacher!r}")
        if (start or teacher) and not self._network:
            raise ValueError(
                f"edge, s_m, route and teacher are for a road network; {self.scene!r} is not one"
            )
        if "route" in start:
            route = start["route"]
            if not (isinstance(route, list) and route and all(isinstance(e, str) for e in route)):
                raise ValueError(f"route must be a non-empty list of edge names; got {route!r}")
            if "edge" in start:
                raise ValueError("route starts on its first edge; leave edge out")
            start = {"route": list(route), "s_m": float(start.get("s_m", 0.0))}
        elif start:
            if set(start) != {"edge", "s_m"}:
                raise ValueError(f"edge and s_m come together; got only {sorted(start)}")
            start = {"edge": str(start["edge"]), "s_m": float(start["s_m"])}
        self._reset(start)
        if teacher:
            self._teacher = self.env.unwrapped.route_expert()
        return [self.telemetry()]

    def _control(self, message: dict[str, Any]) -> list[dict[str, Any]]:
        self._require_scene()
        steering = float(message["steering"])
        throttle = float(message["throttle"])
        if not (np.isfinite(steering) and np.isfinite(throttle)):
            raise ValueError(f"steering and throttle must be finite; got {steering}, {throttle}")
        self.control = (float(np.clip(steering, -1, 1)), float(np.clip(throttle, 0, 1)))
        _, _, _, _, self.info = self.env.step(np.array(self.control, dtype=np.float32))
        self.steps += 1
        return [self.telemetry()]

    def _exit_scene(self, message: dict[str, Any]) -> list[dict[str, Any]]:
        self.env = self.scene = None
        return self.greeting()

    def _protocol(self, message: dict[str, Any]) -> list[dict[str, Any]]:
        return [{"msg_type": "protocol_version", "version": PROTOCOL_VERSION}]

    def _ignore(self, message: dict[str, Any]) -> list[dict[str, Any]]:
        return []

    _HANDLERS = {  # noqa: RUF012 (a class-level table of methods)
        "get_scene_names": _scene_names,
        "load_scene": _load_scene,
        "reset_car": _reset_car,
        "control": _control,
        "exit_scene": _exit_scene,
        "get_protocol_version": _protocol,
        "car_config": _ignore,
        "cam_config": _ignore,
        "quit_app": _ignore,
    }

    def _require_scene(self) -> None:
        if self.env is None:
            raise ValueError("no scene loaded: send load_scene first")

    @property
    def _network(self) -> bool:
        return bool(self.scene and self.scene.isdigit())

    def _reset(self, start: dict[str, Any] | None = None) -> None:
        options = dict(start or {}) if self._network else {"start": 0.0}
        if self._network:  # the same room whatever the network env was last reset into
            options["room"] = int(str(self.scene))
        self._teacher = None  # until a reset_car asks for it again
        seed = self.seed if self._episodes == 0 else None
        _, self.info = self.env.reset(seed=seed, options=options)
        self._episodes += 1
        self.steps, self.control = 0, (0.0, 0.0)

    def telemetry(self) -> dict[str, Any]:
        room = self.env.unwrapped
        frame = room.sim.render_camera()  # the server is the camera: this frame is what it sends
        x, y = self.info.get("pos", (0.0, 0.0))
        return {
            "msg_type": "telemetry",
            "image": encode_image(frame),
            "pos_x": float(x),
            "pos_y": 0.0,
            "pos_z": float(y),
            "yaw": float(self.info.get("yaw", 0.0)),
            "speed": float(self.info.get("speed", 0.0)),
            "cte": float(self.info.get("cte", 0.0)),
            "hit": str(self.info.get("hit", "none")),
            "steering_angle": self.control[0],
            "throttle": self.control[1],
            "time": self.steps / 15.0,
            "scene": self.scene,
            **(self._route_fields() if self._network else {}),
        }

    def _route_fields(self) -> dict[str, Any]:
        """privnav's own telemetry on a road network: the edge the car is on, its metres along
        it, and the edges driven since the reset (the branch being taken once it is known)."""
        room = self.env.unwrapped
        fields = {
            "edge": str(room.tracker.edge),
            "edge_s": float(room.tracker.s_m),
            "edges_driven": room.edges_driven_so_far(),
        }
        if self._teacher is not None:
            steering, throttle = self._teacher.act(self.info["pos"], self.info["yaw"])
            fields |= {
                "edge_length_m": float(room.network.edges[room.tracker.edge].length_m),
                "teacher_steering": float(steering),
                "teacher_throttle": float(throttle),
            }
        return fields

    def leave(self) -> None:
        """The client has gone: the next one loads a scene and starts afresh, its first episode
        seeded by ``seed`` as the first client's was."""
        self.env = self.scene = None
        self._episodes = 0

    def close(self) -> None:
        for env in self._envs.values():
            env.close()
        self._envs.clear()
        self.env = self.scene = None
