"""Place recognition on a map of hashes: where along the loop is the robot?

* :class:`NearestNeighbour` — cosine similarity between the query hash and every map hash, after
  per-bin standardisation learned from the map lap.
* :class:`SequenceMatcher` — SeqSLAM-style: the last ``length`` frames must match a stretch of
  the map laid out by the car's own odometry (distance driven per frame), which averages out
  single-frame aliasing.

Both are online (one query frame at a time, as the robot drives) and return an
:class:`Estimate`: the arc length of the best match and a confidence (how much better the best
match is than the best one more than ``exclusion_m`` away along the loop), which the
precision-recall curves threshold.
"""

from __future__ import annotations

import dataclasses
import functools
from collections import deque
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from privnav.hashes import nonzero_bins
from privnav.waypoints.mapping import PlaceMap
from privnav.waypoints.places import loop_distance

MatcherName = Literal["nn", "sequence"]
MATCHERS: tuple[MatcherName, ...] = ("nn", "sequence")
EXCLUSION_M = 1.0
"""The runner-up for the confidence is the best match at least this far away [m]."""


@dataclasses.dataclass(frozen=True)
class Estimate:
    s_m: float
    """Arc length of the best-matching map place [m]."""
    confidence: float
    """Best score minus the best score more than ``EXCLUSION_M`` away (0 = ambiguous)."""
    index: int
    """Index of that map place."""


class Features:
    """Hash → unit vector: flattened, standardised per bin with the map's statistics.

    Only the bins that vary over the map lap are kept (a quarter of them for the line hashes:
    half the (min, max) cells can never fill, and most others never do in one room). A bin
    constant over the map adds the same to every map place's dot product, so dropping it leaves
    the nearest neighbour unchanged and makes matching 3-4 times cheaper.

    The matchers take any object with this interface: ``map`` (the map places' unit vectors,
    ``(N, D)``) and a call from a batch of observations to unit vectors (see :class:`OrbBow`).
    """

    def __init__(self, map_hashes: NDArray[np.uint8] | NDArray[np.float32]) -> None:
        flat = map_hashes.reshape(len(map_hashes), -1).astype(np.float32)
        std = flat.std(axis=0)
        self.keep = np.flatnonzero(std > 0)
        if not len(self.keep):  # a map of identical hashes: keep everything, match nothing
            self.keep = np.arange(flat.shape[1])
        self.mean = flat.mean(axis=0)[self.keep]
        self.scale = 1.0 / np.maximum(std[self.keep], 1.0)  # rarely used bins stay small
        self.map = self(map_hashes)
        self._kept_at = np.full(flat.shape[1], -1, np.intp)
        """Each hash bin's position among the kept ones (-1: dropped)."""
        self._kept_at[self.keep] = np.arange(len(self.keep))

    @functools.cached_property
    def _by_bin(
        self,
    ) -> tuple[NDArray[np.float32], NDArray[np.float32], NDArray[np.float64], float]:
        """For :meth:`similarity` (made on its first call): the map bin by bin, the standardised
        hash's constant part, its dot with every map place, and its squared norm."""
        shift = self.mean * self.scale
        offset = (self.map @ shift).astype(np.float64)
        return (
            np.ascontiguousarray(self.map.T),
            shift,
            offset,
            float(shift.astype(np.float64) @ shift),
        )

    def similarity(self, hash: NDArray[np.uint8]) -> NDArray[np.float32]:
        """Cosine similarity of one hash to every map place: ``map @ self(hash[None])[0]``,
        from the hash's filled bins only. A standardised hash is ``h * scale - mean * scale``,
        so its dot with a map place is the dot over the filled bins less a constant, and its
        norm follows the same way. A frame fills a tenth of the bins a room's map keeps, so
        this reads a tenth of the map (the dense product over a colour hash's map, 10-24 MB,
        was bound by memory: 0.2-1.7 ms a frame)."""
        by_bin, shift, offset, shift_sq = self._by_bin
        bins = nonzero_bins(hash)
        kept = self._kept_at[bins]
        is_kept = kept >= 0
        filled = kept[is_kept]  # in increasing order, as the kept bins are
        values = hash.reshape(-1)[bins[is_kept]].astype(np.float32) * self.scale[filled]
        dots = values @ np.take(by_bin, filled, axis=0) - offset
        norm_sq = shift_sq + float(values @ (values - 2.0 * shift[filled]))
        out: NDArray[np.float32] = (dots / max(np.sqrt(max(norm_sq, 0.0)), 1e-6)).astype(np.float32)
        return out

    def __call__(self, hashes: NDArray[np.uint8] | NDArray[np.float32]) -> NDArray[np.float32]:
        flat = hashes.reshape(len(hashes), -1)[:, self.keep]
        x = (flat.astype(np.float32) - self.mean) * self.scale
        norm = np.linalg.norm(x, axis=1, keepdims=True)
        out: NDArray[np.float32] = x / np.maximum(norm, 1e-6)
        return out


class NearestNeighbour:
    """The map place whose hash is most similar (cosine) to the query's."""

    def __init__(
        self, place_map: PlaceMap, exclusion_m: float = EXCLUSION_M, features: Any = None
    ) -> None:
        self.map = place_map
        self.features = features if features is not None else Features(place_map.hashes)
        self.exclusion_m = exclusion_m
        self._far = (
            loop_distance(place_map.s_m[:, None], place_map.s_m[None, :], place_map.track_length_m)
            > exclusion_m
        )

    def reset(self) -> None:
        """Forget the past (a new lap)."""
        reset = getattr(self.features, "reset", None)
        if reset is not None:
            reset()

    def similarities(self, hash: NDArray[np.uint8]) -> NDArray[np.float32]:
        """Cosine similarity of one hash ``(C, H, W)`` to every map place, ``(N,)``."""
        sims: NDArray[np.float32] = self.features.map @ self.features(hash[None])[0]
        return sims

    def _estimate(self, scores: NDArray[np.float64] | NDArray[np.float32]) -> Estimate:
        best = int(np.argmax(scores))
        far = scores[self._far[best]]
        runner_up = float(far.max()) if len(far) else float(np.min(scores))
        return Estimate(float(self.map.s_m[best]), float(scores[best]) - runner_up, best)

    def update(self, hash: NDArray[np.uint8], odometry_m: float = 0.0) -> Estimate:
        """Match the next query frame (``odometry_m``: distance driven since the last one)."""
        return self._estimate(self.similarities(hash))


class SequenceMatcher(NearestNeighbour):
    """The map stretch that best explains the last ``length`` frames, spaced by odometry.

    For a candidate current place ``j`` at arc length ``s_j``, the frame ``k`` steps back is
    compared with the map place nearest ``s_j - d_k`` (``d_k``: distance driven since it), and
    the ``length`` similarities are averaged.
    """

    def __init__(
        self,
        place_map: PlaceMap,
        length: int = 10,
        exclusion_m: float = EXCLUSION_M,
        features: Any = None,
    ) -> None:
        if length < 1:
            raise ValueError(f"SequenceMatcher: length must be >= 1; got {length!r}")
        super().__init__(place_map, exclusion_m, features)
        self.length = length
        order = np.argsort(place_map.s_m, kind="stable")
        self._sorted_s = place_map.s_m[order]
        self._order = order
        self.reset()

    def reset(self) -> None:
        super().reset()
        self._sims: deque[NDArray[np.float32]] = deque(maxlen=self.length)
        self._steps: deque[float] = deque(maxlen=self.length)

    def _nearest_place(self, s: NDArray[np.float64]) -> NDArray[np.int64]:
        length = self.map.track_length_m
        s = s % length
        right = np.searchsorted(self._sorted_s, s) % len(self._sorted_s)
        left = (right - 1) % len(self._sorted_s)
        pick_right = loop_distance(self._sorted_s[right], s, length) < loop_distance(
            self._sorted_s[left], s, length
        )
        nearest: NDArray[np.int64] = self._order[np.where(pick_right, right, left)]
        return nearest

    def update(self, hash: NDArray[np.uint8], odometry_m: float = 0.0) -> Estimate:
        self._sims.appendleft(self.similarities(hash))
        self._steps.appendleft(float(odometry_m))
        # distance back to frame k: the odometry of frames 0..k-1 (frame 0 is the newest)
        back = np.concatenate([[0.0], np.cumsum(list(self._steps))[:-1]])
        scores = np.zeros(len(self.map.s_m))
        for sims, d in zip(self._sims, back, strict=True):
            scores += sims[self._nearest_place(self.map.s_m - d)]
        return self._estimate(scores / len(self._sims))


def make_matcher(
    name: str, place_map: PlaceMap, length: int = 10, features: Any = None
) -> NearestNeighbour:
    """A matcher by name: ``nn`` or ``sequence`` (``length`` frames), on ``features`` (default:
    the standardised hash, :class:`Features`)."""
    if name == "nn":
        return NearestNeighbour(place_map, features=features)
    if name == "sequence":
        return SequenceMatcher(place_map, length, features=features)
    raise ValueError(f"make_matcher: unknown matcher {name!r}; valid: {', '.join(MATCHERS)}")


class OrbBow:
    """The conventional baseline on raw frames: ORB keypoints, a bag of visual words, tf-idf.

    The vocabulary (k-means on the map lap's descriptors, in bit space) and the idf weights
    come from the map lap; each frame becomes a unit tf-idf vector, matched like a hash. Needs
    OpenCV (``pip install 'privnav[baselines]'``) and raw grey frames ``(N, 1, H, W)``.
    """

    def __init__(self, map_frames: NDArray[np.uint8], words: int = 256, seed: int = 0) -> None:
        import cv2

        self._cv2 = cv2
        # small frames: smaller patches than ORB's default 31, so the borders keep keypoints
        self.orb = cv2.ORB.create(nfeatures=300, nlevels=4, edgeThreshold=12, patchSize=12)
        descriptors = [self._describe(f) for f in map_frames]
        bits = np.unpackbits(np.vstack([d for d in descriptors if len(d)]), axis=1)
        rng = np.random.default_rng(seed)
        sample = bits[rng.permutation(len(bits))[:20000]].astype(np.float32)
        cv2.setRNGSeed(seed)
        criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.5)
        _, _, centres = cv2.kmeans(sample, words, None, criteria, 2, cv2.KMEANS_PP_CENTERS)
        self.centres = centres.astype(np.float32)
        counts = np.stack([self._words(d) for d in descriptors])
        self.idf = np.log(len(counts) / (1.0 + (counts > 0).sum(axis=0))).astype(np.float32)
        self.map = self._vectors(counts)

    def _describe(self, frame: NDArray[np.uint8]) -> NDArray[np.uint8]:
        image = np.ascontiguousarray(frame.reshape(frame.shape[-2:]))
        _, descriptors = self.orb.detectAndCompute(image, None)
        return (
            np.zeros((0, 32), np.uint8)
            if descriptors is None
            else np.asarray(descriptors, np.uint8)
        )

    def _words(self, descriptors: NDArray[np.uint8]) -> NDArray[np.float32]:
        counts = np.zeros(len(self.centres), np.float32)
        if len(descriptors):
            bits = np.unpackbits(descriptors, axis=1).astype(np.float32)
            distance = (bits**2).sum(1)[:, None] - 2 * bits @ self.centres.T
            distance += (self.centres**2).sum(1)[None, :]
            np.add.at(counts, distance.argmin(axis=1), 1.0)
        return counts

    def _vectors(self, counts: NDArray[np.float32]) -> NDArray[np.float32]:
        tfidf = counts / np.maximum(counts.sum(axis=1, keepdims=True), 1.0) * self.idf
        out: NDArray[np.float32] = tfidf / np.maximum(
            np.linalg.norm(tfidf, axis=1, keepdims=True), 1e-9
        )
        return out

    def __call__(self, frames: NDArray[np.uint8]) -> NDArray[np.float32]:
        return self._vectors(np.stack([self._words(self._describe(f)) for f in frames]))
