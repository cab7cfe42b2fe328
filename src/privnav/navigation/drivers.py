"""How policies drive as one driver: an ensemble, each mirror-averaged, a steering gain, a
throttle scale; and the privileged expert that obeys the navigator's commands."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.sim.network import COMMANDS


def ensemble_predict(models: Sequence[Any]) -> Any:
    """``predict(obs) -> actions``: the mean of the models' deterministic actions (one model:
    its own). ``obs`` may be a batch."""

    def predict(obs: dict[str, Any]) -> NDArray[np.float32]:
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

    def act(obs: dict[str, Any], info: dict[str, Any]) -> NDArray[np.float32]:
        one = {key: np.asarray(value)[None] for key, value in obs.items()}
        flipped = mirror.obs(one)
        batch = {key: np.concatenate([one[key], flipped[key]]) for key in one}
        actions = np.asarray(predict(batch), np.float32)
        return ((actions[0] + mirror.actions(actions[1:])[0]) / 2.0).astype(np.float32)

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
