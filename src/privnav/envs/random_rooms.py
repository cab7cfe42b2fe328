"""``privnav/RandomRooms-v0``: the room loop task in a room drawn afresh for every episode."""

from __future__ import annotations

import dataclasses
from collections import OrderedDict
from collections.abc import Mapping
from typing import Any

from privnav.config import from_mapping
from privnav.envs.room_loop import RoomLoopEnv
from privnav.hashes import ImageHash
from privnav.sim.rooms import RoomDistribution, Split, random_scene, room_ids
from privnav.sim.scene import SceneConfig
from privnav.sim.world import RoomSim


class RandomRoomsEnv(RoomLoopEnv):
    """:class:`RoomLoopEnv` in a room of one split, drawn per episode (see ``privnav.sim.rooms``).

    Every room differs in loop shape and driving direction, lane width, furniture (some of it a
    few cm from the tape), floor, wall and tape colours, lighting and a little camera height and
    tilt; the train, validation and test splits share no room. The camera's size and the task
    (reward, limits, start noise) are the base env's, so the observation space is the same.

    ## Arguments
    ``rooms``: ``"train"``, ``"val"`` or ``"test"``; ``n_rooms``: how many rooms of that split
    episodes draw from (uniformly); ``distribution``: overrides of :class:`RoomDistribution`
    (its ranges; a room id then names another room than by default); ``cache_size``: compiled
    rooms kept (a new room costs ~0.5-1 s to build and upload; a cached one nothing); the rest
    as :class:`RoomLoopEnv`, whose ``preset`` and ``scene`` give the base of every room (camera
    size, car, room size).
    ``reset(options={"room": id})`` picks a room of the split (ids from
    :func:`privnav.sim.rooms.room_ids`).

    ## Info
    As :class:`RoomLoopEnv`, plus ``room`` (the room id).

    ## Version History
    * v0: initial version.
    """

    def __init__(
        self,
        hash: str | Mapping[str, Any] | ImageHash | None = None,
        rooms: Split = "train",
        n_rooms: int = 64,
        distribution: Mapping[str, Any] | None = None,
        cache_size: int = 64,
        render_mode: str | None = None,
        debug_view: bool = False,
        **kwargs: Any,
    ) -> None:
        if cache_size < 1:
            raise ValueError(f"RandomRoomsEnv: cache_size must be >= 1; got {cache_size!r}")
        self.room_ids = room_ids(rooms, n_rooms)
        self.split = rooms
        self.distribution = from_mapping(
            RoomDistribution, dict(distribution or {}), "RandomRoomsEnv distribution"
        )
        self.cache_size = cache_size
        self._cache: OrderedDict[tuple[int, tuple[str, ...]], RoomSim] = OrderedDict()
        """Compiled rooms by (room id, the edges :meth:`_untape` left without tape)."""
        self._untaped: tuple[str, ...] = ()
        self._episodes_left = 0
        """Episodes still to drive in the room in use before the next is drawn."""
        self.room_id = self.room_ids[0]
        super().__init__(hash=hash, render_mode=render_mode, debug_view=debug_view, **kwargs)

    reset_options = RoomLoopEnv.reset_options | {"room"}

    def _scene(self, room_id: int, untaped: tuple[str, ...] = ()) -> SceneConfig:
        scene = random_scene(room_id, self.config.scene_config(), self.distribution)
        if not untaped:
            return scene
        edges = (*scene.track.untaped_edges, *untaped)
        return dataclasses.replace(
            scene, track=dataclasses.replace(scene.track, untaped_edges=edges)
        )

    def _first_room(self) -> SceneConfig:
        return self._scene(self.room_id)

    def _use_room(self, scene: SceneConfig, sim: RoomSim | None = None) -> None:
        super()._use_room(scene, sim)
        key = (self.room_id, self._untaped)
        self._cache[key] = self.sim
        self._cache.move_to_end(key)
        while len(self._cache) > self.cache_size:
            _, evicted = self._cache.popitem(last=False)
            evicted.close()

    def _reset_room(self, options: dict[str, Any]) -> None:
        room = options.pop("room", None)
        if room is None and self._episodes_left > 0:  # episodes_per_room > 1: stay a while
            room = self.room_id
        elif room is None:
            room = self.room_ids[int(self.np_random.integers(len(self.room_ids)))]
        elif room not in self.room_ids:
            raise ValueError(
                f"RandomRoomsEnv.reset: room {room!r} is not one of the {len(self.room_ids)} "
                f"{self.split} rooms ({self.room_ids[0]}..{self.room_ids[-1]})"
            )
        if room != self.room_id or self._episodes_left <= 0:
            self._episodes_left = self.config.episodes_per_room
        self._episodes_left -= 1
        if room != self.room_id or self.sim is not self._cache.get((room, ())):
            self.room_id, self._untaped = int(room), ()
            self._use_cached_or_new(())

    def _untape(self, edges: tuple[str, ...]) -> None:
        """Drive on in the room now in use with ``edges`` untaped as well (a room of its own,
        compiled and cached as rooms are); the next room drawn is taped as the scene says."""
        self._untaped = tuple(edges)
        self._use_cached_or_new(self._untaped)

    def _use_cached_or_new(self, untaped: tuple[str, ...]) -> None:
        """Drive in ``self.room_id`` with ``untaped`` edges: its compiled room from the cache
        (whose scene it keeps: drawing the scene again costs ~0.1-0.6 s), else a new one."""
        cached = self._cache.get((self.room_id, untaped))
        scene = cached.scene if cached is not None else self._scene(self.room_id, untaped)
        self._use_room(scene, cached)

    def _info(self, cte: float, hit: str, track_vel: float) -> dict[str, Any]:
        return {**super()._info(cte, hit, track_vel), "room": self.room_id}

    def close(self) -> None:
        for sim in self._cache.values():
            sim.close()
        self._cache.clear()
        super().close()
