"""How policies drive as one driver: an ensemble, each mirror-averaged, a steering gain, a
throttle scale; and the privileged expert that obeys the navigator's commands."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.sim.network import COMMANDS


@dataclass(frozen=True)
class DriveOptions:
    """How a drive to a place goes (:func:`~privnav.navigation.drive.navigate`,
    :func:`~privnav.navigation.drive.drive_to`).

    Raises:
        ValueError: a setting out of its range (the message names it).
    """

    max_steps: int = 3000
    """The drive stops after this many frames (15 a second) if nothing else stopped it."""
    odometry: bool = False
    """The navigator's motion model moves at the car's own forward speed (its wheels', not its
    pixels) instead of the mapping drive's."""
    navigator: Mapping[str, Any] = field(default_factory=dict)
    """:class:`~privnav.navigation.navigator.Navigator`'s keyword arguments (``arrive_frames``,
    ``arrive_past_m``)."""
    symmetric: bool = False
    """Each policy drives averaged with its own mirror image (:func:`mirror_averaged`)."""
    steer_gain: float = 1.0
    """The driver's steering is multiplied by it and clipped to [-1, 1] (:func:`with_steer_gain`)."""
    throttle_scale: float = 1.0
    """Its throttle is multiplied by it (:func:`with_throttle_scale`; below 1 the car drives
    slower than it was trained to)."""
    map_steer: float = 0.0
    """The steering (after the gain) becomes ``(1 - map_steer) * steering + map_steer * prior``,
    the prior being the mapping expert's steering where the navigator believes the car is
    (:meth:`~privnav.navigation.navigator.Navigator.prior_steering`; the map must hold
    steering), toward the commanded branch before a decision on maps that hold
    ``branch_steering``."""
    map_steer_follow_only: bool = False
    """Blend the map's steering in only while the command is ``follow``."""

    def __post_init__(self) -> None:
        if self.max_steps < 1:
            raise ValueError(f"max_steps must be >= 1; got {self.max_steps!r}")
        if not self.steer_gain > 0:
            raise ValueError(f"steer_gain must be > 0; got {self.steer_gain!r}")
        if not 0 < self.throttle_scale <= 1:
            raise ValueError(f"throttle_scale must be in (0, 1]; got {self.throttle_scale!r}")
        if not 0.0 <= self.map_steer <= 1.0:
            raise ValueError(f"map_steer must be in [0, 1]; got {self.map_steer!r}")


def ensemble_predict(models: Sequence[Any]) -> Any:
    """``predict(obs) -> actions``: the mean of the models' deterministic actions (one model:
    its own). ``obs`` may be a batch."""

    def predict(obs: Any) -> NDArray[np.float32]:
        actions = [m.predict(obs, deterministic=True)[0] for m in models]
        return np.mean(actions, axis=0, dtype=np.float32)

    return predict


def mirror_averaged(predict: Any, mirror: Any) -> Any:
    """A driver ``act(obs, info)`` that averages ``predict``'s action for ``obs`` with its
    action for the mirrored world, mirrored back: the hash as the camera would hash the
    left-right mirrored frame, the command's ``left`` and ``right`` swapped, and that action's
    steering negated (``mirror``: a :class:`privnav.training.dagger.Mirror`). Both go through ``predict``
    as one batch of two. A policy that is already mirror-symmetric drives as before; one that
    leans to a side leans half as much. The camera computes no mirrored hash: it is the same
    hash's channels permuted, on the car."""

    def act(obs: Any, info: dict[str, Any]) -> NDArray[np.float32]:
        batch: Any
        if isinstance(obs, Mapping):  # a command-conditioned policy's hash and command
            one = {key: np.asarray(value)[None] for key, value in obs.items()}
            flipped = mirror.obs(one)
            batch = {key: np.concatenate([one[key], flipped[key]]) for key in one}
        else:  # a lane policy's hash (or frame)
            image = np.asarray(obs)[None]
            batch = np.concatenate([image, mirror.obs(image)])
        actions = np.asarray(predict(batch), np.float32)
        return ((actions[0] + mirror.actions(actions[1:])[0]) / 2.0).astype(np.float32)

    return act


def driver_policy(
    models: Sequence[Any],
    mirror: Any = None,
    steer_gain: float = 1.0,
    throttle_scale: float = 1.0,
) -> Any:
    """``act(obs, info)``: ``models`` driven as one (:func:`ensemble_predict`), averaged with
    their mirror image when ``mirror`` is given (:func:`mirror_averaged`), the steering scaled
    by ``steer_gain`` and the throttle by ``throttle_scale``. The navigator and the lane
    driver (``privnav evaluate DRIVER --suite ...``) drive by it."""
    predict = ensemble_predict(models)
    act: Any = lambda obs, info: predict(obs)  # noqa: E731
    if mirror is not None:
        act = mirror_averaged(predict, mirror)
    if steer_gain != 1.0:
        act = with_steer_gain(act, steer_gain)
    if throttle_scale != 1.0:
        act = with_throttle_scale(act, throttle_scale)
    return act


def with_steer_gain(act: Any, gain: float) -> Any:
    """``act(obs, info)`` with its steering multiplied by ``gain`` and clipped to [-1, 1]: a
    policy that steers too little into curves in rooms it never saw (the attenuation of a
    least-squares fit to a noisy input) steers as much as the expert on average."""

    def steered(obs: dict[str, Any], info: dict[str, Any]) -> NDArray[np.float32]:
        action = np.array(act(obs, info), np.float32, copy=True)
        action[0] = np.clip(gain * action[0], -1.0, 1.0)
        return action

    return steered


def with_throttle_scale(act: Any, scale: float) -> Any:
    """``act(obs, info)`` with its throttle multiplied by ``scale``: the car drives slower (its
    speed follows the throttle), so a policy that turns late into a tight arc has run less far
    off the lane by the time it turns. The steering is the policy's own."""

    def slowed(obs: dict[str, Any], info: dict[str, Any]) -> NDArray[np.float32]:
        action = np.array(act(obs, info), np.float32, copy=True)
        action[1] = scale * action[1]
        return action

    return slowed


def command_expert(env: Any) -> Any:
    """A privileged driver that obeys the command in each observation (at a decision junction
    it takes the branch the command names): the navigator's upper bound, with a policy that
    never errs, and the test of a navigator on its own. ``act(obs, info) -> action``."""
    room = env.unwrapped
    expert = room.route_expert()

    def act(obs: Mapping[str, Any], info: Mapping[str, Any]) -> NDArray[np.float32]:
        command = COMMANDS[int(obs["command"])]
        tracker = room.tracker
        junction = room.network.junctions.get(tracker.edge)
        if tracker.committed and junction is not None and junction.is_decision:
            for successor, name in junction.commands.items():
                if name == command:
                    room.next_edge = successor
        action: NDArray[np.float32] = expert.act(info["pos"], info["yaw"])
        return action

    return act
