"""Attacks on hashes: rebuild the frame (inversion) and tell whether a person is in view.

The attacker trains on (hash, frame) pairs of rooms it may use and is scored on rooms it never
saw. Reconstructions are compared at 32×40 pixels (the 120×160 frame area-averaged by 3.75×4):
enough for the layout, the tape, furniture and a person's legs, and small enough to train
dozens of attacks on two CPU cores. SSIM and PSNR are scikit-image's.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from privnav.hashes import ImageHash, RawImage, make_hash

TARGET_SHAPE = (32, 40)
"""(height, width) at which reconstructions are scored."""
ModuleT = TypeVar("ModuleT", bound=nn.Module)

THUMBNAIL_SPEC = "none:height=16,width=16"
"""The non-private control: a 16×16 thumbnail of the frame, put through the same attacks."""
PERMUTED_SPEC = "permuted-thumbnail"
"""A second control: the thumbnail's 256 pixels in a fixed random order. Positions are scrambled
but every value is kept, so an attack that learns the order rebuilds the frame."""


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


class Encoder(nn.Module):
    """Any ``(C, H, W)`` input (a 64×64 histogram or a 16×16 thumbnail) → 256 features.

    Inputs of 32 pixels a side or more are first pooled 4×4 by a strided convolution: the
    attack's cost is then the same for every hash (measured: 4× cheaper than a first layer at
    full resolution, which would not fit the 30-minute budget of the whole table).
    """

    def __init__(self, channels: int, size: int) -> None:
        super().__init__()
        first = (
            nn.Conv2d(channels, 16, 4, stride=4)
            if size >= 32
            else nn.Conv2d(channels, 16, 3, padding=1)
        )
        self.net = nn.Sequential(
            first,
            nn.ReLU(),
            nn.AdaptiveAvgPool2d(16),
            nn.Conv2d(16, 32, 3, stride=2, padding=1),
            nn.ReLU(),
            nn.Conv2d(32, 32, 3, stride=2, padding=1),
            nn.ReLU(),
            nn.Flatten(),
            nn.Linear(32 * 4 * 4, 256),
            nn.ReLU(),
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        out: torch.Tensor = self.net(x)
        return out


class Standardiser:
    """Z-scores each input element with the training set's mean and spread (spread floor 1e-3 of
    the range, so elements that never vary stay 0 rather than blow up)."""

    def __init__(self, x_train: NDArray[np.uint8]) -> None:
        data = x_train.astype(np.float32)
        self.mean = data.mean(axis=0)
        self.std = np.maximum(data.std(axis=0), 0.255)

    def __call__(self, x: NDArray[np.uint8]) -> torch.Tensor:
        return torch.from_numpy((x.astype(np.float32) - self.mean) / self.std)


class Inverter(nn.Module):
    """Hash → grey image ``(1, 32, 40)`` in [0, 1]: the training mean image plus a learned residual.

    Standard parts throughout: z-scored inputs, a decoder whose last layer has a bias, no
    activation in front of the output (the 0.1 decoder's ReLU + bias-free last layer died and
    returned the mean image for every hash). Output clipping happens only at inference.
    """

    mean_image: torch.Tensor

    def __init__(self, channels: int, size: int, mean_image: torch.Tensor) -> None:
        super().__init__()
        self.register_buffer("mean_image", mean_image.reshape(1, 1, *TARGET_SHAPE))
        self.encoder = Encoder(channels, size)
        self.project = nn.Sequential(nn.Linear(256, 16 * 8 * 10), nn.ReLU())
        self.decode = nn.Sequential(
            nn.ConvTranspose2d(16, 16, 4, stride=2, padding=1),
            nn.ReLU(),
            nn.ConvTranspose2d(16, 8, 4, stride=2, padding=1),
            nn.ReLU(),
            nn.Conv2d(8, 1, 3, padding=1),
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        residual = self.decode(self.project(self.encoder(x)).view(-1, 16, 8, 10))
        out: torch.Tensor = self.mean_image + residual
        return out


class RegionInverter(nn.Module):
    """A decoder that knows the hash's regions: each region's channels rebuild that region only.

    ``regions=2`` hashes split the frame into left and right halves, ``regions=4`` into
    quadrants (channels region-major); one shared encoder reads each region's channels, and a
    per-region linear decoder writes that region's patch of the 32×40 target.
    """

    mean_image: torch.Tensor

    def __init__(self, channels: int, size: int, regions: int, mean_image: torch.Tensor) -> None:
        super().__init__()
        if regions not in (2, 4) or channels % regions:
            raise ValueError(
                f"RegionInverter: regions must be 2 or 4 and divide channels; got {regions}, {channels}"
            )
        self.regions = regions
        self.register_buffer("mean_image", mean_image.reshape(1, 1, *TARGET_SHAPE))
        height, width = TARGET_SHAPE
        self.patch = (height, width // 2) if regions == 2 else (height // 2, width // 2)
        self.encoder = Encoder(channels // regions, size)
        self.decoders = nn.ModuleList(
            nn.Sequential(
                nn.Linear(256, 256), nn.ReLU(), nn.Linear(256, self.patch[0] * self.patch[1])
            )
            for _ in range(regions)
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        b, c, h, w = x.shape
        per = self.encoder(x.view(b * self.regions, c // self.regions, h, w)).view(
            b, self.regions, -1
        )
        patches = [dec(per[:, i]).view(b, 1, *self.patch) for i, dec in enumerate(self.decoders)]
        if self.regions == 2:
            residual = torch.cat(patches, dim=3)
        else:
            residual = torch.cat([torch.cat(patches[:2], 3), torch.cat(patches[2:], 3)], 2)
        out: torch.Tensor = self.mean_image + residual
        return out


class Classifier(nn.Module):
    """Hash → logits of ``n_classes`` (1: a single logit, e.g. "a person is in view")."""

    def __init__(self, channels: int, size: int, n_classes: int = 1) -> None:
        super().__init__()
        self.encoder = Encoder(channels, size)
        self.head = nn.Linear(256, n_classes)
        self.n_classes = n_classes

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        out: torch.Tensor = self.head(self.encoder(x))
        return out.squeeze(1) if self.n_classes == 1 else out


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


def _batches(n: int, size: int, generator: torch.Generator | None = None) -> list[torch.Tensor]:
    order = torch.randperm(n, generator=generator) if generator is not None else torch.arange(n)
    return [order[i : i + size] for i in range(0, n, size)]


def _mean_loss(
    model: nn.Module,
    loss_fn: Callable[[torch.Tensor, torch.Tensor], torch.Tensor],
    x: torch.Tensor,
    y: torch.Tensor,
) -> float:
    model.eval()
    with torch.no_grad():
        total = sum(float(loss_fn(model(x[i]), y[i])) * len(i) for i in _batches(len(x), 512))
    return total / len(x)


def _fit(
    model: ModuleT,
    loss_fn: Callable[[torch.Tensor, torch.Tensor], torch.Tensor],
    x: torch.Tensor,
    y: torch.Tensor,
    x_val: torch.Tensor,
    y_val: torch.Tensor,
    epochs: int,
    config: AttackConfig,
    seed: int,
) -> ModuleT:
    """Adam with a cosine schedule; keeps the weights with the lowest validation loss, the
    untrained start included (so a model that only gets worse is not reported as trained)."""
    generator = torch.Generator().manual_seed(seed)
    optimiser = torch.optim.Adam(model.parameters(), lr=config.learning_rate)
    steps = max(1, epochs * ((len(x) + config.batch_size - 1) // config.batch_size))
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optimiser, steps)
    best_loss = _mean_loss(model, loss_fn, x_val, y_val)
    best_state = {k: v.clone() for k, v in model.state_dict().items()}
    for _ in range(epochs):
        model.train()
        for idx in _batches(len(x), config.batch_size, generator):
            optimiser.zero_grad()
            loss = loss_fn(model(x[idx]), y[idx])
            loss.backward()
            optimiser.step()
            schedule.step()
        val_loss = _mean_loss(model, loss_fn, x_val, y_val)
        if val_loss < best_loss:
            best_loss = val_loss
            best_state = {k: v.clone() for k, v in model.state_dict().items()}
    model.load_state_dict(best_state)
    model.eval()
    return model


def gate(name: str, loss: float, baseline: float, margin: float) -> None:
    """Raise :class:`AttackDidNotTrain` unless ``loss`` beats ``baseline`` by ``margin``.

    >>> gate("ridge", 0.5, 1.0, 0.01)
    >>> gate("ridge", 0.999, 1.0, 0.01)
    Traceback (most recent call last):
    ...
    privnav.privacy.attacks.AttackDidNotTrain: ridge: training loss 0.999 does not beat its baseline 1 by 1% (a failed attack, not a privacy result)
    """
    if not loss < baseline * (1 - margin):
        raise AttackDidNotTrain(
            f"{name}: training loss {loss:.3g} does not beat its baseline {baseline:.3g} by "
            f"{margin:.0%} (a failed attack, not a privacy result)"
        )


def _image_targets(y: NDArray[np.uint8]) -> torch.Tensor:
    return torch.from_numpy(y).float().div_(255.0).unsqueeze(1)


def train_inverter(
    x: NDArray[np.uint8],
    y: NDArray[np.uint8],
    x_val: NDArray[np.uint8],
    y_val: NDArray[np.uint8],
    seed: int,
    config: AttackConfig,
    regions: int = 1,
) -> Callable[[NDArray[np.uint8]], NDArray[np.uint8]]:
    """Train an inversion decoder (region-aware when ``regions`` > 1); returns hash → 32×40 uint8.

    Raises:
        AttackDidNotTrain: its training MSE does not beat the mean image's.
    """
    torch.manual_seed(seed)
    scale = Standardiser(x)
    target, target_val = _image_targets(y), _image_targets(y_val)
    mean = target.mean(dim=0)
    channels, size = x.shape[1], min(x.shape[2:])
    model: nn.Module = (
        RegionInverter(channels, size, regions, mean)
        if regions > 1
        else Inverter(channels, size, mean)
    )
    xt = scale(x)
    model = _fit(
        model,
        nn.functional.mse_loss,
        xt,
        target,
        scale(x_val),
        target_val,
        config.epochs,
        config,
        seed,
    )
    baseline = float(nn.functional.mse_loss(mean.expand_as(target), target))
    gate(
        "region decoder" if regions > 1 else "CNN decoder",
        _mean_loss(model, nn.functional.mse_loss, xt, target),
        baseline,
        config.gate_margin,
    )

    def invert(x_new: NDArray[np.uint8]) -> NDArray[np.uint8]:
        with torch.no_grad():
            xs = scale(x_new)
            out = torch.cat([model(xs[i]) for i in _batches(len(xs), 512)])
        return np.clip(np.rint(out.squeeze(1).numpy() * 255.0), 0, 255).astype(np.uint8)

    return invert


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


RIDGE_ALPHAS = (1e-2, 1e-1, 1.0, 10.0, 100.0, 1e3, 1e4)
"""Ridge strengths tried (relative to the number of features); the best on validation wins."""


def ridge_attack(
    x: NDArray[np.uint8],
    y: NDArray[np.uint8],
    x_val: NDArray[np.uint8],
    y_val: NDArray[np.uint8],
    margin: float = 0.01,
) -> Callable[[NDArray[np.uint8]], NDArray[np.uint8]]:
    """Ridge regression hash → image in closed form (one eigendecomposition, every alpha).

    Raises:
        AttackDidNotTrain: its training MSE does not beat the mean image's.
    """
    scale = flat_scaler(x)
    z = scale(x).astype(np.float64)
    zv = scale(x_val).astype(np.float64)
    target = y.reshape(len(y), -1).astype(np.float64) / 255.0
    mean = target.mean(0)
    residual = target - mean
    n, d = z.shape
    if d <= n:  # primal: (ZᵀZ + a I) W = Zᵀ R
        evals, evecs = np.linalg.eigh(z.T @ z)
        projected = evecs.T @ (z.T @ residual)

        def weights(alpha: float) -> NDArray[np.float64]:
            return evecs @ (projected / (evals + alpha)[:, None])
    else:  # dual: W = Zᵀ (Z Zᵀ + a I)⁻¹ R
        evals, evecs = np.linalg.eigh(z @ z.T)
        projected = evecs.T @ residual

        def weights(alpha: float) -> NDArray[np.float64]:
            return z.T @ (evecs @ (projected / (evals + alpha)[:, None]))

    target_val = y_val.reshape(len(y_val), -1).astype(np.float64) / 255.0
    best = min(
        (float(np.mean((zv @ weights(a * d) + mean - target_val) ** 2)), a) for a in RIDGE_ALPHAS
    )
    w = weights(best[1] * d)
    train_mse = float(np.mean((z @ w + mean - target) ** 2))
    gate("ridge", train_mse, float(np.mean(residual**2)), margin)

    def invert(x_new: NDArray[np.uint8]) -> NDArray[np.uint8]:
        zn = scale(x_new).astype(np.float64)
        out = (zn @ w + mean).reshape(len(x_new), *TARGET_SHAPE)
        return np.clip(np.rint(out * 255.0), 0, 255).astype(np.uint8)

    return invert


KNN_KS = (1, 5, 20)


def _cosine_neighbours(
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
        return target[_cosine_neighbours(query, z, k, exclude_self)].mean(axis=1)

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
        near = labels[_cosine_neighbours(query, z, k, exclude_self)]
        return np.stack([(near == c).mean(1) for c in range(n_classes)], axis=1)

    zv = scale(x_val)
    k = max(KNN_KS, key=lambda k: float(np.mean(votes(zv, k).argmax(1) == labels_val)))
    loo_error = float(np.mean(votes(z, k, exclude_self=True).argmax(1) != labels))
    majority_error = 1.0 - float(np.bincount(labels, minlength=n_classes).max() / len(labels))
    gate(f"k-NN reader ({n_classes} classes)", loo_error, majority_error, margin)
    return lambda x_new: votes(scale(x_new), k)


def train_classifier(
    x: NDArray[np.uint8],
    labels: NDArray[np.integer[Any]] | NDArray[np.bool_],
    x_val: NDArray[np.uint8],
    labels_val: NDArray[np.integer[Any]] | NDArray[np.bool_],
    seed: int,
    config: AttackConfig,
    n_classes: int = 1,
) -> Callable[[NDArray[np.uint8]], NDArray[np.float64]]:
    """A CNN classifier on hashes; returns hash → scores (logits ``(N,)`` or ``(N, n_classes)``).

    Raises:
        AttackDidNotTrain: its training loss does not beat predicting the class frequencies.
    """
    torch.manual_seed(seed)
    scale = Standardiser(x)
    model = Classifier(x.shape[1], min(x.shape[2:]), n_classes)
    if n_classes == 1:
        y = torch.from_numpy(np.asarray(labels, np.float32))
        y_val = torch.from_numpy(np.asarray(labels_val, np.float32))
        loss_fn: Callable[[torch.Tensor, torch.Tensor], torch.Tensor] = (
            nn.functional.binary_cross_entropy_with_logits
        )
        p = float(y.mean().clamp(1e-6, 1 - 1e-6))
        baseline = -(p * np.log(p) + (1 - p) * np.log(1 - p))
    else:
        y = torch.from_numpy(np.asarray(labels, np.int64))
        y_val = torch.from_numpy(np.asarray(labels_val, np.int64))
        loss_fn = nn.functional.cross_entropy
        freq = np.bincount(y.numpy(), minlength=n_classes) / len(y)
        baseline = float(-np.sum(freq[freq > 0] * np.log(freq[freq > 0])))
    xt = scale(x)
    model = _fit(model, loss_fn, xt, y, scale(x_val), y_val, config.detector_epochs, config, seed)
    gate(
        f"classifier ({n_classes} classes)",
        _mean_loss(model, loss_fn, xt, y),
        baseline,
        config.gate_margin,
    )

    def scores(x_new: NDArray[np.uint8]) -> NDArray[np.float64]:
        with torch.no_grad():
            xs = scale(x_new)
            return torch.cat([model(xs[i]) for i in _batches(len(xs), 512)]).double().numpy()

    return scores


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
    order = np.argsort(scores, kind="mergesort")
    ranks = np.empty(len(scores))
    sorted_scores = np.asarray(scores)[order]
    # average ranks over ties
    start = 0
    for end in range(1, len(scores) + 1):
        if end == len(scores) or sorted_scores[end] != sorted_scores[start]:
            ranks[order[start:end]] = 0.5 * (start + end - 1) + 1
            start = end
    return float((ranks[labels].sum() - n_pos * (n_pos + 1) / 2) / (n_pos * n_neg))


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


def pose_baseline_scores(
    features: NDArray[np.float64], labels: NDArray[np.bool_], features_test: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Logistic regression (Newton's method) on pose features alone: what the pose gives away."""
    x = np.c_[np.ones(len(features)), features]
    w = np.zeros(x.shape[1])
    y = labels.astype(float)
    for _ in range(25):
        p = 1 / (1 + np.exp(-x @ w))
        hessian = x.T @ (x * (p * (1 - p))[:, None]) + 1e-6 * np.eye(len(w))
        w -= np.linalg.solve(hessian, x.T @ (p - y))
    result: NDArray[np.float64] = np.c_[np.ones(len(features_test)), features_test] @ w
    return result
