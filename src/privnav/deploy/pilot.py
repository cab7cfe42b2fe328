"""The car's side of an exported policy: its metadata, and :class:`HashPilot`, the donkeycar
part that runs it (numpy and onnxruntime; no torch)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.hashes import nonzero_bins

DEPLOY_HINT = 'pip install "privnav[deploy]"'
METADATA_KEY = "privnav"
"""The ONNX metadata_props key holding the JSON that describes the policy's sensor."""
BINS_INPUT = "observation_bins"
"""The input :func:`session_reading_bins` gives a graph in place of its ``NonZero``."""


def _require(module: str) -> Any:
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImportError(f"privnav.deploy needs {module}: {DEPLOY_HINT}") from None


def read_metadata(path: str | Path) -> dict[str, Any]:
    """The privnav metadata of an exported policy (hash spec, camera size, version)."""
    onnx = _require("onnx")
    proto = onnx.load(str(path), load_external_data=False)
    for entry in proto.metadata_props:
        if entry.key == METADATA_KEY:
            result: dict[str, Any] = json.loads(entry.value)
            return result
    raise ValueError(f"{path} is not a privnav policy (no '{METADATA_KEY}' metadata)")


def session_reading_bins(path: str | Path, threads: int = 1) -> tuple[Any, bool]:
    """An onnxruntime session of an exported policy, and whether it reads the observation's
    non-zero bins from the input :data:`BINS_INPUT` (``(2, n)`` int64: each bin's row and flat
    position, as ``NonZero`` of the batch flattened by rows gives them).

    A graph that reads only the hash's non-zero bins finds them with one ``NonZero``, which
    onnxruntime runs in ~0.5 ms on a colour hash, a fifth of the pilot's time;
    :func:`~privnav.hashes.nonzero_bins` finds them 5x faster. So that node is cut from the
    graph, and its output becomes an input; the file keeps its dense ``observation`` input
    (``privnav export`` is unchanged). Any other graph runs as it is."""
    ort = _require("onnxruntime")
    onnx = _require("onnx")
    proto = onnx.load(str(path))
    graph = proto.graph
    found = [node for node in graph.node if node.op_type == "NonZero"]
    producers = {out: node for node in graph.node for out in node.output}
    source = producers.get(found[0].input[0]) if len(found) == 1 else None
    reads_bins = (
        source is not None and source.op_type == "Reshape" and source.input[0] == "observation"
    )
    if reads_bins:
        node = found[0]
        graph.node.remove(node)
        for consumer in graph.node:
            for k, name in enumerate(consumer.input):
                if name == node.output[0]:
                    consumer.input[k] = BINS_INPUT
        graph.input.append(
            onnx.helper.make_tensor_value_info(BINS_INPUT, onnx.TensorProto.INT64, [2, None])
        )
    options = ort.SessionOptions()
    options.intra_op_num_threads = threads
    options.inter_op_num_threads = 1
    session = ort.InferenceSession(
        proto.SerializeToString(), options, providers=["CPUExecutionProvider"]
    )
    return session, reads_bins


class HashPilot:
    """A donkeycar part: the camera's RGB frame in, (angle, throttle) out; the frame is hashed
    at once and dropped.

    Args:
        path: a policy exported by ``privnav export``; the hash and camera size come from it.
        threads: onnxruntime intra-op threads (1: leave the car's other parts a core).

    In a donkeycar vehicle (``manage.py``), after the camera part::

        from privnav.deploy import HashPilot
        V.add(HashPilot("policy.onnx"), inputs=["cam/image_array"],
              outputs=["pilot/angle", "pilot/throttle"], run_condition="run_pilot")

    Only the hash ever reaches the policy or any attribute of the part: nothing image-sized is
    kept between calls (a policy trained with ``frame_stack`` > 1 keeps that many hashes; the
    first frame fills them).

    A road-network policy (``task: network``) takes the navigator's command as a second input
    (a name of the metadata's ``commands`` or its index; ``follow`` when none is given)::

        V.add(HashPilot("policy.onnx"), inputs=["cam/image_array", "nav/command"], ...)

    Beside :class:`~privnav.deploy.parts.HashCamera` and
    :class:`~privnav.deploy.parts.NavigatorPart`, ``from_hash=True`` takes the camera's hash
    instead of the frame, and the navigator's prior steering and arrival (see
    :mod:`privnav.deploy.parts`).
    """

    def __init__(
        self,
        path: str | Path,
        threads: int = 1,
        from_hash: bool = False,
        map_steer: float | None = None,
    ) -> None:
        from privnav.hashes import HashHistory, make_hash

        self.metadata = read_metadata(path)
        self.from_hash = from_hash
        driver = self.metadata.get("driver", {})
        self.map_steer = float(driver.get("map_steer", 0.0) if map_steer is None else map_steer)
        if not 0.0 <= self.map_steer <= 1.0:
            raise ValueError(f"HashPilot: map_steer must be in [0, 1]; got {self.map_steer!r}")
        self.hash = make_hash(self.metadata["hash"])
        self._history = HashHistory(int(self.metadata.get("frame_stack", 1)))
        self.frame_shape = (self.metadata["camera_height_px"], self.metadata["camera_width_px"])
        self._session, self._reads_bins = session_reading_bins(path, threads)

    def run(
        self,
        image_array: NDArray[np.uint8] | None,
        command: str | int | None = None,
        prior_steering: float | None = None,
        arrived: bool | None = None,
    ) -> tuple[float, float]:
        """One control step: ``cam/image_array`` (H, W, 3) uint8 RGB, or with ``from_hash`` the
        :class:`~privnav.deploy.parts.HashCamera`'s ``cam/hash`` (and a road-network policy's
        command) → (angle, throttle). With the navigator's ``nav/prior_steering`` the angle
        becomes ``(1 - map_steer) * angle + map_steer * prior`` (``map_steer``: the driver's,
        from the metadata, unless given); ``nav/arrived`` stops the car.

        ``None`` (the camera has no frame yet) gives (0.0, 0.0): stand still.

        Raises:
            ValueError: a frame of another size than the policy was trained on (or a hash of
                another shape), or an unknown command.
        """
        if image_array is None or arrived:
            return 0.0, 0.0
        hashed = self._hash_of(image_array)
        observation = self._history.push(hashed)[None]
        inputs: dict[str, Any] = {"observation": observation}
        if self._reads_bins:
            bins = nonzero_bins(observation)
            inputs[BINS_INPUT] = np.stack([np.zeros_like(bins), bins]).astype(np.int64)
        commands = self.metadata.get("commands")
        if commands is not None:
            index = commands.index("follow") if command is None else command
            if isinstance(index, str):
                if index not in commands:
                    raise ValueError(f"HashPilot: command must be one of {commands}; got {index!r}")
                index = commands.index(index)
            if not 0 <= int(index) < len(commands):
                raise ValueError(
                    f"HashPilot: command index must be in 0..{len(commands) - 1}; got {index!r}"
                )
            inputs["command"] = np.array([int(index)], np.int64)
        (action,) = self._session.run(["action"], inputs)
        angle = float(action[0, 0])
        if prior_steering is not None and self.map_steer > 0:
            blended = (1.0 - self.map_steer) * angle + self.map_steer * float(prior_steering)
            angle = float(np.clip(blended, -1.0, 1.0))
        return angle, float(action[0, 1])

    def _hash_of(self, image_array: NDArray[np.uint8]) -> NDArray[np.uint8]:
        from privnav.hashes import to_grey

        if self.from_hash:
            hashed = np.asarray(image_array)
            expected = self.hash.output_shape(*self.frame_shape)
            if hashed.shape != expected or hashed.dtype != np.uint8:
                raise ValueError(
                    f"HashPilot(from_hash=True): expected the camera's uint8 hash of shape "
                    f"{expected}; got {hashed.dtype} {hashed.shape}"
                )
            return hashed
        if tuple(np.shape(image_array)[:2]) != self.frame_shape:
            raise ValueError(
                f"HashPilot: the policy was trained on {self.frame_shape[0]}x{self.frame_shape[1]} "
                f"frames; got {np.shape(image_array)}"
            )
        frame = np.asarray(image_array)
        return self.hash.encode(frame if self.hash.reads_colour else to_grey(frame, "HashPilot"))

    def shutdown(self) -> None:
        """donkeycar's part interface: release the session."""
        self._session = None
