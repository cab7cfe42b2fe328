"""A donkeycar camera part whose camera is a car in ``privnav sim-server`` (another process,
another environment): the car side runs as it would on a car, against privnav's room.

Numpy, Pillow and the standard library only, so that it runs in donkeycar's own environment.
"""

from __future__ import annotations

import json
import socket
import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.simserver.protocol import DEFAULT_PORT, MessageReader, decode_image


class SimCamera:
    """``cam/image_array`` from a simulated car, driven by the pilot's last angle and throttle.

    Connects to ``privnav sim-server`` on ``host:port``, loads ``scene`` (default: the first
    the server serves) and resets the car. Each ``run(angle, throttle)`` sends that control (the
    pilot's outputs of the loop before; ``None`` on the first loop: no control, the reset's frame)
    and returns the frame after it, with the simulator's pose: ``(image, (x, y), cte, hit)``.
    The frame goes to :class:`~privnav.deploy.HashCamera`, which drops it. On a road-network
    scene ``start`` (edge, metres along it) places the car there at every reset, and the
    telemetry names the edge the car is on and the edges it has driven; ``reset`` adds fields
    of the server's own to every ``reset_car`` (a ``route`` to drive, ``teacher``: see
    :mod:`privnav.simserver`).
    """

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = DEFAULT_PORT,
        scene: str | None = None,
        timeout_s: float = 60.0,
        start: tuple[str, float] | None = None,
        reset: dict[str, Any] | None = None,
    ) -> None:
        self.sock = socket.create_connection((host, port), timeout=timeout_s)
        self.reader = MessageReader()
        self._pending: list[dict[str, Any]] = []
        first = self._expect("scene_selection_ready", "busy")
        if first["msg_type"] == "busy":
            self.sock.close()
            raise ConnectionError(f"SimCamera: {host}:{port} is busy: {first.get('error')}")
        self._send({"msg_type": "get_scene_names"})
        names = self._expect("scene_names")["scene_names"]
        if scene is not None and scene not in names:
            self.sock.close()
            raise ValueError(f"SimCamera: scene {scene!r} is not served; served: {names}")
        self.scene = scene or names[0]
        self._send({"msg_type": "load_scene", "scene_name": self.scene})
        self._expect("car_loaded")
        self.start, self.reset_fields = start, dict(reset or {})
        self.telemetry = self.reset()
        self.steps = 0

    def reset(self) -> dict[str, Any]:
        """Put the car back at the start; the telemetry of its first frame."""
        where = {} if self.start is None else {"edge": self.start[0], "s_m": self.start[1]}
        self._send({"msg_type": "reset_car", **where, **self.reset_fields})
        self.telemetry = self._expect("telemetry")
        return self.telemetry

    def run(
        self, angle: float | None, throttle: float | None
    ) -> tuple[NDArray[np.uint8], tuple[float, float], float, str]:
        if angle is not None and throttle is not None:
            self._send(
                {"msg_type": "control", "steering": float(angle), "throttle": float(throttle)}
            )
            self.telemetry = self._expect("telemetry")
            self.steps += 1
        t = self.telemetry
        return decode_image(t["image"]), (t["pos_x"], t["pos_z"]), t["cte"], t["hit"]

    def shutdown(self) -> None:
        self.sock.close()

    def _send(self, message: dict[str, Any]) -> None:
        self.sock.sendall((json.dumps(message) + "\n").encode())

    def _expect(self, *kinds: str) -> dict[str, Any]:
        """The next message of one of ``kinds``; an ``error`` from the server is raised."""
        deadline = time.monotonic() + (self.sock.gettimeout() or 60.0)
        while time.monotonic() < deadline:
            while self._pending:
                message = self._pending.pop(0)
                if message.get("msg_type") in kinds:
                    return message
                if message.get("msg_type") == "error":
                    raise RuntimeError(f"SimCamera: the server says: {message.get('error')}")
            data = self.sock.recv(1 << 16)
            if not data:
                raise ConnectionError("SimCamera: the server closed the connection")
            self._pending.extend(self.reader.feed(data))
        raise TimeoutError(f"SimCamera: no {' or '.join(kinds)} from the server")


__all__ = ["SimCamera", "decode_image"]
