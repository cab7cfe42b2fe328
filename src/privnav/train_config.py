"""What a training run is: :class:`TrainConfig` and :class:`PPOConfig`, loaded from YAML and overrides.

Loading a config imports neither torch nor Stable-Baselines3; the checks that need the policy
network (does NatureCNN fit the observation?) run in :func:`privnav.train.train`; the
observation shape of a run is :func:`privnav.run_env.observation_shape`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

from privnav.config import apply_overrides, from_mapping, load_yaml
from privnav.envs.config import ROOM_LOOP_ID, RoomLoopConfig
from privnav.hashes import make_hash

VecEnvKind = Literal["subproc", "dummy"]
FeaturesName = Literal["nature", "cifar", "hist", "cells"]
AlgoName = Literal["ppo", "dagger", "sac"]
ALGOS = ("ppo", "dagger", "sac")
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
    "symmetric" (:class:`~privnav.policies.SymmetricActionPolicy`: on [-1, 1] for both, throttle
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
    """``task: network``: how the command reaches the policy (:class:`~privnav.policies.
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
