"""Online waypoint recognition beside the driving policy, and its scores on query laps."""

from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from privnav.hashes import make_hash
from privnav.waypoints.mapping import Lap, PlaceMap
from privnav.waypoints.matchers import Estimate, NearestNeighbour, make_matcher
from privnav.waypoints.places import loop_distance

ANNOUNCE_RADIUS_M = 0.3
"""A waypoint is announced while the estimated arc length is within this of it [m]."""


class WaypointRecogniser:
    """Where the robot is along the loop, and the waypoint it is at, one hash at a time.

    Args:
        place_map: the private map (hashes of a reference lap).
        matcher: ``nn`` or ``sequence`` (see :mod:`privnav.waypoints.matchers`).
        min_confidence: announce nothing below this match confidence.
        radius_m: announce a waypoint while the estimate is within this of it.
        features: what the matcher compares (default: the standardised hash).
    """

    def __init__(
        self,
        place_map: PlaceMap,
        matcher: str = "sequence",
        min_confidence: float = 0.0,
        radius_m: float = ANNOUNCE_RADIUS_M,
        features: Any = None,
    ) -> None:
        self.map = place_map
        self.matcher: NearestNeighbour = make_matcher(matcher, place_map, features=features)
        self.min_confidence = min_confidence
        self.radius_m = radius_m
        self._waypoint_s = np.array([w.s_m for w in place_map.waypoints])

    def reset(self) -> None:
        self.matcher.reset()

    def waypoint_at(self, estimate: Estimate) -> str | None:
        """The name of the waypoint within ``radius_m`` of the estimate (nearest), or None."""
        if not len(self._waypoint_s) or estimate.confidence < self.min_confidence:
            return None
        gaps = loop_distance(self._waypoint_s, estimate.s_m, self.map.track_length_m)
        nearest = int(np.argmin(gaps))
        return self.map.waypoints[nearest].name if gaps[nearest] <= self.radius_m else None

    def update(self, hash: NDArray[np.uint8], odometry_m: float = 0.0) -> dict[str, Any]:
        """``{"name", "s_m", "confidence"}`` for the next frame's hash."""
        estimate = self.matcher.update(hash, odometry_m)
        return {
            "name": self.waypoint_at(estimate),
            "s_m": estimate.s_m,
            "confidence": estimate.confidence,
        }


class WaypointInfo(gym.Wrapper[Any, Any, Any, Any]):
    """Adds ``info["waypoint"]`` (``name`` or None, estimated ``s_m``, ``confidence``) to every
    reset and step of a ``privnav/RoomLoop-v0`` env whose hash is the map's.

    The odometry is the car's speed times the frame time (what wheel encoders give); the
    recogniser sees nothing else: the hash observation and that distance.
    """

    def __init__(self, env: gym.Env[Any, Any], recogniser: WaypointRecogniser) -> None:
        super().__init__(env)
        spec = getattr(env.unwrapped, "hash", None)
        if spec is None or make_hash(recogniser.map.hash).spec != spec.spec:
            raise ValueError(
                f"WaypointInfo: the env's hash ({getattr(spec, 'spec', None)!r}) must be the map's "
                f"({recogniser.map.hash!r})"
            )
        self.recogniser = recogniser
        self._dt = float(env.unwrapped.dt_s)  # type: ignore[attr-defined]

    def reset(self, **kwargs: Any) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        self.recogniser.reset()
        info["waypoint"] = self.recogniser.update(obs, 0.0)
        return obs, info

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        info["waypoint"] = self.recogniser.update(obs, info["speed"] * self._dt)
        return obs, float(reward), terminated, truncated, info


@dataclasses.dataclass(frozen=True)
class Localisation:
    """A matcher's answers on one query lap, frame by frame, beside the truth."""

    s_true: NDArray[np.float64]
    s_hat: NDArray[np.float64]
    confidence: NDArray[np.float64]
    track_length_m: float

    @property
    def error_m(self) -> NDArray[np.float64]:
        return loop_distance(self.s_hat, self.s_true, self.track_length_m)


def localise(place_map: PlaceMap, lap: Lap, matcher: str, features: Any = None) -> Localisation:
    """Run a fresh matcher over a query lap, one frame at a time, as the robot would
    (``features``: see :class:`~privnav.waypoints.matchers.Features`)."""
    m = make_matcher(matcher, place_map, features=features)
    estimates = [m.update(h, d) for h, d in zip(lap.hashes, lap.odometry_m, strict=True)]
    return Localisation(
        lap.s_m,
        np.array([e.s_m for e in estimates]),
        np.array([e.confidence for e in estimates]),
        place_map.track_length_m,
    )


def pr_curve(
    result: Localisation, within_m: float = 0.5
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Precision and recall of "accept the estimate when confidence >= t", over every t.

    A frame is a true positive when accepted and within ``within_m`` of the truth; recall
    divides by all frames (every frame has a true place).
    """
    order = np.argsort(-result.confidence, kind="stable")
    correct = (result.error_m[order] <= within_m).astype(float)
    accepted = np.arange(1, len(order) + 1)
    precision = np.cumsum(correct) / accepted
    recall = np.cumsum(correct) / len(order)
    return precision, recall


def recall_at_full_precision(result: Localisation, within_m: float = 0.5) -> float:
    """The largest recall whose precision is 1 (0 if the most confident frame is wrong)."""
    precision, recall = pr_curve(result, within_m)
    full = precision >= 1.0
    return float(recall[full].max()) if full.any() else 0.0


def localisation_scores(result: Localisation) -> dict[str, float]:
    error = result.error_m
    return {
        "recall@1_0.25m": round(float(np.mean(error <= 0.25)), 4),
        "recall@1_0.5m": round(float(np.mean(error <= 0.5)), 4),
        "median_error_m": round(float(np.median(error)), 3),
        "recall_at_100%_precision_0.5m": round(recall_at_full_precision(result), 4),
        "frames": len(error),
    }


def waypoint_scores(
    place_map: PlaceMap,
    result: Localisation,
    radius_m: float = ANNOUNCE_RADIUS_M,
    match_m: float = 1.0,
) -> list[dict[str, Any]]:
    """Per waypoint: was it announced as the car passed it, how precisely, and how late.

    An announcement (a frame whose estimate is within ``radius_m`` of the waypoint) is correct
    when the car is truly within ``match_m`` of it. The waypoint is detected when at least one
    announcement is correct; the delay is the true arc length at the first correct announcement
    minus the waypoint's (negative: announced early) [m].
    """
    length = place_map.track_length_m
    rows = []
    for w in place_map.waypoints:
        announced = loop_distance(result.s_hat, w.s_m, length) <= radius_m
        truly_near = loop_distance(result.s_true, w.s_m, length) <= match_m
        correct = announced & truly_near
        first = np.flatnonzero(correct)
        delay = None
        if len(first):
            d = (result.s_true[first[0]] - w.s_m) % length
            delay = round(float(d - length if d > length / 2 else d), 3)
        rows.append(
            {
                "name": w.name,
                "s_m": round(w.s_m, 3),
                "detected": bool(len(first)),
                "precision": round(float(correct.sum() / announced.sum()), 4)
                if announced.any()
                else None,
                "delay_m": delay,
            }
        )
    return rows
