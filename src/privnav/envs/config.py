"""What a room-loop episode is, without the simulator: :class:`RoomLoopConfig` and the env ids.

Importing this module loads neither MuJoCo nor the envs (a config or a command line can name a
room and a task for free); :mod:`privnav.envs.room_loop` builds the env from it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from privnav.envs.rewards import REWARDS
from privnav.sim.network import ANNOUNCE_M
from privnav.sim.scene import SceneConfig, make_scene

ROOM_LOOP_ID = "privnav/RoomLoop-v0"
"""The id every privnav training and evaluation env is made from."""
ROOM_LOOP_PLAIN_ID = "privnav/RoomLoopPlain-v0"
RANDOM_ROOMS_ID = "privnav/RandomRooms-v0"
"""A room drawn per episode from a split: ``rooms="train" | "val" | "test"``."""
ROAD_NETWORK_ID = "privnav/RoadNetwork-v0"
"""A taped road network with junctions, a command per junction (dict observation)."""
RANDOM_NETWORKS_ID = "privnav/RandomNetworks-v0"
"""The road-network task in a room (and network) drawn per episode from a split."""
ENV_IDS = (ROOM_LOOP_ID, ROOM_LOOP_PLAIN_ID, RANDOM_ROOMS_ID, ROAD_NETWORK_ID, RANDOM_NETWORKS_ID)


@dataclasses.dataclass(frozen=True)
class RoomLoopConfig:
    """Task settings of :class:`RoomLoopEnv`: the room (a preset and its overrides) and the task.

    The camera's hash is not part of it: it is the env's own ``hash`` argument, and a training
    run's top-level ``hash`` (one field, one place).
    """

    preset: str = "default"
    """Room preset (see ``privnav.sim.PRESETS``)."""
    scene: Mapping[str, Any] | None = None
    """Overrides of the preset, nested by dataclass (``{"camera": {"width_px": 64}}``)."""
    max_cte_m: float = 0.4
    """Leaving the centreline by more than this ends the episode [m]."""
    reward: str = "donkey"
    """Reward name: ``donkey`` (eq. 5.4) or ``progress``."""
    max_steps: int = 1000
    """Time limit [steps] (at 15 Hz: 66.7 s)."""
    start_heading_noise_deg: float = 5.0
    """Random starts: heading uniform within ± this of the track direction [deg]."""
    start_lateral_noise_m: float = 0.05
    """Random starts: offset uniform within ± this of the centreline [m]."""
    trail_length: int = 450
    """Positions kept for the top-down view's trail."""
    frame_stack: int = 1
    """Hashes per observation: the last ``frame_stack`` of them, oldest first, stacked along the
    channel axis (:class:`~privnav.hashes.HashHistory`; the camera holds that many counter
    banks). 1: the current hash alone."""
    junction_starts: float = 0.0
    """Road networks: the share of random starts placed 1.5-5 m before a decision junction (a
    lap passes one such junction in ~450 steps, so training sees few branch choices otherwise);
    0: anywhere, by length."""
    merge_starts: float = 0.0
    """Road networks: the share of random starts placed 1.5-4 m before a merge (a junction
    with one way on, onto another edge: the chord's and the loop's joins, a figure-of-eight's
    crossing), where the chord's last arc turns onto the loop; drawn with ``junction_starts``'s
    one draw (the two shares add up to at most 1). 0: none (earlier runs' starts unchanged);
    a network without merges starts anywhere instead."""
    off_loop_share: float | None = None
    """Road networks: the probability that a random route takes the way off the loop (the
    chord, the dock's spur) at a junction between it and the loop's continuation; None: either
    way equally likely (the draw of earlier runs: their routes unchanged). Above 0.5, training
    drives the branches that leave the loop more often than the loop's own continuation."""
    untaped_share: float = 0.0
    """Road networks in rooms drawn per episode (``privnav/RandomNetworks-v0``): the share of
    junction starts (``junction_starts``) at a junction between the loop and a way off it (the
    chord, the dock's spur) that are driven with the loop's continuation past it untaped
    (``TrackConfig.untaped_edges``; the dock's loop only past its junction), the route leaving
    the loop there: the masking ablation's room as training data, where only the branch's own
    tape leads off the loop. 0: never (no draw: earlier runs' episodes unchanged)."""
    bend_starts: float = 0.0
    """The loop: the share of random starts placed 0.5-2 m before a point of the centreline
    drawn with probability proportional to how fast its curvature changes (|dk/ds|: S-bends and
    the entries of tight bends, where the steering must change and policies leave the lane),
    instead of anywhere by length; 0: anywhere (no draw: earlier runs' starts unchanged). Not
    for road networks (``junction_starts`` there)."""
    episodes_per_room: int = 1
    """Rooms drawn per episode (``privnav/RandomRooms-v0``, ``privnav/RandomNetworks-v0``): a
    new room is drawn every this many episodes (each from a new random start), from the same
    rooms with the same odds; 1: every episode (earlier runs' rooms unchanged). A room costs
    ~1.5 s to build; an episode of the navigation recipe is at most 300 steps."""
    announce_m: float = ANNOUNCE_M
    """Road networks: a junction's command is given from this far before it [m] (``follow``
    before that), in training and by the navigator that drives the trained policy. The route
    expert's labels for two branches are the same until ~0.3 m before a junction (its 0.35 m
    lookahead), so a command given earlier than that asks for nothing the frame does not."""

    def __post_init__(self) -> None:
        self.scene_config()  # unknown preset or scene keys fail here, naming the valid ones
        if self.reward not in REWARDS:
            raise ValueError(
                f"RoomLoopEnv: unknown reward {self.reward!r}; valid rewards: {', '.join(REWARDS)}"
            )
        if not self.max_cte_m > 0:
            raise ValueError(f"RoomLoopEnv: max_cte_m must be > 0; got {self.max_cte_m!r}")
        if (
            isinstance(self.max_steps, bool)
            or not isinstance(self.max_steps, int)
            or self.max_steps < 1
        ):
            raise ValueError(f"RoomLoopEnv: max_steps must be an int >= 1; got {self.max_steps!r}")
        if (
            isinstance(self.frame_stack, bool)
            or not isinstance(self.frame_stack, int)
            or self.frame_stack < 1
        ):
            raise ValueError(
                f"RoomLoopEnv: frame_stack must be an int >= 1; got {self.frame_stack!r}"
            )
        if not 0.0 <= self.junction_starts <= 1.0:
            raise ValueError(
                f"RoomLoopEnv: junction_starts must be in [0, 1]; got {self.junction_starts!r}"
            )
        if not 0.0 <= self.merge_starts <= 1.0 - self.junction_starts:
            raise ValueError(
                "RoomLoopEnv: merge_starts must be in [0, 1 - junction_starts] = "
                f"[0, {1.0 - self.junction_starts:g}]; got {self.merge_starts!r}"
            )
        if self.off_loop_share is not None and not 0.0 <= self.off_loop_share <= 1.0:
            raise ValueError(
                "RoomLoopEnv: off_loop_share must be in [0, 1] or None; got "
                f"{self.off_loop_share!r}"
            )
        if not 0.0 <= self.untaped_share <= 1.0:
            raise ValueError(
                f"RoomLoopEnv: untaped_share must be in [0, 1]; got {self.untaped_share!r}"
            )
        if not 0.0 <= self.bend_starts <= 1.0:
            raise ValueError(
                f"RoomLoopEnv: bend_starts must be in [0, 1]; got {self.bend_starts!r}"
            )
        if isinstance(self.episodes_per_room, bool) or not (
            isinstance(self.episodes_per_room, int) and self.episodes_per_room >= 1
        ):
            raise ValueError(
                f"RoomLoopEnv: episodes_per_room must be an int >= 1; got {self.episodes_per_room!r}"
            )
        if not 0.0 < self.announce_m <= 10.0:
            raise ValueError(
                f"RoomLoopEnv: announce_m must be in (0, 10] m; got {self.announce_m!r}"
            )
        if self.start_heading_noise_deg < 0 or self.start_lateral_noise_m < 0:
            raise ValueError(
                "RoomLoopEnv: start noise must be >= 0; got "
                f"start_heading_noise_deg={self.start_heading_noise_deg!r}, "
                f"start_lateral_noise_m={self.start_lateral_noise_m!r}"
            )

    def scene_config(self) -> SceneConfig:
        """The room: the preset with the ``scene`` overrides applied."""
        return make_scene(self.preset, self.scene)


__all__ = [
    "ENV_IDS",
    "RANDOM_NETWORKS_ID",
    "RANDOM_ROOMS_ID",
    "ROAD_NETWORK_ID",
    "ROOM_LOOP_ID",
    "ROOM_LOOP_PLAIN_ID",
    "RoomLoopConfig",
]
