"""Retrieval attacks (no training, no torch): the nearest training hashes rebuild a frame, vote
for a class, or name the room and the place a frame was taken (re-identification).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.privacy.protocol import flat_scaler, gate, room_interval

KNN_KS = (1, 5, 20)


def cosine_neighbours(
    query: NDArray[np.float32], gallery: NDArray[np.float32], k: int, exclude_self: bool = False
) -> NDArray[np.int64]:
    q = query / np.maximum(np.linalg.norm(query, axis=1, keepdims=True), 1e-9)
    g = gallery / np.maximum(np.linalg.norm(gallery, axis=1, keepdims=True), 1e-9)
    out = []
    for i in range(0, len(q), 512):
        sim = q[i : i + 512] @ g.T
        if exclude_self:
            sim[np.arange(len(sim)), np.arange(i, i + len(sim))] = -np.inf
        out.append(np.argsort(-sim, axis=1, kind="stable")[:, :k])
    return np.concatenate(out)


def knn_attack(
    x: NDArray[np.uint8],
    y: NDArray[np.uint8],
    x_val: NDArray[np.uint8],
    y_val: NDArray[np.uint8],
    margin: float = 0.01,
) -> Callable[[NDArray[np.uint8]], NDArray[np.uint8]]:
    """Retrieval: the mean of the training frames whose hashes are nearest (cosine, z-scored).

    ``k`` is chosen on validation rooms; the gate uses leave-one-out on the training set.

    Raises:
        AttackDidNotTrain: its leave-one-out training MSE does not beat the mean image's.
    """
    scale = flat_scaler(x)
    z = scale(x)
    target = y.astype(np.float32)

    def predict(
        query: NDArray[np.float32], k: int, exclude_self: bool = False
    ) -> NDArray[np.float32]:
        return target[cosine_neighbours(query, z, k, exclude_self)].mean(axis=1)

    zv = scale(x_val)
    k = min(KNN_KS, key=lambda k: float(np.mean((predict(zv, k) - y_val) ** 2)))
    loo = float(np.mean((predict(z, k, exclude_self=True) - target) ** 2))
    gate("k-NN retrieval", loo, float(np.mean((target - target.mean(0)) ** 2)), margin)

    def invert(x_new: NDArray[np.uint8]) -> NDArray[np.uint8]:
        out = predict(scale(x_new), k)
        return np.clip(np.rint(out), 0, 255).astype(np.uint8)

    return invert


def knn_classifier(
    x: NDArray[np.uint8],
    labels: NDArray[np.integer[Any]],
    x_val: NDArray[np.uint8],
    labels_val: NDArray[np.integer[Any]],
    n_classes: int,
    margin: float = 0.01,
) -> Callable[[NDArray[np.uint8]], NDArray[np.float64]]:
    """A reader without training: the vote of the nearest training hashes (cosine, z-scored).

    Returns hash → class votes ``(N, n_classes)``; ``k`` is chosen on validation rooms.

    Raises:
        AttackDidNotTrain: its leave-one-out error on the training set does not beat the
            majority class's.
    """
    scale = flat_scaler(x)
    z, labels = scale(x), np.asarray(labels, np.int64)

    def votes(
        query: NDArray[np.float32], k: int, exclude_self: bool = False
    ) -> NDArray[np.float64]:
        near = labels[cosine_neighbours(query, z, k, exclude_self)]
        return np.stack([(near == c).mean(1) for c in range(n_classes)], axis=1)

    zv = scale(x_val)
    k = max(KNN_KS, key=lambda k: float(np.mean(votes(zv, k).argmax(1) == labels_val)))
    loo_error = float(np.mean(votes(z, k, exclude_self=True).argmax(1) != labels))
    majority_error = 1.0 - float(np.bincount(labels, minlength=n_classes).max() / len(labels))
    gate(f"k-NN reader ({n_classes} classes)", loo_error, majority_error, margin)
    return lambda x_new: votes(scale(x_new), k)


def reidentify(x: NDArray[np.uint8], x_train: NDArray[np.uint8], split: Any) -> dict[str, Any]:
    """Gallery: even frames of each test room; queries: odd frames. k-NN (cosine, z-scored)."""
    z = flat_scaler(x_train)(x)
    gallery = np.arange(len(z)) % 2 == 0
    g, q = np.flatnonzero(gallery), np.flatnonzero(~gallery)
    nearest = g[cosine_neighbours(z[q], z[g], 1)[:, 0]]
    rooms = split.room
    correct = (rooms[nearest] == rooms[q]).astype(float)
    pose = split.pose
    position = np.linalg.norm(pose[nearest, :2] - pose[q, :2], axis=1)
    heading = np.degrees(np.abs(np.angle(np.exp(1j * (pose[nearest, 2] - pose[q, 2])))))
    return {
        "room_top1": room_interval(correct, rooms[q]),
        "chance": round(1 / len(set(rooms.tolist())), 4),
        "median_position_error_m": round(float(np.median(position)), 3),
        "median_heading_error_deg": round(float(np.median(heading)), 1),
        "median_position_error_same_room_m": (
            round(float(np.median(position[correct == 1])), 3) if correct.any() else None
        ),
    }


__all__ = ["KNN_KS", "cosine_neighbours", "knn_attack", "knn_classifier", "reidentify"]
