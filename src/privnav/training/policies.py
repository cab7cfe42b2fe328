"""SB3 policies: the action parameterisations and the command network.

The action parameterisation (``PPOConfig.action``): SB3's ``CnnPolicy`` puts its Gaussian on the
env's own units and clips samples to the bounds ([-1, 1] steering, [0, 1] throttle: a mean of 0
stops the car); :class:`SymmetricActionPolicy` puts it on [-1, 1] for both and maps linearly to
the bounds, so a new policy starts at half throttle. :func:`env_actions` and
:func:`policy_targets` convert between the two spaces for any of them.

:class:`CommandCNN` reads a road network's dict observation (a hash and a command). The CNNs
on the hash are :mod:`privnav.training.extractors`' (imported here too, where runs saved
before they moved there find them).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from numpy.typing import NDArray
from stable_baselines3.common.policies import ActorCriticCnnPolicy, MultiInputActorCriticPolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

from privnav.training.extractors import (  # noqa: F401  (saved runs name them here)
    FEATURE_EXTRACTORS,
    NATURE_MIN_SIZE,
    CellGridCNN,
    ChannelsLastNatureCNN,
    CifarCNN,
    HistogramCNN,
    policy_kwargs,
)


class _SymmetricActions:
    """The symmetric action mapping of :class:`SymmetricActionPolicy`, for any SB3 policy."""

    def __init__(self, *args: Any, squash_output: bool = False, **kwargs: Any) -> None:
        del squash_output  # SB3 allows it only with gSDE; the mapping is this class's own
        super().__init__(*args, **kwargs)
        self._squash_output = True

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data: dict[str, Any] = super()._get_constructor_parameters()  # type: ignore[misc]
        data.pop("squash_output", None)
        return data

    def unscale_action(self, scaled_action: NDArray[np.float32]) -> NDArray[np.float32]:
        return super().unscale_action(np.clip(scaled_action, -1.0, 1.0))  # type: ignore[misc]


class SymmetricActionPolicy(_SymmetricActions, ActorCriticCnnPolicy):
    """SB3's ``CnnPolicy`` with its Gaussian on [-1, 1] per action, mapped linearly to the env's
    bounds: steering unchanged, throttle ``(a + 1) / 2``, so a fresh policy (mean 0) drives at
    half throttle instead of stopping half its samples (the thesis's ``CnnPolicy`` clips a
    throttle mean of 0 to a standstill).

    Samples are clipped to [-1, 1] and then mapped, in rollouts and in ``predict`` alike (SB3
    maps every action of a policy whose ``squash_output`` is set through ``unscale_action``;
    the distribution itself is the plain Gaussian, so PPO's log-probabilities are those of the
    unclipped samples, as with the thesis's policy).
    """


class SymmetricMultiInputPolicy(_SymmetricActions, MultiInputActorCriticPolicy):
    """:class:`SymmetricActionPolicy` for dict observations (a hash and a command)."""


class CommandCNN(BaseFeaturesExtractor):
    """Features of a dict observation ``{"hash": (C, L, L), "command": Discrete(4)}``: the named
    CNN on the hash, its features and the command (one-hot, as SB3 preprocesses a ``Discrete``)
    through two fully connected layers, so the command can change how the lane is read rather
    than only add a bias to the action (conditional imitation, Codevilla et al. 2018); with
    ``branched``, their branched form instead: two layers per command on the CNN's features,
    the command choosing whose output goes on.

    Args:
        observation_space: a ``Dict`` with ``hash`` (a channel-first ``Box``) and ``command``.
        cnn: the hash's feature extractor, a name of :data:`FEATURE_EXTRACTORS`.
        features_dim: width of the two layers.
        branched: one pair of layers per command (else one pair, the command an input).
        cnn_kwargs: keyword arguments of the hash's feature extractor (``cells``' layout).
    """

    def __init__(
        self,
        observation_space: spaces.Dict,
        cnn: str = "nature",
        features_dim: int = 256,
        branched: bool = False,
        cnn_kwargs: dict[str, Any] | None = None,
    ) -> None:
        super().__init__(observation_space, features_dim)
        self.cnn = FEATURE_EXTRACTORS[cnn](observation_space["hash"], **(cnn_kwargs or {}))
        n_commands = int(observation_space["command"].n)  # type: ignore[attr-defined]
        self.branched = branched

        def layers(width: int) -> nn.Sequential:
            return nn.Sequential(
                nn.Linear(width, features_dim),
                nn.ReLU(),
                nn.Linear(features_dim, features_dim),
                nn.ReLU(),
            )

        if branched:
            self.heads = nn.ModuleList(layers(self.cnn.features_dim) for _ in range(n_commands))
        else:  # (named "head" as in the runs trained before the branched form existed)
            self.head = layers(self.cnn.features_dim + n_commands)

    def forward(self, observations: dict[str, torch.Tensor]) -> torch.Tensor:
        return self._with_command(self.cnn(observations["hash"]), observations["command"])

    def forward_sparse(
        self,
        counts: NDArray[np.int64],
        flat: NDArray[Any],
        values: torch.Tensor,
        command: torch.Tensor,
    ) -> torch.Tensor:
        """:meth:`forward` with the hash given by its non-zero entries
        (:meth:`CellGridCNN.forward_sparse`) and the command one-hot."""
        if not isinstance(self.cnn, CellGridCNN):
            raise ValueError(
                f"forward_sparse: needs cnn='cells'; this one is {type(self.cnn).__name__}"
            )
        return self._with_command(self.cnn.forward_sparse(counts, flat, values), command)

    def _with_command(self, features: torch.Tensor, command: torch.Tensor) -> torch.Tensor:
        command = command.float()  # one-hot (B, n_commands)
        if not self.branched:
            out: torch.Tensor = self.head(torch.cat([features, command], dim=1))
            return out
        # Codevilla et al.'s branches: one head per command, the command picks its output
        outputs = torch.stack([head(features) for head in self.heads], dim=1)
        return (outputs * command[:, :, None]).sum(dim=1)


def env_actions(policy: Any, actions: NDArray[np.float32]) -> NDArray[np.float32]:
    """The env actions of a batch of actions in ``policy``'s own space (its Gaussian's mean or
    samples), as ``predict`` makes them: clipped to the bounds, or mapped from [-1, 1]."""
    if policy.squash_output:
        return np.asarray(policy.unscale_action(actions), np.float32)
    space = policy.action_space
    return np.clip(actions, space.low, space.high).astype(np.float32)


def policy_targets(policy: Any, actions: NDArray[np.float32]) -> NDArray[np.float32]:
    """Env actions (an expert's labels) in ``policy``'s own space: what its mean should be."""
    if policy.squash_output:
        return np.asarray(policy.scale_action(actions), np.float32)
    return np.asarray(actions, np.float32)


POLICY_CLASSES: dict[str, type[ActorCriticCnnPolicy]] = {
    "clip": ActorCriticCnnPolicy,
    "symmetric": SymmetricActionPolicy,
}
"""``PPOConfig.action`` → the SB3 policy class PPO and DAgger train."""
COMMAND_POLICY_CLASSES: dict[str, type[MultiInputActorCriticPolicy]] = {
    "clip": MultiInputActorCriticPolicy,
    "symmetric": SymmetricMultiInputPolicy,
}
"""The same for the road-network task's dict observations (``TrainConfig.task="network"``)."""
