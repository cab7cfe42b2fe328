"""The algorithms' settings of a run: :class:`PPOConfig`, :class:`DaggerConfig` and
:class:`SACConfig`, the sections ``ppo:``, ``dagger:`` and ``sac:`` of a
:class:`~privnav.training.train_config.TrainConfig`. Plain dataclasses: no torch, no MuJoCo.
"""

from __future__ import annotations

import dataclasses
from typing import Literal

ActionName = Literal["clip", "symmetric"]
ScheduleName = Literal["constant", "linear"]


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
    target_kl: float | None = None
    """Stop an update's epochs early once the approximate KL to the rollout policy passes
    1.5x this (SB3's); None: never (the thesis)."""
    log_std_init: float = 0.0
    """Initial log std of the Gaussian policy (SB3's default 0: std 1 on actions of range 1-2)."""
    action: ActionName = "clip"
    """Where the Gaussian lives: "clip" (the thesis, SB3's ``CnnPolicy``: on the env's units,
    samples clipped to steering [-1, 1] and throttle [0, 1], so a mean of 0 stands still) or
    "symmetric" (:class:`~privnav.training.policies.SymmetricActionPolicy`: on [-1, 1] for both, throttle
    ``(a + 1) / 2``: a new policy starts at half throttle). DAgger trains the same policy."""
    use_sde: bool = False
    """Generalised state-dependent exploration (gSDE, Raffin et al. 2021): noise from the
    policy's features, its scale learned (SB3's ``use_sde``)."""
    sde_sample_freq: int = -1
    """With ``use_sde``: steps between new noise matrices (-1: once per rollout)."""
    schedule: ScheduleName = "constant"
    """Learning rate and clip range over the run: "constant" (the thesis) or "linear" (both fall
    linearly to 0 at ``total_steps``)."""
    normalize_reward: bool = False
    """Scale rewards by a running estimate of the discounted return's std (SB3's
    ``VecNormalize(norm_obs=False)``; image observations are already scaled to [0, 1]). The
    statistics restart on resume."""
    share_features: bool = True
    """One CNN for the policy and the value head (SB3's ``share_features_extractor``, the
    thesis); False: the value head has a CNN of its own, so the value loss (which grows with the
    returns) no longer moves the features the policy steers from. Twice the convolutions."""
    value_warmup_steps: int = 0
    """With ``init_from``: env steps driven by the loaded policy, whose returns fit the value head
    alone (the policy frozen) before PPO updates anything; counted in ``total_steps``. A DAgger
    policy otherwise starts PPO with an untrained value function. 0: no warm-up."""

    def __post_init__(self) -> None:
        if self.action not in ("clip", "symmetric"):
            raise ValueError(
                f"PPOConfig: action must be 'clip' or 'symmetric'; got {self.action!r}"
            )
        if self.schedule not in ("constant", "linear"):
            raise ValueError(
                f"PPOConfig: schedule must be 'constant' or 'linear'; got {self.schedule!r}"
            )
        if self.value_warmup_steps < 0:
            raise ValueError(
                f"PPOConfig: value_warmup_steps must be >= 0; got {self.value_warmup_steps!r}"
            )
        if self.target_kl is not None and not self.target_kl > 0:
            raise ValueError(f"PPOConfig: target_kl must be > 0 or null; got {self.target_kl!r}")
        for key in ("n_steps", "batch_size", "n_epochs"):
            if getattr(self, key) < 1:
                raise ValueError(f"PPOConfig: {key} must be >= 1; got {getattr(self, key)!r}")
        if not self.learning_rate > 0:
            raise ValueError(f"PPOConfig: learning_rate must be > 0; got {self.learning_rate!r}")


@dataclasses.dataclass(frozen=True)
class DaggerConfig:
    """DAgger (Ross et al. 2011): the student drives, the privileged expert labels every state.

    Round ``i`` collects ``steps_per_round`` env steps with the mixture policy (each step the
    expert's action with probability ``beta ** i``, else the student's deterministic one: round 0
    is the expert alone), labels every visited state with the expert's action, adds them to the
    dataset and takes ``epochs * steps_per_round / batch_size`` minibatch steps (drawn from the
    whole dataset) of mean-squared error between the policy's action mean and the label.
    """

    steps_per_round: int = 2048
    """Env steps collected per round, summed over envs."""
    beta: float = 0.5
    """Expert share decays as ``beta ** round`` (0: the student drives from round 1 on)."""
    epochs: float = 4.0
    """Gradient passes per round, in units of one round's data."""
    batch_size: int = 256
    learning_rate: float = 1e-3
    log_std: float = -1.0
    """Log std of the saved policy's Gaussian (DAgger fits the mean only): the exploration a PPO
    fine-tuning run (``init_from``) starts with."""
    expert_lookahead_m: float = 0.35
    expert_throttle: float = 0.6
    command_weight: float = 1.0
    """Road networks (``task: network``): how much more often a minibatch draws a state whose
    command is not ``follow`` (the few states near a junction that decide the branch); 1:
    uniformly, as on the loop."""
    steer_weight: float = 0.0
    """A minibatch draws a state with odds ``1 + steer_weight * |steering label|`` (times
    ``command_weight`` where that applies): ``steer_weight=3`` draws full-lock states four times
    as often as straight ones, so that the tightest arcs, where the expert holds full lock and a
    policy regressed to the mean steers short, weigh more. 0: uniformly."""
    counterfactual: bool = False
    """Road networks: at a decision junction, while its command is announced and until the
    branch taken is known, also learn the same observation under every other command, labelled
    with what the expert does for that command (the env's route expert: ground truth only), so
    that only the command tells the branches apart."""
    mirror: bool = False
    """Also learn every row mirrored left to right (the flip that image-based driving data is
    augmented with, done on the hash): the hash's cells swapped column for column
    (:func:`~privnav.hashes.symmetry.mirror_channels`; raw frames flipped), the steering
    negated, ``left`` and ``right`` swapped. The same gradient steps a round as without it
    (half their rows mirrored); the dataset doubles."""
    probe_steps: int = 512
    """Memorisation, measured: this many expert-driven, expert-labelled steps in training rooms
    and as many in validation rooms (collected once, never trained on); every round logs the
    policy's error on both (``dagger.csv``: ``train_rooms_loss``, ``val_rooms_loss``). 0: off."""
    probe_rooms: int = 4
    """Rooms each probe set drives (the first of the run's training rooms, and of the
    validation split)."""

    def __post_init__(self) -> None:
        for key in ("steps_per_round", "batch_size"):
            if getattr(self, key) < 1:
                raise ValueError(f"DaggerConfig: {key} must be >= 1; got {getattr(self, key)!r}")
        if not 0.0 <= self.beta <= 1.0:
            raise ValueError(f"DaggerConfig: beta must be in [0, 1]; got {self.beta!r}")
        if not self.epochs > 0 or not self.learning_rate > 0:
            raise ValueError(
                f"DaggerConfig: epochs and learning_rate must be > 0; got epochs={self.epochs!r}, "
                f"learning_rate={self.learning_rate!r}"
            )
        if self.probe_steps < 0 or self.probe_rooms < 1:
            raise ValueError(
                f"DaggerConfig: probe_steps must be >= 0 and probe_rooms >= 1; got "
                f"probe_steps={self.probe_steps!r}, probe_rooms={self.probe_rooms!r}"
            )
        if not self.command_weight > 0:
            raise ValueError(
                f"DaggerConfig: command_weight must be > 0; got {self.command_weight!r}"
            )
        if not self.steer_weight >= 0:
            raise ValueError(f"DaggerConfig: steer_weight must be >= 0; got {self.steer_weight!r}")
        if not 0.0 <= self.expert_throttle <= 1.0:
            raise ValueError(
                f"DaggerConfig: expert_throttle must be in [0, 1]; got {self.expert_throttle!r}"
            )


@dataclasses.dataclass(frozen=True)
class SACConfig:
    """Soft actor-critic (Haarnoja et al. 2018), SB3's ``SAC`` with a ``CnnPolicy``; defaults
    after the rl-baselines3-zoo's donkey-car settings (tau 0.02, automatic entropy), with fewer
    gradient steps per env step than its 1:1 so that a CNN's update fits two cores.

    The actor's tanh squashes both actions into [-1, 1] and SB3 maps them to the env's bounds
    (throttle ``(a + 1) / 2``). The replay buffer holds what the policy sees, uint8 hashes (or the
    raw baseline's resized frames), twice per transition: ``2 * buffer_size * C*H*W`` bytes
    (a 64x64 hash, 100,000 transitions: 0.82 GB).
    """

    learning_rate: float = 3e-4
    buffer_size: int = 100_000
    """Transitions kept (uint8 observations)."""
    learning_starts: int = 1_000
    """Env steps of uniform random actions before the first update."""
    batch_size: int = 64
    """Minibatch of each gradient step (SB3's 256 trains at ~10-30 env steps/s here: NatureCNN
    on four 256-batches per step; 64 at ~60 under load, ~2x that idle)."""
    tau: float = 0.02
    """Target networks' soft update rate."""
    gamma: float = 0.99
    train_freq: int = 4
    """Env steps between updates."""
    gradient_steps: int = 1
    """Gradient steps per update."""
    ent_coef: str | float = "auto"
    """Entropy coefficient, or "auto" (learned towards the target entropy -dim(A))."""
    share_features: bool = True
    """One CNN for actor and critics, trained by the critics' loss (SB3's
    ``share_features_extractor``): half the convolutions of separate ones."""

    def __post_init__(self) -> None:
        for key in ("buffer_size", "batch_size", "train_freq", "gradient_steps"):
            if getattr(self, key) < 1:
                raise ValueError(f"SACConfig: {key} must be >= 1; got {getattr(self, key)!r}")
        if self.learning_starts < 0:
            raise ValueError(
                f"SACConfig: learning_starts must be >= 0; got {self.learning_starts!r}"
            )
        if not self.learning_rate > 0 or not 0 < self.tau <= 1:
            raise ValueError(
                f"SACConfig: learning_rate must be > 0 and tau in (0, 1]; got "
                f"learning_rate={self.learning_rate!r}, tau={self.tau!r}"
            )
        ent = self.ent_coef
        if not (
            ent == "auto"
            or (isinstance(ent, str) and ent.startswith("auto_"))
            or (isinstance(ent, (int, float)) and ent > 0)
        ):
            raise ValueError(f"SACConfig: ent_coef must be 'auto' or a number > 0; got {ent!r}")


__all__ = ["ActionName", "DaggerConfig", "PPOConfig", "SACConfig", "ScheduleName"]
