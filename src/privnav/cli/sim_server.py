"""``privnav sim-server`` (privnav's rooms as a Donkey Simulator that listens) and
``privnav-donkey-sim`` (the same simulator as the binary gym-donkeycar 1.0 starts: it connects)."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

SCENES_ENV = "PRIVNAV_SIM_SCENES"
"""``privnav-donkey-sim`` serves these comma-separated scenes (gym-donkeycar passes it no room)."""


def cmd_sim_server(args: argparse.Namespace) -> None:
    from privnav.simserver import check_scene, serve

    scenes = [check_scene(s) for s in (args.room or ["loop"])]
    try:
        height, width = (int(n) for n in args.camera.lower().split("x"))
    except ValueError:
        raise ValueError(
            f"--camera must be HEIGHTxWIDTH, e.g. 120x160; got {args.camera!r}"
        ) from None

    def ready(port: int) -> None:
        print(f"privnav sim-server: {', '.join(scenes)} on {args.host}:{port}", flush=True)

    try:
        serve(
            scenes, host=args.host, port=args.port, seed=args.seed, camera_px=(height, width),
            ready=ready, condition=args.condition,
        )  # fmt: skip
    except KeyboardInterrupt:
        pass


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    from privnav.simserver import DEFAULT_PORT

    p = sub.add_parser(
        "sim-server",
        help="serve a room to a car in another process (the Donkey Simulator's protocol)",
        description=(
            "Serve privnav's room over TCP with the Donkey Simulator's JSON messages: the car "
            "side (a donkeycar Vehicle with privnav.deploy.SimCamera, or any Donkey client) "
            "sends control and gets telemetry with the camera frame, one frame per control. "
            "One car at a time; the next car gets a fresh episode. The server is the camera: "
            "it sends raw frames, so it listens on the loopback address by default. The "
            "protocol: docs/deployment.md."
        ),
    )
    p.add_argument(
        "--room",
        action="append",
        default=None,
        help="a scene to serve (repeatable; default: loop): loop, plain, loop-N (loop room N "
        "of a split) or N (road-network room N, as `privnav navmap --room N`)",
    )
    p.add_argument(
        "--port",
        type=int,
        default=DEFAULT_PORT,
        help="TCP port; 0 picks a free one (default: %(default)s)",
    )
    p.add_argument(
        "--host", default="127.0.0.1", help="address to listen on (default: %(default)s)"
    )
    p.add_argument("--seed", type=int, default=0, help="the first episode's seed (default: 0)")
    p.add_argument(
        "--camera",
        default="120x160",
        help="the camera's HEIGHTxWIDTH in pixels (default: %(default)s, the Donkey camera's)",
    )
    p.add_argument(
        "--condition",
        default=None,
        help="serve road-network rooms under this: dim or bright (the same room in other "
        "light) or people (people walking in it); default: the room as it is",
    )
    p.set_defaults(func=cmd_sim_server)


def donkey_sim_main(argv: Sequence[str] | None = None) -> int:
    """``privnav-donkey-sim``: takes the Unity simulator's arguments (``--port P``,
    ``-nographics``, ``-batchmode``, ``-logFile F``), connects to gym-donkeycar on
    ``127.0.0.1:P`` (``DONKEY_SIM_HOST`` to change it) and serves the scenes of
    ``PRIVNAV_SIM_SCENES`` (default: loop, plain, loop-2000000, 2000000: gym-donkeycar's levels
    0-3). Point ``DONKEY_SIM_PATH`` at it."""
    import logging

    from privnav.simserver import DEFAULT_PORT, DEFAULT_SCENES, connect

    parser = argparse.ArgumentParser(prog="privnav-donkey-sim", description=donkey_sim_main.__doc__)
    parser.add_argument("--port", type=int, default=DEFAULT_PORT)
    parser.add_argument("-logFile", default=None, help="write the log here (Unity's flag)")
    parser.add_argument("-nographics", action="store_true", help="accepted (always headless)")
    parser.add_argument("-batchmode", action="store_true", help="accepted")
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.INFO,
        format="%(asctime)s privnav-donkey-sim: %(message)s",
        filename=args.logFile,
    )
    logging.getLogger("OpenGL").setLevel(logging.WARNING)
    scenes = [s for s in os.environ.get(SCENES_ENV, "").split(",") if s] or list(DEFAULT_SCENES)
    try:
        connect(scenes, host=os.environ.get("DONKEY_SIM_HOST", "127.0.0.1"), port=args.port)
    except (ValueError, ConnectionError) as error:
        print(f"privnav-donkey-sim: {error}", file=sys.stderr)
        return 2
    return 0
