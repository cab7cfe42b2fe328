"""What a training run is: :class:`TrainConfig` (its algorithm's section from
:mod:`privnav.training.algo_config`), loaded from YAML and overrides.

Loading a config imports neither torch nor Stable-Baselines3; the checks that need the policy
network (does NatureCNN fit the observation?) run in :func:`privnav.training.train.train`; the
observation shape of a run is :func:`privnav.training.run_env.observation_shape`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

from privnav.config import apply_overrides, from_mapping, load_yaml
from privnav.envs.config import ROOM_LOOP_ID, RoomLoopConfig
from privnav.hashes import make_hash
from privnav.training.algo_config import DaggerConfig, PPOConfig, SACConfig

VecEnvKind = Literal["subproc", "dummy"]
FeaturesName = Literal["nature", "cifar", "hist", "cells"]
AlgoName = Literal["ppo", "dagger", "sac"]
ALGOS = ("ppo", "dagger", "sac")


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """One training run. ``hash`` is stored as its canonical spec (normalised once, here)."""

    hash: str | None = "hline"
    """Hash spec of the camera, or null / "none" for raw grey frames."""
    total_steps: int = 75_000
    """Env steps to train for (thesis: 75,000)."""
    seed: int = 0
    """Seeds PPO, the envs' random starts and torch."""
    n_envs: int = 2
    """Envs stepped in parallel."""
    vec_env: VecEnvKind = "subproc"
    """"subproc" (one process per env) or "dummy" (all in this process)."""
    features: FeaturesName = "nature"
    """CNN feature extractor: "nature" (NatureCNN, inputs >= 36x36), "cifar" (the thesis's),
    "hist" (for histograms and small grids of them, any side from 4) or "cells" (a hash on a
    grid of cells: one network shared by every cell, then convolutions across the grid)."""
    torch_threads: int = 1
    """Threads for the PPO update."""
    checkpoint_every: int = 10_000
    """Env steps between checkpoints."""
    position_log_every: int = 5
    """Steps between logged positions of each env (for the positions-visited figure)."""
    env: RoomLoopConfig = dataclasses.field(default_factory=RoomLoopConfig)
    """The room and the task: preset, scene overrides, max_cte_m, reward, max_steps, ...
    (privnav's room only; ignored for another ``env_id``)."""
    env_id: str = ROOM_LOOP_ID
    """A registered Gymnasium env with an image observation (e.g. ``CarRacing-v3``); others than
    privnav's room are wrapped in ``HashObservation`` and evaluated by mean episode return."""
    env_kwargs: dict[str, Any] = dataclasses.field(default_factory=dict)
    """Keyword arguments of ``gym.make`` for another ``env_id``."""
    task: str = "loop"
    """privnav's room task: "loop" (follow the loop) or "network" (drive a taped road network,
    told a command at each junction: ``privnav/RoadNetwork-v0``, with ``rooms`` > 0
    ``privnav/RandomNetworks-v0``; the policy reads a dict observation, hash and command)."""
    command_head: str = "input"
    """``task: network``: how the command reaches the policy (:class:`~privnav.training.policies.
    CommandCNN`): "input" (concatenated to the hash's features) or "branched" (a head per
    command, Codevilla et al.'s branched form)."""
    ppo: PPOConfig = dataclasses.field(default_factory=PPOConfig)
    algo: AlgoName = "ppo"
    """Trainer: "ppo" (Stable-Baselines3 PPO on the reward), "dagger" (imitation of the
    privileged expert, :class:`DaggerConfig`) or "sac" (SB3's SAC on the reward,
    :class:`SACConfig`). PPO and DAgger train the same policy (``ppo.action``) and save a PPO
    ``model.zip``; SAC saves a SAC one."""
    dagger: DaggerConfig = dataclasses.field(default_factory=DaggerConfig)
    sac: SACConfig = dataclasses.field(default_factory=SACConfig)
    rooms: int = 0
    """Train in this many rooms of the train split (``privnav/RandomRooms-v0``, a room drawn
    per episode, built on ``env``); 0: the one room of ``env``."""
    room_distribution: dict[str, Any] = dataclasses.field(default_factory=dict)
    """Overrides of :class:`privnav.sim.rooms.RoomDistribution` for the training rooms only
    (e.g. ``{ambient: [0.3, 1.0]}`` for wider light); validation and test rooms keep the
    default distribution, so they stay the same rooms whatever a run trained on."""
    val_rooms: int = 0
    """Keep ``best_model.zip`` by validating every ``val_every`` steps on this many rooms of the
    validation split (never the test split); 0: no validation, the last model is the result."""
    val_every: int = 10_000
    """Env steps between validations."""
    val_starts: int = 2
    """Evenly spaced starts per validation room."""
    init_from: str | None = None
    """A run folder whose policy weights start this run (its ``best_model.zip`` or
    ``model.zip``): e.g. a DAgger run to fine-tune with PPO. Same observation and features."""

    def __post_init__(self) -> None:
        # one canonical spec from here on: config.yaml, run names and the env all read this
        object.__setattr__(self, "hash", make_hash(self.hash).spec)
        for key in ("total_steps", "n_envs", "checkpoint_every", "torch_threads", "val_every"):
            if getattr(self, key) < 1:
                raise ValueError(f"TrainConfig: {key} must be >= 1; got {getattr(self, key)!r}")
        for key in ("rooms", "val_rooms", "val_starts"):
            if getattr(self, key) < 0:
                raise ValueError(f"TrainConfig: {key} must be >= 0; got {getattr(self, key)!r}")
        if self.algo not in ALGOS:
            raise ValueError(f"TrainConfig: algo must be one of {ALGOS}; got {self.algo!r}")
        if (self.rooms or self.val_rooms or self.algo == "dagger") and not self.is_room_loop:
            raise ValueError(
                f"TrainConfig: rooms, val_rooms and algo='dagger' need privnav's room "
                f"(env_id={ROOM_LOOP_ID!r}); got env_id={self.env_id!r}"
            )
        if self.command_head not in ("input", "branched"):
            raise ValueError(
                f"TrainConfig: command_head must be 'input' or 'branched'; got {self.command_head!r}"
            )
        if self.task not in ("loop", "network"):
            raise ValueError(f"TrainConfig: task must be 'loop' or 'network'; got {self.task!r}")
        if self.task == "network" and (
            not self.is_room_loop or self.val_rooms or self.algo == "sac"
        ):
            raise ValueError(
                "TrainConfig: task='network' trains PPO or DAgger in privnav's room without "
                f"lap validation (val_rooms=0); got env_id={self.env_id!r}, "
                f"val_rooms={self.val_rooms!r}, algo={self.algo!r}"
            )
        for key in ("junction_starts", "merge_starts"):
            if self.task != "network" and getattr(self.env, key) > 0:
                raise ValueError(
                    f"TrainConfig: env.{key} places starts before road-network "
                    f"junctions; it needs task='network'; got task={self.task!r}"
                )
        if self.task != "network" and self.env.off_loop_share is not None:
            raise ValueError(
                "TrainConfig: env.off_loop_share chooses random routes at road-network "
                f"junctions; it needs task='network'; got task={self.task!r}"
            )
        if self.env.untaped_share > 0 and (self.task != "network" or not self.rooms):
            raise ValueError(
                "TrainConfig: env.untaped_share redraws road-network rooms untaped; it needs "
                f"task='network' and rooms > 0; got task={self.task!r}, rooms={self.rooms!r}"
            )
        if self.dagger.counterfactual and self.task != "network":
            raise ValueError(
                "TrainConfig: dagger.counterfactual labels the other branches of a junction; it "
                f"needs task='network'; got task={self.task!r}"
            )
        if self.dagger.mirror:
            if self.algo != "dagger" or not self.is_room_loop:
                raise ValueError(
                    "TrainConfig: dagger.mirror mirrors DAgger's rows in privnav's room; it needs "
                    f"algo='dagger' and env_id={ROOM_LOOP_ID!r}; got algo={self.algo!r}, "
                    f"env_id={self.env_id!r}"
                )
            if self.is_private:
                from privnav.hashes.symmetry import mirror_channels

                try:
                    mirror_channels(self.hash)
                except ValueError as error:
                    raise ValueError(f"TrainConfig: dagger.mirror: {error}") from None
        if self.features == "cells":
            from privnav.hashes.symmetry import cell_layout

            cell_layout(
                self.hash, "TrainConfig: features='cells' (one network shared by every cell)"
            )
        if self.room_distribution:
            if not self.rooms:
                raise ValueError(
                    "TrainConfig: room_distribution shapes the training rooms; it needs rooms > 0"
                )
            from privnav.sim.rooms import RoomDistribution

            from_mapping(RoomDistribution, self.room_distribution, "TrainConfig room_distribution")
        if self.algo == "sac" and self.init_from is not None:
            raise ValueError(
                "TrainConfig: init_from starts PPO from a PPO or DAgger run; SAC's actor and "
                "critics have no counterpart there (algo='sac' needs init_from=null)"
            )
        if self.ppo.value_warmup_steps and self.init_from is None:
            raise ValueError(
                "TrainConfig: ppo.value_warmup_steps warms up the value head of a policy loaded "
                "by init_from; it needs init_from"
            )
        if self.ppo.n_steps % self.n_envs:
            raise ValueError(
                f"TrainConfig: ppo.n_steps={self.ppo.n_steps} must be a multiple of n_envs={self.n_envs}"
            )

    @property
    def is_private(self) -> bool:
        """False for the raw-frame baseline."""
        return make_hash(self.hash).is_private

    @property
    def is_room_loop(self) -> bool:
        """True for privnav's own room (laps, cte, the suite); False for a third-party env."""
        return self.env_id == ROOM_LOOP_ID


def load_train_config(
    path: str | Path | None = None, overrides: Sequence[str] = (), **fields: Any
) -> TrainConfig:
    """A :class:`TrainConfig` from an optional YAML file, ``key=value`` overrides and fields.

    Args:
        path: YAML with TrainConfig fields (``ppo: {...}``, ``env: {...}``), or None.
        overrides: ``section.key=value`` strings (values parsed as YAML), applied after the file.
        fields: top-level values applied last (None values are skipped): ``hash``, ``seed``, ...

    Raises:
        ConfigError: a missing file, an unknown key (listing the valid ones), a bad value.

    >>> load_train_config(None, ["ppo.batch_size=256"], hash="hvline:regions=2").hash
    'hvline:bin=4,regions=2,segment=16'
    """
    data = load_yaml(path) if path else {}
    data = apply_overrides(data, list(overrides))
    data.update({key: value for key, value in fields.items() if value is not None})
    return from_mapping(TrainConfig, data, str(path) if path else "TrainConfig")


__all__ = ["ALGOS", "DaggerConfig", "PPOConfig", "SACConfig", "TrainConfig", "load_train_config"]
