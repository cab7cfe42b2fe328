"""``privnav export``: a trained run (or a driver: several runs, mirrored, with a steering gain)
as one ONNX file whose metadata names its hash, camera size and commands."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any, cast

import numpy as np

from privnav.deploy.graph import commanded_branch, sparse_cells
from privnav.deploy.pilot import METADATA_KEY, _require


def _policy_module(model: Any) -> Any:
    """The deterministic SB3 actor as a plain torch module: uint8 (B, C, H, W) → (B, 2) actions.

    As ``predict`` makes them: a PPO ``CnnPolicy``'s mean clipped to the bounds; a
    :class:`~privnav.training.policies.SymmetricActionPolicy`'s clipped to [-1, 1] and mapped to them; a
    SAC actor's mean through tanh and mapped. A policy that reads a grid hash cell by cell
    reads only the hash's non-zero bins (:func:`~privnav.deploy.graph.sparse_cells`), and a branched command
    network runs only the commanded branch: the same actions, a fraction of the multiplies."""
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
    extractor = policy.actor.features_extractor if sac else policy.pi_features_extractor
    branches = commanded_branch(extractor) if commanded else None

    class Actor(nn.Module):
        low: torch.Tensor
        high: torch.Tensor

        def __init__(self) -> None:
            super().__init__()
            self.features = extractor
            if sac:
                self.latent = policy.actor.latent_pi
                self.action = policy.actor.mu
            else:
                self.latent = policy.mlp_extractor.policy_net
                self.action = policy.action_net
            self.sparse_cells = sparse_cells(extractor)
            self.branches = branches
            self.register_buffer("low", low)
            self.register_buffer("high", high)

        def forward(
            self, observation: torch.Tensor, command: torch.Tensor | None = None
        ) -> torch.Tensor:
            if self.sparse_cells is not None:
                entries = self.sparse_cells.entries(observation)
                return self.from_entries(entries, observation.shape[0], command)
            x = observation.float() / 255.0  # SB3 normalises image observations so
            if not commanded:
                return self.act(self.features(x))
            return self.act(self.with_command(self.features.cnn(x), command))

        def from_entries(
            self,
            entries: Any,
            batch: int,
            command: torch.Tensor | None = None,
            mirror_cells: torch.Tensor | None = None,
        ) -> torch.Tensor:
            """The action of a hash given by its non-zero entries (``sparse_cells``); with
            ``mirror_cells``, then its mirror's (``command`` holds both rows' commands)."""
            cells = self.sparse_cells(entries, batch, mirror_cells)
            return self.act(self.with_command(cells, command) if commanded else cells)

        def after_first(self, hidden: torch.Tensor, command: torch.Tensor | None) -> torch.Tensor:
            """The action from the cells' first-layer sums (``sparse_cells.first_layer``)."""
            cells = self.sparse_cells.after_first(hidden)
            return self.act(self.with_command(cells, command) if commanded else cells)

        def with_command(self, cells: torch.Tensor, command: torch.Tensor | None) -> torch.Tensor:
            if command is None:
                raise ValueError("a road-network policy needs its command as a second input")
            if self.branches is not None:
                return self.branches(cells, command.long())
            one_hot = nn.functional.one_hot(command.long(), n_commands).float()  # as SB3 feeds it
            return self.features._with_command(cells, one_hot)

        def act(self, features: torch.Tensor) -> torch.Tensor:
            mean = self.action(self.latent(features))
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
        mirror_cells: torch.Tensor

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
            # policies that read the hash's non-zero bins share them, found once a frame; the
            # mirror's are the same bins in mirrored cells, so its first layer is moved, not made
            self.sparse = all(a.sparse_cells is not None for a in actors) and not self.flip_width
            mirror_cells = np.zeros(0, np.int64)
            if self.sparse and self.mirrored:
                sparse = actors[0].sparse_cells
                mirror_cells = _mirror_cells(
                    np.asarray(channels), sparse.cell_of.numpy(), sparse.channel_of.numpy()
                )
            self.register_buffer("mirror_cells", torch.as_tensor(mirror_cells))
            # their first layers side by side: one gather and one product for the ensemble
            first = [a.sparse_cells for a in actors] if self.sparse else []
            self.register_buffer(
                "weight", torch.cat([f.weight for f in first], 1) if first else None
            )
            self.register_buffer("bias", torch.cat([f.bias for f in first]) if first else None)

        def forward(
            self, observation: torch.Tensor, command: torch.Tensor | None = None
        ) -> torch.Tensor:
            if self.sparse:
                return self._sparse(observation, command)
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
            return self._driven(actions)

        def _sparse(self, observation: torch.Tensor, command: torch.Tensor | None) -> torch.Tensor:
            batch, members = observation.shape[0], cast(list[Any], list(self.actors))
            entries = members[0].sparse_cells.entries(observation)
            if not self.mirrored:
                return self._driven([a.from_entries(entries, batch, command) for a in members])
            # each policy drives the hash and its mirror as one batch of two
            commands = None
            if command is not None:
                commands = torch.cat([command.long(), self.commands[command.long()]])
            hidden = members[0].sparse_cells.first_layer(
                entries, batch, self.mirror_cells, self.weight, self.bias
            )
            actions = []
            for actor, own in zip(members, torch.chunk(hidden, len(members), dim=2), strict=True):
                out = actor.after_first(own, commands)
                actions.append(0.5 * (out[:batch] + self.sign * out[batch:]))
            return self._driven(actions)

        def _driven(self, actions: list[torch.Tensor]) -> torch.Tensor:
            action = torch.stack(actions).mean(dim=0) * self.gain
            return torch.cat([torch.clamp(action[:, :1], -1.0, 1.0), action[:, 1:]], dim=1)

    return Driver().eval()


def _mirror_cells(channels: Any, cell_of: Any, channel_of: Any) -> Any:
    """The mirror's cell order: the mirrored hash's cell ``c`` holds the hash's cell
    ``cells[c]``, bin for bin (the mirror's channel order ``channels`` moves whole cells).

    Raises:
        ValueError: a channel order that does more than move cells.
    """
    bins = len(cell_of) // len(channels)
    flat = np.arange(len(cell_of))
    source = channels[flat // bins] * bins + flat % bins  # the mirror's bin i is the hash's
    cells = np.full(int(cell_of.max()) + 1, -1, np.int64)
    cells[cell_of] = cell_of[source]
    if not (
        np.array_equal(channel_of[source], channel_of)
        and np.array_equal(cells[cell_of], cell_of[source])
    ):
        raise ValueError(
            "the mirror's channel order moves bins within a cell; expected whole cells"
        )
    return cells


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


def export_driver(
    driver: Any,
    out: str | Path,
    settings: Any = None,
    checkpoint: str | Path | None = None,
    more: Sequence[str | Path] = (),
) -> Path:
    """A driver (:class:`privnav.driver.Driver`) as one graph: its members' actions averaged,
    driven by its own settings (or ``settings``, a
    :class:`~privnav.driver.DriverSettings`); ``more`` runs join its members."""
    settings = settings if settings is not None else driver.settings
    return export_onnx(
        driver.members[0],
        out,
        checkpoint=checkpoint,
        ensemble=[*driver.members[1:], *more],
        symmetric=settings.symmetric,
        steer_gain=settings.steer_gain,
        map_steer=settings.map_steer,
        map_side_m=settings.map_side_m,
    )
