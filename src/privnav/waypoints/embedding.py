"""A small learned embedding of hashes for place recognition, trained on training rooms only.

Laps in the training rooms (``privnav.sim.rooms``, split ``train``) under several lines,
speeds and lights give pairs of frames taken at the same place (within ``POSITIVE_M`` along the
loop) in different laps; a two-layer network is trained with InfoNCE so that those pairs are
nearer than any other frame of the batch, each batch drawn from one room (so the negatives are
the room's other places). It is then used as the matchers' features in rooms it
never saw, beside the raw standardised hash (:class:`~privnav.waypoints.matchers.Features`).
"""

from __future__ import annotations

import dataclasses
import logging
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.waypoints.mapping import DriveSpec, drive_lap
from privnav.waypoints.places import loop_distance

logger = logging.getLogger(__name__)

POSITIVE_M = 0.15
"""Two frames of one room are the same place when this close along the loop [m]."""
NEGATIVE_M = 1.0
"""Frames of one room closer than this are neither positive nor negative (masked)."""

TRAINING_LAPS: tuple[tuple[DriveSpec, float], ...] = (
    (DriveSpec(start=0.0), 1.0),
    (DriveSpec(start=0.37, offset_m=0.1, throttle=0.45), 1.0),
    (DriveSpec(start=0.61, offset_m=-0.1, throttle=0.75), 1.0),
    (DriveSpec(start=0.2), 0.5),
    (DriveSpec(start=0.8), 1.3),
)
"""(lap, light factor) driven in each training room: other lines, speeds and lights."""


@dataclasses.dataclass(frozen=True)
class EmbeddingConfig:
    n_rooms: int = 8
    """Training rooms (the first ones of the ``train`` split)."""
    dim: int = 64
    hidden: int = 512
    steps: int = 1500
    batch: int = 256
    lr: float = 1e-3
    temperature: float = 0.1
    seed: int = 0


def _lit(scene: dict[str, Any], factor: float) -> dict[str, Any]:
    from privnav.config import from_mapping
    from privnav.sim.scene import LightConfig

    light = from_mapping(LightConfig, dict(scene.get("light") or {}), "light")
    return {**scene, "light": {**scene.get("light", {}), **light.scaled(factor)}}


def training_laps(
    hash: str, n_rooms: int
) -> tuple[
    NDArray[np.uint8], NDArray[np.int64], NDArray[np.int64], NDArray[np.float64], list[float]
]:
    """Hashes, room index, lap index and arc length of every frame of the training laps."""
    from privnav.config import to_mapping
    from privnav.sim import Track
    from privnav.sim.rooms import random_scene, room_ids

    hashes, rooms, laps, s, lengths = [], [], [], [], []
    for r, room_id in enumerate(room_ids("train", n_rooms)):
        scene = to_mapping(random_scene(room_id))
        for k, (drive, factor) in enumerate(TRAINING_LAPS):
            lap = drive_lap(hash, {"scene": _lit(scene, factor)}, drive)
            hashes.append(lap.hashes)
            rooms.append(np.full(len(lap.s_m), r))
            laps.append(np.full(len(lap.s_m), k))
            s.append(lap.s_m)
        lengths.append(Track(random_scene(room_id).track).length_m)
    return (
        np.concatenate(hashes),
        np.concatenate(rooms),
        np.concatenate(laps),
        np.concatenate(s),
        lengths,
    )


class Embedding:
    """Hash → unit vector of the trained network; the matchers' features interface after
    :meth:`for_map` (``map`` holds the map places' embeddings)."""

    def __init__(self, net: Any, mean: NDArray[np.float32], scale: NDArray[np.float32]) -> None:
        self.net = net
        self.mean = mean
        self.scale = scale
        self.map: NDArray[np.float32] = np.zeros((0, 0), np.float32)

    def _inputs(self, hashes: NDArray[np.uint8]) -> NDArray[np.float32]:
        x = np.log1p(hashes.reshape(len(hashes), -1).astype(np.float32))
        out: NDArray[np.float32] = (x - self.mean) * self.scale
        return out

    def __call__(self, hashes: NDArray[np.uint8]) -> NDArray[np.float32]:
        import torch

        with torch.no_grad():
            z = self.net(torch.from_numpy(self._inputs(hashes)))
            out: NDArray[np.float32] = torch.nn.functional.normalize(z, dim=1).numpy()
        return out

    def features_for(self, place_map: Any) -> Embedding:
        """:meth:`for_map` of a :class:`~privnav.waypoints.mapping.PlaceMap`."""
        return self.for_map(place_map.hashes)

    def for_map(self, map_hashes: NDArray[np.uint8]) -> Embedding:
        """A copy whose ``map`` is the embedding of ``map_hashes`` (what matchers compare to)."""
        copy = Embedding(self.net, self.mean, self.scale)
        copy.map = self(map_hashes)
        return copy


def train_embedding(
    hash: str, config: EmbeddingConfig | None = None
) -> tuple[Embedding, dict[str, Any]]:
    """Drive the training laps and fit the embedding; returns it and a training summary."""
    import torch
    from torch import nn

    config = config or EmbeddingConfig()
    torch.manual_seed(config.seed)
    rng = np.random.default_rng(config.seed)
    hashes, rooms, laps, s, lengths = training_laps(hash, config.n_rooms)
    x_all = np.log1p(hashes.reshape(len(hashes), -1).astype(np.float32))
    mean = x_all.mean(0)
    scale = 1.0 / np.maximum(x_all.std(0), 0.1)
    x = torch.from_numpy((x_all - mean) * scale)
    # for each frame, the frames of the same room at the same place in other laps
    positives: list[NDArray[np.int64]] = []
    for i in range(len(s)):
        same = (rooms == rooms[i]) & (laps != laps[i])
        near = loop_distance(s, s[i], lengths[rooms[i]]) <= POSITIVE_M
        positives.append(np.flatnonzero(same & near))
    anchors = np.array([i for i, p in enumerate(positives) if len(p)])
    net = nn.Sequential(
        nn.Linear(x.shape[1], config.hidden), nn.ReLU(), nn.Linear(config.hidden, config.dim)
    )
    optimiser = torch.optim.Adam(net.parameters(), lr=config.lr)
    length_of = np.asarray(lengths)[rooms]
    losses = []
    by_room = [anchors[rooms[anchors] == r] for r in range(config.n_rooms)]
    for _ in range(config.steps):
        # one room per batch: the negatives are the other places of the same room (hard ones)
        pool = by_room[int(rng.integers(config.n_rooms))]
        a = rng.choice(pool, min(config.batch, len(pool)), replace=False)
        p = np.array([rng.choice(positives[i]) for i in a])
        za = nn.functional.normalize(net(x[a]), dim=1)
        zp = nn.functional.normalize(net(x[p]), dim=1)
        logits = za @ zp.T / config.temperature
        # a positive of another anchor at nearly the same place of the same room is no negative
        near = (rooms[a][:, None] == rooms[p][None, :]) & (
            loop_distance(s[a][:, None], s[p][None, :], length_of[a][:, None]) < NEGATIVE_M
        )
        np.fill_diagonal(near, False)
        logits = logits.masked_fill(torch.from_numpy(near), float("-inf"))
        loss = nn.functional.cross_entropy(logits, torch.arange(len(a)))
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
        losses.append(float(loss.detach()))
    net.eval()
    chance = float(np.log(config.batch))
    final = float(np.mean(losses[-100:]))
    summary: dict[str, Any] = {
        "hash": hash,
        "frames": len(s),
        "rooms": config.n_rooms,
        "laps_per_room": len(TRAINING_LAPS),
        "loss_first_100": round(float(np.mean(losses[:100])), 3),
        "loss_last_100": round(float(np.mean(losses[-100:])), 3),
        "loss_chance": round(chance, 3),
        "config": dataclasses.asdict(config),
    }
    if not final < 0.9 * chance:
        raise RuntimeError(f"train_embedding: the embedding did not train ({summary})")
    logger.info("embedding for %s: %s", hash, summary)
    return Embedding(net, mean.astype(np.float32), scale.astype(np.float32)), summary
