"""privnav's rooms behind the Donkey Simulator's socket protocol, so that car-side code (a
donkeycar ``Vehicle``, gym-donkeycar's ``DonkeyEnv``) drives them from its own process.

The protocol is the Donkey Simulator's (the Unity ``sdsandbox`` that gym-donkeycar talks to):
JSON objects over TCP, each one ``{"msg_type": ..., ...}``. privnav ends every message it sends
with a newline and reads the client's whether or not they are separated (gym-donkeycar 1.0
sends them back to back).

The simulator sends:

* ``scene_selection_ready`` when a client connects (and after ``exit_scene``);
* ``scene_names`` (``scene_names``: the rooms served) in reply to ``get_scene_names``;
* ``car_loaded`` once a ``load_scene`` (``scene_name``) has built that room;
* ``telemetry`` after every ``reset_car`` and every ``control``: ``image`` (the camera's RGB
  frame, base64 PNG, 120 x 160 by default), ``pos_x``, ``pos_y``, ``pos_z`` (Unity's axes: y is
  up, so privnav's (x, y) are ``pos_x``, ``pos_z``), ``speed`` (m/s), ``cte`` (m, positive left
  of the lane's centreline), ``hit`` (what the car touches, or ``"none"``), ``steering_angle``
  and ``throttle`` (the control applied), ``time`` (s since the reset), ``yaw`` (rad) and
  ``scene``;
* ``protocol_version`` in reply to ``get_protocol_version``;
* ``error`` (``error``: what was wrong) for a message it cannot act on, and ``busy`` to a second
  client while one is connected (then it closes that connection).

The client sends ``get_scene_names``, ``load_scene``, ``reset_car``, ``exit_scene``,
``get_protocol_version`` and ``control`` (``steering`` in [-1, 1], -1 sharpest left;
``throttle``, clipped to [0, 1]; both numbers or numeric strings; ``brake`` is ignored).
``car_config``, ``cam_config`` and ``quit_app`` are accepted and change nothing.

One difference from Unity, on purpose: the room advances one camera frame (1/15 s) per
``control``, in lock step, rather than in real time; gym-donkeycar's ``observe`` waits for the
frame after each control, so it drives the same, and runs are repeatable and as fast as the
machine allows.

On a road-network scene privnav adds its own fields (Donkey clients ignore them): ``reset_car``
may carry ``edge`` and ``s_m`` (a route's start), or ``route`` (the edges to drive, from ``s_m``
along the first) and ``teacher`` (``true``: each telemetry until the next reset adds the route
expert's ``teacher_steering`` and ``teacher_throttle``, a scripted person's eyes, and
``edge_length_m``); the telemetry adds ``edge``, ``edge_s`` and ``edges_driven``.

A scene name is ``loop`` (the thesis room), ``plain`` (the same loop in flat colours),
``loop-N`` (loop room ``N`` of a split, as ``privnav/RandomRooms-v0`` draws it) or ``N`` (road
network room ``N`` of a split, as ``privnav navmap --room N``). This server *is* the camera: it
sends raw frames, so it listens on the loopback address unless told otherwise.
"""

from __future__ import annotations

from typing import Any

from privnav.simserver.protocol import DEFAULT_PORT, DEFAULT_SCENES, MessageReader, check_scene

_LAZY = {
    "DonkeySession": "privnav.simserver.session",
    "make_scene_env": "privnav.simserver.session",
    "serve": "privnav.simserver.server",
    "connect": "privnav.simserver.server",
}
"""The parts that build rooms load MuJoCo; the protocol (a car's side of it) does not."""


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'privnav.simserver' has no attribute {name!r}")


__all__ = [
    "DEFAULT_PORT",
    "DEFAULT_SCENES",
    "DonkeySession",
    "MessageReader",
    "check_scene",
    "connect",
    "make_scene_env",
    "serve",
]
