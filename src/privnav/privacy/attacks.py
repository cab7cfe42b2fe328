"""Attacks on hashes: rebuild the frame (inversion) and tell whether a person is in view.

The attacker trains on (hash, frame) pairs of rooms it may use and is scored on rooms it never
saw. Reconstructions are compared at 32×40 pixels (the 120×160 frame area-averaged by 3.75×4):
enough for the layout, the tape, furniture and a person's legs, and small enough to train
dozens of attacks on two CPU cores. SSIM and PSNR are scikit-image's.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import TypeVar

import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from privnav.hashes import ImageHash, RawImage, make_hash

TARGET_SHAPE = (32, 40)
"""(height, width) at which reconstructions are scored."""
THUMBNAIL_SPEC = "none:height=16,width=16"
"""The non-private control: a 16×16 thumbnail of the frame, put through the same attacks."""


def featurise(
    image_hash: ImageHash | str, frames: NDArray[np.uint8], batch: int = 256
) -> NDArray[np.uint8]:
    """The attacker's input: ``encode`` of every frame, uint8 ``(N, C, H', W')``."""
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


class Inverter(nn.Module):
    """Hash → grey image ``(1, 32, 40)`` in [0, 1], as the training mean image plus a correction.

    The last layer starts near zero, so an untrained attack predicts the mean image (the
    no-information baseline) and training can only move it towards what the input reveals.
    """

    def __init__(self, channels: int, size: int, mean_image: torch.Tensor) -> None:
        super().__init__()
        self.register_buffer("mean_image", mean_image.reshape(1, 1, *TARGET_SHAPE))
        self.encoder = Encoder(channels, size)
        self.project = nn.Sequential(nn.Linear(256, 16 * 8 * 10), nn.ReLU())
        last = nn.Conv2d(8, 1, 3, padding=1, bias=False)
        nn.init.normal_(last.weight, std=1e-3)  # near the mean image, but gradients flow
        self.decode = nn.Sequential(
            nn.ConvTranspose2d(16, 8, 4, stride=2, padding=1),
            nn.ReLU(),
            nn.ConvTranspose2d(8, 8, 4, stride=2, padding=1),
            nn.ReLU(),
            last,
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        correction = self.decode(self.project(self.encoder(x)).view(-1, 16, 8, 10))
        out: torch.Tensor = (self.mean_image + correction).clamp(0.0, 1.0)
        return out


class Detector(nn.Module):
    """Hash → logit of "a person is in view"."""

    def __init__(self, channels: int, size: int) -> None:
        super().__init__()
        self.encoder = Encoder(channels, size)
        self.head = nn.Linear(256, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        out: torch.Tensor = self.head(self.encoder(x)).squeeze(1)
        return out


@dataclasses.dataclass(frozen=True)
class AttackConfig:
    """Training budget of every attack model."""

    epochs: int = 12
    batch_size: int = 32
    """Small batches: with 64 the attacks took too few steps to leave the mean image (measured:
    thumbnail SSIM 0.47 vs 0.58 with 32, 600 training frames, 15 epochs)."""
    learning_rate: float = 2e-3
    detector_epochs: int = 8


def _as_float(x: NDArray[np.uint8]) -> torch.Tensor:
    return torch.from_numpy(x).float().div_(255.0)


ModuleT = TypeVar("ModuleT", bound=nn.Module)


def _fit(
    model: ModuleT,
    loss_fn: Callable[[torch.Tensor, torch.Tensor], torch.Tensor],
    x: NDArray[np.uint8],
    y: torch.Tensor,
    x_val: NDArray[np.uint8],
    y_val: torch.Tensor,
    epochs: int,
    config: AttackConfig,
    seed: int,
) -> ModuleT:
    """Adam on minibatches; keeps the weights with the lowest validation loss."""
    generator = torch.Generator().manual_seed(seed)
    optimiser = torch.optim.Adam(model.parameters(), lr=config.learning_rate)
    best_loss, best_state = float("inf"), None
    for _ in range(epochs):
        model.train()
        order = torch.randperm(len(x), generator=generator).numpy()
        for start in range(0, len(x), config.batch_size):
            idx = order[start : start + config.batch_size]
            optimiser.zero_grad()
            loss = loss_fn(model(_as_float(x[idx])), y[idx])
            loss.backward()
            optimiser.step()
        model.eval()
        with torch.no_grad():
            val_loss = float(
                sum(
                    loss_fn(model(_as_float(x_val[i : i + 512])), y_val[i : i + 512]).item()
                    * len(x_val[i : i + 512])
                    for i in range(0, len(x_val), 512)
                )
                / len(x_val)
            )
        if val_loss < best_loss:
            best_loss = val_loss
            best_state = {k: v.clone() for k, v in model.state_dict().items()}
    if best_state is not None:
        model.load_state_dict(best_state)
    model.eval()
    return model


def train_inverter(
    x: NDArray[np.uint8],
    y: NDArray[np.uint8],
    x_val: NDArray[np.uint8],
    y_val: NDArray[np.uint8],
    seed: int,
    config: AttackConfig,
) -> Inverter:
    """Train the inversion attack on inputs ``x`` and 32×40 targets ``y`` (uint8)."""
    torch.manual_seed(seed)
    target = torch.from_numpy(y).float().div_(255.0).unsqueeze(1)
    model = Inverter(x.shape[1], min(x.shape[2:]), target.mean(dim=0))
    target_val = torch.from_numpy(y_val).float().div_(255.0).unsqueeze(1)
    fitted = _fit(
        model, nn.functional.mse_loss, x, target, x_val, target_val, config.epochs, config, seed
    )
    return fitted


def reconstruct(model: Inverter, x: NDArray[np.uint8]) -> NDArray[np.uint8]:
    """uint8 ``(N, 32, 40)`` reconstructions."""
    with torch.no_grad():
        out = torch.cat([model(_as_float(x[i : i + 512])) for i in range(0, len(x), 512)])
    return np.clip(np.rint(out.squeeze(1).numpy() * 255.0), 0, 255).astype(np.uint8)


def train_detector(
    x: NDArray[np.uint8],
    labels: NDArray[np.bool_],
    x_val: NDArray[np.uint8],
    labels_val: NDArray[np.bool_],
    seed: int,
    config: AttackConfig,
) -> Detector:
    """Train the content attack: logistic output for "a person is in view"."""
    torch.manual_seed(seed)
    model = Detector(x.shape[1], min(x.shape[2:]))
    y = torch.from_numpy(labels.astype(np.float32))
    y_val = torch.from_numpy(labels_val.astype(np.float32))
    loss = nn.functional.binary_cross_entropy_with_logits
    fitted = _fit(model, loss, x, y, x_val, y_val, config.detector_epochs, config, seed)
    return fitted


def detector_scores(model: Detector, x: NDArray[np.uint8]) -> NDArray[np.float64]:
    with torch.no_grad():
        return (
            torch.cat([model(_as_float(x[i : i + 512])) for i in range(0, len(x), 512)])
            .double()
            .numpy()
        )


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


def image_scores(
    reconstructed: NDArray[np.uint8], originals: NDArray[np.uint8]
) -> tuple[float, float]:
    """Mean SSIM and PSNR [dB] (scikit-image) over pairs of uint8 images."""
    from skimage.metrics import peak_signal_noise_ratio, structural_similarity

    ssim = [
        structural_similarity(o, r, data_range=255)
        for o, r in zip(originals, reconstructed, strict=True)
    ]
    psnr = [
        min(peak_signal_noise_ratio(o, r, data_range=255), 100.0)
        for o, r in zip(originals, reconstructed, strict=True)
    ]
    return float(np.mean(ssim)), float(np.mean(psnr))
