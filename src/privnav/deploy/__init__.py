"""Off the laptop: a trained policy as one ONNX file, and a donkeycar pilot part that runs it.

``privnav export RUN -o policy.onnx`` writes the deterministic policy (uint8 hash observation →
steering, throttle) with the hash spec, camera size and privnav version in the file's metadata
(:func:`export_onnx`; a driver folder by its own settings, :func:`export_driver`);
:class:`HashPilot` reads nothing else. On a road network, :class:`HashCamera` hashes each frame
once, :class:`NavigatorPart` localises the hash on a map and gives the pilot its command, the
map's steering and the arrival; the pilot and the navigator need the optional extra: ``pip
install "privnav[deploy]"``. :class:`SimCamera` is a camera whose car drives in ``privnav
sim-server``, so that the same parts run against privnav's room from another process.
"""

from __future__ import annotations

from privnav.deploy.export import export_driver, export_onnx
from privnav.deploy.parts import HashCamera, MapRecorder, NavigatorPart
from privnav.deploy.pilot import HashPilot, read_metadata
from privnav.deploy.sim_link import SimCamera

__all__ = [
    "HashCamera",
    "HashPilot",
    "MapRecorder",
    "NavigatorPart",
    "SimCamera",
    "export_driver",
    "export_onnx",
    "read_metadata",
]
