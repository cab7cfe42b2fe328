"""What a training run is: :class:`TrainConfig` and :class:`PPOConfig`, loaded from YAML and overrides.

Loading a config imports neither torch nor Stable-Baselines3; the checks that need the policy
network (does NatureCNN fit the observation?) run in :func:`privnav.train.train`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

from privnav.config import apply_overrides, from_mapping, load_yaml
from privnav.envs import ROOM_LOOP_ID, RoomLoopConfig
from privnav.hashes import make_hash

VecEnvKind = Literal["subproc", "dummy"]
FeaturesName = Literal["nature", "cifar"]


@dataclasses.dataclass(frozen=True)
class PPOConfig:
    """PPO hyperparameters, named as in Stable-Baselines3; defaults are SB3's (as the thesis)."""

    n_steps: int = 2048
    """Env steps per policy update, summed over all envs (thesis: 2048)."""
    batch_size: int = 64
    """Minibatch size."""
    n_epochs: int = 10
    """Passes over each rollout."""
    learning_rate: float = 3e-4
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5

    def __post_init__(self) -> None:
        for key in ("n_steps", "batch_size", "n_epochs"):
            if getattr(self, key) < 1:
                raise ValueError(f"PPOConfig: {key} must be >= 1; got {getattr(self, key)!r}")
        if not self.learning_rate > 0:
            raise ValueError(f"PPOConfig: learning_rate must be > 0; got {self.learning_rate!r}")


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
    """CNN feature extractor: "nature" (NatureCNN, inputs >= 36x36) or "cifar" (the thesis's)."""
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
    ppo: PPOConfig = dataclasses.field(default_factory=PPOConfig)

    def __post_init__(self) -> None:
        # one canonical spec from here on: config.yaml, run names and the env all read this
        object.__setattr__(self, "hash", make_hash(self.hash).spec)
        for key in ("total_steps", "n_envs", "checkpoint_every", "torch_threads"):
            if getattr(self, key) < 1:
                raise ValueError(f"TrainConfig: {key} must be >= 1; got {getattr(self, key)!r}")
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

    @property
    def observation_shape(self) -> tuple[int, int, int]:
        """``(C, H, W)`` of the policy's input: the hash of the configured camera's frames."""
        if not self.is_room_loop:
            from privnav.train import make_env

            env = make_env(self)
            shape = env.observation_space.shape
            env.close()
            return (int(shape[0]), int(shape[1]), int(shape[2]))  # type: ignore[index]
        camera = self.env.scene_config().camera
        return make_hash(self.hash).output_shape(camera.height_px, camera.width_px)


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


__all__ = ["PPOConfig", "TrainConfig", "load_train_config"]
