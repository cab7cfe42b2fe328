"""What every attack gets and how it is judged: inputs, targets, the budget, the gate, the scores.

The attacker trains on (hash, frame) pairs of rooms it may use and is scored on rooms it never
saw. Reconstructions are compared at 32×40 pixels (the 120×160 frame area-averaged by 3.75×4):
enough for the layout, the tape, furniture and a person's legs, and small enough to train
dozens of attacks on two CPU cores. SSIM and PSNR are scikit-image's.

This module needs no torch: the attacks that train networks are :mod:`privnav.privacy.inversion`
and :mod:`privnav.privacy.detectors`; retrieval is :mod:`privnav.privacy.retrieval`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.evaluation.stats import average_ranks, bootstrap_ci
from privnav.hashes import ImageHash, RawImage, make_hash

TARGET_SHAPE = (32, 40)
"""(height, width) at which reconstructions are scored."""


THUMBNAIL_SPEC = "none:height=16,width=16"
"""The non-private control: a 16×16 thumbnail of the frame, put through the same attacks."""


PERMUTED_SPEC = "permuted-thumbnail"
"""A second control: the thumbnail's 256 pixels in a fixed random order. Positions are scrambled
but every value is kept, so an attack that learns the order rebuilds the frame."""
CONTROLS = (THUMBNAIL_SPEC, PERMUTED_SPEC)
"""The non-private inputs every attack must succeed on."""


def featurise(
    image_hash: ImageHash | str, frames: NDArray[np.uint8], batch: int = 256
) -> NDArray[np.uint8]:
    """The attacker's input: ``encode`` of every frame, uint8 ``(N, C, H', W')``."""
    if image_hash == PERMUTED_SPEC:
        thumbs = featurise(THUMBNAIL_SPEC, frames, batch)
        order = np.random.default_rng(12345).permutation(16 * 16)
        return thumbs.reshape(len(thumbs), -1)[:, order].reshape(thumbs.shape)
    h = make_hash(image_hash)
    return np.concatenate(
        [h.encode_batch(frames[i : i + batch]) for i in range(0, len(frames), batch)]
    )


def targets(frames: NDArray[np.uint8]) -> NDArray[np.uint8]:
    """Frames area-resized to :data:`TARGET_SHAPE`, uint8 ``(N, 32, 40)``."""
    return RawImage(height=TARGET_SHAPE[0], width=TARGET_SHAPE[1]).encode_batch(frames)[:, 0]


@dataclasses.dataclass(frozen=True)
class AttackConfig:
    """Training budget of every attack model."""

    epochs: int = 8
    """Epochs of each image decoder (cosine learning-rate schedule over them)."""
    batch_size: int = 64
    learning_rate: float = 2e-3
    detector_epochs: int = 6
    """Epochs of each classifier (person in view, word on the poster)."""
    gate_margin: float = 0.01
    """An attack must cut its baseline's training loss by this fraction, or it failed."""


class AttackDidNotTrain(RuntimeError):
    """An attack did not beat its own baseline on its training set: a failed attack, not a result."""


def gate(name: str, loss: float, baseline: float, margin: float) -> None:
    """Raise :class:`AttackDidNotTrain` unless ``loss`` beats ``baseline`` by ``margin``.

    >>> gate("ridge", 0.5, 1.0, 0.01)
    >>> gate("ridge", 0.999, 1.0, 0.01)
    Traceback (most recent call last):
    ...
    privnav.privacy.protocol.AttackDidNotTrain: ridge: training loss 0.999 does not beat its baseline 1 by 1% (a failed attack, not a privacy result)
    """
    if not loss < baseline * (1 - margin):
        raise AttackDidNotTrain(
            f"{name}: training loss {loss:.3g} does not beat its baseline {baseline:.3g} by "
            f"{margin:.0%} (a failed attack, not a privacy result)"
        )


def _flat(x: NDArray[np.uint8]) -> NDArray[np.float32]:
    """Hash features for the linear and retrieval attacks: histograms pooled 2×2, flattened."""
    n, c, h, w = x.shape
    if h >= 32 and w >= 32 and h % 2 == 0 and w % 2 == 0:
        x = x.reshape(n, c, h // 2, 2, w // 2, 2).astype(np.float32).mean(axis=(3, 5))
    return x.reshape(n, -1).astype(np.float32)


def flat_scaler(x_train: NDArray[np.uint8]) -> Callable[[NDArray[np.uint8]], NDArray[np.float32]]:
    """Pooled, flattened hash features (:func:`_flat`) z-scored with the training set's statistics."""
    f = _flat(x_train)
    mu, sd = f.mean(0), np.maximum(f.std(0), 1e-3)

    def scale(x: NDArray[np.uint8]) -> NDArray[np.float32]:
        out: NDArray[np.float32] = (_flat(x) - mu) / sd
        return out

    return scale


def room_interval(values: NDArray[np.float64], rooms: NDArray[Any]) -> dict[str, float]:
    """A 95 % bootstrap interval of the mean of ``values`` that resamples whole rooms."""
    return bootstrap_ci(values, rooms if len(set(rooms.tolist())) > 1 else None).to_json()


def roc_auc(scores: NDArray[np.float64], labels: NDArray[np.bool_]) -> float:
    """Area under the ROC curve: the probability that a positive outscores a negative (ties ½).

    >>> roc_auc(np.array([0.1, 0.4, 0.35, 0.8]), np.array([False, False, True, True]))
    0.75
    """
    labels = np.asarray(labels, dtype=bool)
    n_pos, n_neg = int(labels.sum()), int((~labels).sum())
    if n_pos == 0 or n_neg == 0:
        raise ValueError(
            f"roc_auc: needs both classes; got {n_pos} positives and {n_neg} negatives"
        )
    ranks = average_ranks(scores)
    return float((ranks[labels].sum() - n_pos * (n_pos + 1) / 2) / (n_pos * n_neg))


def paired_auc(with_person: NDArray[np.float64], without_person: NDArray[np.float64]) -> float:
    """Paired AUC: how often a frame with the person outscores the same pose without it (ties ½).

    Pose cannot help here: both frames of a pair share it, so 0.5 means the detector sees
    nothing of the person and 1.0 that it always does.

    >>> paired_auc(np.array([2.0, 1.0, 3.0]), np.array([1.0, 1.0, 4.0]))
    0.5
    """
    a, b = np.asarray(with_person, float), np.asarray(without_person, float)
    if a.shape != b.shape or not len(a):
        raise ValueError(
            f"paired_auc: needs two equal, non-empty score arrays; got {a.shape} and {b.shape}"
        )
    return float(np.mean((a > b) + 0.5 * (a == b)))


def image_scores_per_frame(
    reconstructed: NDArray[np.uint8], originals: NDArray[np.uint8]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """SSIM and PSNR [dB] (scikit-image) of each pair of uint8 images (PSNR capped at 100)."""
    from skimage.metrics import peak_signal_noise_ratio, structural_similarity

    ssim = [
        structural_similarity(o, r, data_range=255)
        for o, r in zip(originals, reconstructed, strict=True)
    ]
    psnr = [
        min(peak_signal_noise_ratio(o, r, data_range=255), 100.0)
        for o, r in zip(originals, reconstructed, strict=True)
    ]
    return np.array(ssim), np.array(psnr)


def image_scores(
    reconstructed: NDArray[np.uint8], originals: NDArray[np.uint8]
) -> tuple[float, float]:
    """Mean SSIM and PSNR [dB] (scikit-image) over pairs of uint8 images."""
    ssim, psnr = image_scores_per_frame(reconstructed, originals)
    return float(np.mean(ssim)), float(np.mean(psnr))


__all__ = [
    "PERMUTED_SPEC",
    "TARGET_SHAPE",
    "THUMBNAIL_SPEC",
    "AttackConfig",
    "AttackDidNotTrain",
    "featurise",
    "flat_scaler",
    "gate",
    "image_scores",
    "image_scores_per_frame",
    "paired_auc",
    "roc_auc",
    "room_interval",
    "targets",
]
