"""The model a run trains: its SB3 algorithm and policy, sized to the run's observation, and
what a run can start from (another run's weights, a value head fitted first).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np

from privnav.training.run_env import observation_shape
from privnav.training.runs import holds_run, load_model, load_run_config
from privnav.training.train_config import PPOConfig, TrainConfig

logger = logging.getLogger(__name__)


def channels_first(venv: Any) -> Any:
    """``venv`` marked as channel-first for Stable-Baselines3, which it always is here.

    SB3 guesses an image's channel axis from its smallest dimension and transposes the
    observation when that is not the first (``VecTransposeImage``, with the warning "Treating
    image space as channels-last"): a hash with more channels than its histogram side, such as
    ``hvline:regions=4,bin=64`` (8, 4, 4) or a 24-channel 16x16 grid hash, would reach the
    network scrambled. privnav's observations are channel-first by contract, so the venv is
    wrapped in SB3's own no-op ``VecTransposeImage(skip=True)``, which SB3 then leaves alone.
    """
    from gymnasium import spaces
    from stable_baselines3.common.preprocessing import is_image_space
    from stable_baselines3.common.vec_env import VecTransposeImage

    space = venv.observation_space
    if isinstance(space, spaces.Dict):  # the road network's hash and command
        space = space["hash"]
    if not is_image_space(space, check_channels=False):
        return venv
    return VecTransposeImage(venv, skip=True)


def policy_kwargs_for(config: TrainConfig) -> dict[str, Any]:
    """SB3 ``policy_kwargs`` for the run's feature extractor, checked against its observation.

    Raises:
        ValueError: NatureCNN on an observation under 36×36 (the message names ``cifar``).
    """
    from gymnasium import spaces

    from privnav.training.extractors import policy_kwargs

    space = spaces.Box(0, 255, observation_shape(config), dtype=np.uint8)
    try:
        kwargs = policy_kwargs(config.features, space, _cell_layout(config))
    except ValueError as error:
        raise ValueError(f"TrainConfig: {error}") from None
    if config.task == "network":
        from privnav.training.policies import CommandCNN

        return {  # CommandCNN ends in two layers of its own: no tanh MLP after it (SB3's
            # default for dict observations, which saturates on its ReLU features)
            "features_extractor_class": CommandCNN,
            "features_extractor_kwargs": {
                "cnn": config.features,
                "branched": config.command_head == "branched",
                "cnn_kwargs": kwargs.get("features_extractor_kwargs", {}),
            },
            "net_arch": [],
        }
    return kwargs


def _cell_layout(config: TrainConfig) -> tuple[int, int, int, int] | None:
    """The hash's ``(planes, rows, cols, kinds)`` for ``features="cells"`` (stacked frames as
    more planes); None for other features."""
    if config.features != "cells":
        return None
    from privnav.hashes.symmetry import cell_layout

    planes, rows, cols, kinds = cell_layout(config.hash)
    return planes * config.env.frame_stack, rows, cols, kinds


def _ppo_schedules(ppo: PPOConfig) -> dict[str, Any]:
    if ppo.schedule == "constant":
        return {"learning_rate": ppo.learning_rate, "clip_range": ppo.clip_range}
    from stable_baselines3.common.utils import LinearSchedule

    return {
        "learning_rate": LinearSchedule(ppo.learning_rate, 0.0, 1.0),
        "clip_range": LinearSchedule(ppo.clip_range, 0.0, 1.0),
    }


def new_model(config: TrainConfig, venv: Any, run_dir: Path) -> Any:
    """A fresh SB3 model of the run's algorithm (DAgger keeps its policy in a PPO model)."""
    if config.algo == "sac":
        from stable_baselines3 import SAC

        sac = config.sac
        return SAC(
            "CnnPolicy",
            venv,
            learning_rate=sac.learning_rate,
            buffer_size=sac.buffer_size,
            learning_starts=sac.learning_starts,
            batch_size=sac.batch_size,
            tau=sac.tau,
            gamma=sac.gamma,
            train_freq=sac.train_freq,
            gradient_steps=sac.gradient_steps,
            ent_coef=sac.ent_coef,
            policy_kwargs={
                **policy_kwargs_for(config),
                "share_features_extractor": sac.share_features,
            },
            tensorboard_log=str(run_dir / "tb"),
            seed=config.seed,
            device="cpu",
            verbose=0,
        )
    from stable_baselines3 import PPO

    from privnav.training.policies import COMMAND_POLICY_CLASSES, POLICY_CLASSES

    ppo: PPOConfig = config.ppo
    classes = COMMAND_POLICY_CLASSES if config.task == "network" else POLICY_CLASSES
    return PPO(
        classes[ppo.action],
        venv,
        n_steps=ppo.n_steps // config.n_envs,
        batch_size=ppo.batch_size,
        n_epochs=ppo.n_epochs,
        gamma=ppo.gamma,
        gae_lambda=ppo.gae_lambda,
        ent_coef=ppo.ent_coef,
        vf_coef=ppo.vf_coef,
        max_grad_norm=ppo.max_grad_norm,
        target_kl=ppo.target_kl,
        use_sde=ppo.use_sde,
        sde_sample_freq=ppo.sde_sample_freq,
        policy_kwargs={
            **policy_kwargs_for(config),
            "log_std_init": ppo.log_std_init,
            "share_features_extractor": ppo.share_features,
        },
        tensorboard_log=str(run_dir / "tb"),
        seed=config.seed,
        device="cpu",
        verbose=0,
        **_ppo_schedules(ppo),
    )


def warm_up_value(model: Any, steps: int, callbacks: list[Any]) -> dict[str, float]:
    """Fit the value head of ``model`` (a PPO model holding a loaded policy) to the returns of
    ``steps`` env steps that policy drives, leaving every policy weight as it is.

    The rollouts are PPO's own (``collect_rollouts``: sampled actions, GAE returns, bootstrapped
    from the value estimates, refitted for ``n_epochs`` per rollout), and they count as the run's
    env steps; only ``value_net`` is optimised, on features the policy shares. Returns the value
    loss before and after (the mean squared error over the last rollout).
    """
    import torch
    from torch.nn import functional

    policy = model.policy
    head = policy.value_net.parameters()
    optimizer = torch.optim.Adam(head, lr=model.lr_schedule(1.0))
    total, callback = model._setup_learn(steps, callbacks, False, "warmup", False)
    callback.on_training_start(locals(), globals())
    first: float | None = None
    while model.num_timesteps < total:
        model.collect_rollouts(model.env, callback, model.rollout_buffer, model.n_steps)
        losses: list[float] = []  # this rollout's
        for _ in range(model.n_epochs):
            for batch in model.rollout_buffer.get(model.batch_size):
                with torch.no_grad():
                    features = policy.extract_features(batch.observations)
                    if isinstance(features, tuple):  # separate actor and critic extractors
                        features = features[1]
                    latent = policy.mlp_extractor.forward_critic(features)
                values = policy.value_net(latent).flatten()
                loss = functional.mse_loss(values, batch.returns)
                optimizer.zero_grad()
                loss.backward()
                optimizer.step()
                losses.append(loss.item())
        first = losses[0] if first is None else first
    result = {"value_loss_first": float(first or 0.0), "value_loss_last": float(np.mean(losses))}
    logger.info("value warm-up over %d steps: loss %.3f -> %.3f", steps, *result.values())
    return result


def check_init_from(config: TrainConfig) -> Path:
    """The run folder ``config.init_from``, checked against this run before anything is made.

    Raises:
        FileNotFoundError: ``init_from`` is not a run folder.
        ValueError: its observation, feature extractor, action parameterisation or feature
            sharing differs from this run's.
    """
    source = Path(str(config.init_from))
    if not holds_run(source):
        raise FileNotFoundError(
            f"TrainConfig: init_from={str(source)!r} is not a run folder (no config.yaml)"
        )
    other = load_run_config(source)
    if (observation_shape(other), other.features) != (observation_shape(config), config.features):
        raise ValueError(
            f"TrainConfig: init_from={str(source)!r} has observation {observation_shape(other)} "
            f"and features {other.features!r}; this run has {observation_shape(config)} and "
            f"{config.features!r}"
        )
    if other.ppo.action != config.ppo.action:
        raise ValueError(
            f"TrainConfig: init_from={str(source)!r} has ppo.action={other.ppo.action!r}; this "
            f"run has {config.ppo.action!r} (the same weights would mean other actions)"
        )
    if other.ppo.share_features != config.ppo.share_features:
        raise ValueError(
            f"TrainConfig: init_from={str(source)!r} has ppo.share_features="
            f"{other.ppo.share_features!r}; this run has {config.ppo.share_features!r} (its "
            "weights hold a different set of feature extractors)"
        )
    return source


def load_init_weights(model: Any, config: TrainConfig) -> None:
    """Copy the policy weights of run ``config.init_from`` into ``model`` (a new run's).

    Raises:
        FileNotFoundError: ``init_from`` is not a run folder or holds no model.
        ValueError: its observation or feature extractor differs from this run's.
    """
    source = check_init_from(config)
    model.policy.load_state_dict(load_model(source).policy.state_dict())
    logger.info("policy weights from %s", source)


__all__ = [
    "channels_first",
    "check_init_from",
    "load_init_weights",
    "new_model",
    "policy_kwargs_for",
    "warm_up_value",
]
