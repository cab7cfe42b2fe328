"""ONNX export of a run's policy, and :class:`HashPilot`, the donkeycar part that drives with it."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

DEPLOY_HINT = 'pip install "privnav[deploy]"'
METADATA_KEY = "privnav"
"""The ONNX metadata_props key holding the JSON that describes the policy's sensor."""


def _require(module: str) -> Any:
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImportError(f"privnav.deploy needs {module}: {DEPLOY_HINT}") from None


def _policy_module(model: Any) -> Any:
    """The deterministic SB3 actor as a plain torch module: uint8 (B, C, H, W) → (B, 2) actions.

    As ``predict`` makes them: a PPO ``CnnPolicy``'s mean clipped to the bounds; a
    :class:`~privnav.training.policies.SymmetricActionPolicy`'s clipped to [-1, 1] and mapped to them; a
    SAC actor's mean through tanh and mapped."""
    import torch
    from gymnasium import spaces
    from torch import nn

    policy = model.policy
    commanded = isinstance(model.observation_space, spaces.Dict)
    n_commands = int(model.observation_space["command"].n) if commanded else 0
    low = torch.as_tensor(model.action_space.low, dtype=torch.float32)
    high = torch.as_tensor(model.action_space.high, dtype=torch.float32)
    sac = hasattr(policy, "actor")
    mapped = sac or policy.squash_output

    class Actor(nn.Module):
        low: torch.Tensor
        high: torch.Tensor

        def __init__(self) -> None:
            super().__init__()
            if sac:
                self.features = policy.actor.features_extractor
                self.latent = policy.actor.latent_pi
                self.action = policy.actor.mu
            else:
                self.features = policy.pi_features_extractor
                self.latent = policy.mlp_extractor.policy_net
                self.action = policy.action_net
            self.register_buffer("low", low)
            self.register_buffer("high", high)

        def forward(
            self, observation: torch.Tensor, command: torch.Tensor | None = None
        ) -> torch.Tensor:
            x: Any = observation.float() / 255.0  # SB3 normalises image observations so
            if commanded:  # a road-network policy: the command one-hot, as SB3 feeds it
                if command is None:
                    raise ValueError("a road-network policy needs its command as a second input")
                x = {
                    "hash": x,
                    "command": nn.functional.one_hot(command.long(), n_commands).float(),
                }
            mean = self.action(self.latent(self.features(x)))
            if sac:
                mean = torch.tanh(mean)
            if mapped:
                unit = torch.clamp(mean, -1.0, 1.0)
                return self.low + 0.5 * (unit + 1.0) * (self.high - self.low)
            return torch.maximum(torch.minimum(mean, self.high), self.low)  # predict() clips

    return Actor().eval()


def _driver_module(actors: list[Any], mirror: Any | None, steer_gain: float = 1.0) -> Any:
    """One torch module that drives as :func:`privnav.navigation.navigate` does: the mean of
    the ``actors``' actions, each (with a :class:`privnav.training.dagger.Mirror`) averaged with its
    action for the mirrored observation and command, the steering negated back, then
    multiplied by ``steer_gain`` and clipped to [-1, 1]."""
    import torch
    from torch import nn

    class Driver(nn.Module):
        channels: torch.Tensor
        commands: torch.Tensor
        sign: torch.Tensor
        gain: torch.Tensor

        def __init__(self) -> None:
            super().__init__()
            self.actors = nn.ModuleList(actors)
            self.mirrored = mirror is not None
            self.flip_width = mirror is not None and mirror.channels is None  # raw frames
            channels = mirror.channels if mirror is not None and mirror.channels is not None else []
            commands = mirror.commands if mirror is not None else []
            self.register_buffer("channels", torch.as_tensor(np.asarray(channels, np.int64)))
            self.register_buffer("commands", torch.as_tensor(np.asarray(commands, np.int64)))
            self.register_buffer("sign", torch.tensor([-1.0, 1.0]))
            self.register_buffer("gain", torch.tensor([steer_gain, 1.0]))

        def forward(
            self, observation: torch.Tensor, command: torch.Tensor | None = None
        ) -> torch.Tensor:
            actions = [actor(observation, command) for actor in self.actors]
            if self.mirrored:
                if self.flip_width:
                    flipped = torch.flip(observation, dims=[-1])
                else:
                    flipped = torch.index_select(observation, 1, self.channels)
                swapped = None if command is None else self.commands[command.long()]
                actions = [
                    0.5 * (a + self.sign * actor(flipped, swapped))
                    for a, actor in zip(actions, self.actors, strict=True)
                ]
            action = torch.stack(actions).mean(dim=0) * self.gain
            return torch.cat([torch.clamp(action[:, :1], -1.0, 1.0), action[:, 1:]], dim=1)

    return Driver().eval()


def _check_ensemble(run_dir: str | Path, config: Any, ensemble: Sequence[str | Path]) -> None:
    """Every run of ``ensemble`` sees what ``run_dir``'s policy sees."""
    from privnav.training.run_env import observation_shape
    from privnav.training.runs import load_run_config

    def sees(c: Any) -> tuple[Any, ...]:  # what a policy must share to join the ensemble
        return c.hash, c.task, observation_shape(c), c.env.announce_m

    for other in ensemble:
        if (theirs := sees(load_run_config(other))) != sees(config):
            raise ValueError(
                f"ensemble: {other} must see what {run_dir} sees (hash, task, observation, "
                f"announce_m {sees(config)}); it has {theirs}"
            )


def _metadata(
    config: Any,
    run_dir: str | Path,
    ensemble: Sequence[str | Path],
    symmetric: bool,
    steer_gain: float,
    map_steer: float,
    map_side_m: float,
) -> dict[str, Any]:
    """The graph's metadata: its sensor, its actions, its commands and how it drives."""
    import privnav
    from privnav.sim.network import COMMANDS
    from privnav.training.run_env import observation_shape

    camera = config.env.scene_config().camera
    return {
        "hash": config.hash,
        "camera_height_px": camera.height_px,
        "camera_width_px": camera.width_px,
        "observation_shape": list(observation_shape(config)),
        "frame_stack": config.env.frame_stack if config.is_room_loop else 1,
        "action": ["steering (-1 left .. +1 right)", "throttle (0 .. 1)"],
        "control_hz": camera.fps,
        # a road-network policy: its command indices, and how far before a junction the
        # navigator must give the command (the distance it was trained with)
        **(
            {"commands": list(COMMANDS), "announce_m": config.env.announce_m}
            if config.task == "network"
            else {}
        ),
        "privnav_version": privnav.__version__,
        "run": Path(run_dir).name,
        # how the graph drives: its policies' actions averaged, each with its mirror's or not
        "driver": {
            "runs": [Path(r).name for r in (run_dir, *ensemble)],
            "symmetric": bool(symmetric),
            "steer_gain": float(steer_gain),
            "map_steer": float(map_steer),
            "map_side_m": float(map_side_m),
        },
    }


def export_onnx(
    run_dir: str | Path,
    out: str | Path,
    checkpoint: str | Path | None = None,
    ensemble: list[str | Path] | tuple[str | Path, ...] = (),
    symmetric: bool = False,
    steer_gain: float = 1.0,
    map_steer: float = 0.0,
    map_side_m: float = 0.0,
) -> Path:
    """Write a run's deterministic policy as ONNX, its sensor described in the metadata.

    Args:
        run_dir: a trained run folder (``config.yaml``, ``model.zip``).
        out: the ``.onnx`` file to write (never overwritten).
        checkpoint: a checkpoint zip of the run instead of ``model.zip``.
        ensemble: more runs of the same hash and task whose policies drive with ``run_dir``'s,
            their actions averaged inside the graph (``privnav navigate --ensemble``).
        symmetric: each policy averaged with its own mirror image inside the graph (the
            hash's channels mirrored, ``left`` and ``right`` swapped, the steering negated
            back; ``privnav navigate --symmetric``). The car still computes one hash a frame.
        steer_gain: the steering multiplied by it and clipped to [-1, 1] inside the graph
            (``privnav navigate --steer-gain``).
        map_steer: the weight of the map's steering that the car's navigator blends with the
            graph's (recorded in the metadata; the blend needs the navigator's belief).
        map_side_m: the side passes of the maps the driver drives on (recorded).

    Returns:
        The written path. The model takes ``observation`` uint8 ``(1, C, H, W)`` (the hash's
        ``encode`` of a frame of the camera size in the metadata) and, for a road-network run
        (``task: network``), ``command`` int64 ``(1,)`` (an index into the metadata's
        ``commands``), and returns ``action`` float32 ``(1, 2)``: steering in [-1, 1], throttle
        in [0, 1].

    Raises:
        FileExistsError: ``out`` exists.
        ImportError: onnx is not installed (the message gives the install command).
    """
    import torch

    from privnav.training.run_env import observation_shape
    from privnav.training.runs import load_model, load_run_config

    onnx = _require("onnx")
    out = Path(out)
    if out.exists():
        raise FileExistsError(f"{out} exists; choose another -o")
    config = load_run_config(run_dir)
    if not steer_gain > 0:
        raise ValueError(f"steer_gain must be > 0; got {steer_gain!r}")
    if ensemble and checkpoint:
        raise ValueError("checkpoint: one run's checkpoint cannot be exported with an ensemble")

    _check_ensemble(run_dir, config, ensemble)
    model = load_model(run_dir, Path(checkpoint) if checkpoint else None)
    actor = _policy_module(model)
    if ensemble or symmetric or steer_gain != 1.0:
        from privnav.training.dagger_data import Mirror

        members = [actor, *(_policy_module(load_model(other)) for other in ensemble)]
        actor = _driver_module(members, Mirror(config) if symmetric else None, steer_gain)
    example: tuple[Any, ...] = (torch.zeros((1, *observation_shape(config)), dtype=torch.uint8),)
    names = ["observation"]
    if config.task == "network":
        example, names = (*example, torch.zeros((1,), dtype=torch.int64)), [*names, "command"]
    out.parent.mkdir(parents=True, exist_ok=True)
    torch.onnx.export(
        actor, example, str(out), input_names=names, output_names=["action"], dynamo=False
    )
    metadata = _metadata(config, run_dir, ensemble, symmetric, steer_gain, map_steer, map_side_m)
    proto = onnx.load(str(out))
    entry = proto.metadata_props.add()
    entry.key, entry.value = METADATA_KEY, json.dumps(metadata)
    onnx.save(proto, str(out))
    return out


def read_metadata(path: str | Path) -> dict[str, Any]:
    """The privnav metadata of an exported policy (hash spec, camera size, version)."""
    onnx = _require("onnx")
    proto = onnx.load(str(path), load_external_data=False)
    for entry in proto.metadata_props:
        if entry.key == METADATA_KEY:
            result: dict[str, Any] = json.loads(entry.value)
            return result
    raise ValueError(f"{path} is not a privnav policy (no '{METADATA_KEY}' metadata)")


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

        ort = _require("onnxruntime")
        self.metadata = read_metadata(path)
        self.from_hash = from_hash
        driver = self.metadata.get("driver", {})
        self.map_steer = float(driver.get("map_steer", 0.0) if map_steer is None else map_steer)
        if not 0.0 <= self.map_steer <= 1.0:
            raise ValueError(f"HashPilot: map_steer must be in [0, 1]; got {self.map_steer!r}")
        self.hash = make_hash(self.metadata["hash"])
        self._history = HashHistory(int(self.metadata.get("frame_stack", 1)))
        self.frame_shape = (self.metadata["camera_height_px"], self.metadata["camera_width_px"])
        options = ort.SessionOptions()
        options.intra_op_num_threads = threads
        options.inter_op_num_threads = 1
        self._session = ort.InferenceSession(str(path), options, providers=["CPUExecutionProvider"])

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
        inputs: dict[str, Any] = {"observation": self._history.push(hashed)[None]}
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
