"""Reward functions, selectable by name in the env's ``reward`` argument."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Literal


def donkey_reward(cte: float, max_cte: float, forward_vel: float, hit: str, done: bool) -> float:
    """gym-donkeycar's default reward, as the thesis uses it (eq. 5.4).

    −1 if the episode is done; −1 if ``|cte| > max_cte``; −2 on a collision (``hit`` other than
    ``"none"``); otherwise ``(1 − |cte| / max_cte) · forward_vel`` when moving forward, and
    ``forward_vel`` (no centring bonus, so reversing is never rewarded) when not.

    >>> donkey_reward(0.1, 0.4, 1.0, "none", False)
    0.75
    >>> donkey_reward(0.0, 0.4, 1.0, "sofa", False)
    -2.0
    """
    if done:
        return -1.0
    if abs(cte) > max_cte:
        return -1.0
    if hit != "none":
        return -2.0
    if forward_vel > 0.0:
        return (1.0 - abs(cte) / max_cte) * forward_vel
    return forward_vel


def progress_reward(cte: float, max_cte: float, track_vel: float, hit: str, done: bool) -> float:
    """Like :func:`donkey_reward`, but paid for speed *along the track* (``Δs / Δt`` [m/s]).

    ``forward_vel`` pays for speed along the car's heading, so circling or driving the loop
    backwards earns as much as lapping it; along-track speed is negative when going the wrong way.

    >>> progress_reward(0.0, 0.4, -0.5, "none", False)
    -0.5
    """
    return donkey_reward(cte, max_cte, track_vel, hit, done)


RewardFn = Callable[[float, float, float, str, bool], float]
"""(cte [m], max_cte [m], speed [m/s], hit, done) → reward."""


@dataclasses.dataclass(frozen=True)
class Reward:
    """A reward function and the speed it is paid on."""

    fn: RewardFn
    speed: Literal["forward_vel", "track_vel"]
    """The ``info`` key of the speed passed to ``fn``: along the heading, or along the loop."""


REWARDS: dict[str, Reward] = {
    "donkey": Reward(donkey_reward, "forward_vel"),
    "progress": Reward(progress_reward, "track_vel"),
}
"""Rewards by name. ``donkey`` gets the car's forward speed, ``progress`` its speed along the loop."""
