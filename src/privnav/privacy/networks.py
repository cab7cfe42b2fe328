"""The attackers' networks (torch) and how they are fitted: one encoder for every input, decoders
and a classifier head on it, Adam with a cosine schedule that keeps the best validation weights.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from privnav.hashes.histogram import grid_slices
from privnav.privacy.protocol import TARGET_SHAPE, AttackConfig

ModuleT = TypeVar("ModuleT", bound=nn.Module)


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

    ``cells`` are the regions (grid cells) in channel order, as slices of the 32×40 target
    (:func:`target_cells`): ``regions=2`` halves, ``regions=4`` quadrants, or any grid over a
    band of rows. One shared encoder reads each region's channels, and a per-region linear
    decoder writes that region's patch; target pixels outside every cell (rows outside a band)
    stay the mean image's.
    """

    mean_image: torch.Tensor

    def __init__(
        self,
        channels: int,
        size: int,
        cells: list[tuple[slice, slice]],
        mean_image: torch.Tensor,
    ) -> None:
        super().__init__()
        n = len(cells)
        if n < 2 or channels % n:
            raise ValueError(
                f"RegionInverter: needs >= 2 regions that divide the channels; got {n} regions "
                f"for {channels} channels"
            )
        if any(r.stop <= r.start or c.stop <= c.start for r, c in cells):
            raise ValueError(f"RegionInverter: a region has no target pixels; cells {cells}")
        self.cells = cells
        self.register_buffer("mean_image", mean_image.reshape(1, 1, *TARGET_SHAPE))
        self.encoder = Encoder(channels // n, size)
        self.decoders = nn.ModuleList(
            nn.Sequential(
                nn.Linear(256, 256),
                nn.ReLU(),
                nn.Linear(256, (r.stop - r.start) * (c.stop - c.start)),
            )
            for r, c in cells
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        b, c, h, w = x.shape
        n = len(self.cells)
        per = self.encoder(x.reshape(b * n, c // n, h, w)).view(b, n, -1)
        out = self.mean_image.expand(b, 1, *TARGET_SHAPE).clone()
        for i, ((rows, cols), decode) in enumerate(zip(self.cells, self.decoders, strict=True)):
            patch = decode(per[:, i]).view(b, 1, rows.stop - rows.start, cols.stop - cols.start)
            out[:, :, rows, cols] = out[:, :, rows, cols] + patch
        return out


def target_cells(
    grid: tuple[int, int], band_pct: tuple[int, int] = (0, 100)
) -> list[tuple[slice, slice]]:
    """A hash's region grid (and row band) as slices of the 32×40 target, in channel order."""
    return grid_slices(*TARGET_SHAPE, *grid, *band_pct)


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


def batches(n: int, size: int, generator: torch.Generator | None = None) -> list[torch.Tensor]:
    order = torch.randperm(n, generator=generator) if generator is not None else torch.arange(n)
    return [order[i : i + size] for i in range(0, n, size)]


def mean_loss(
    model: nn.Module,
    loss_fn: Callable[[torch.Tensor, torch.Tensor], torch.Tensor],
    x: torch.Tensor,
    y: torch.Tensor,
) -> float:
    model.eval()
    with torch.no_grad():
        total = sum(float(loss_fn(model(x[i]), y[i])) * len(i) for i in batches(len(x), 512))
    return total / len(x)


def fit(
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
    best_loss = mean_loss(model, loss_fn, x_val, y_val)
    best_state = {k: v.clone() for k, v in model.state_dict().items()}
    for _ in range(epochs):
        model.train()
        for idx in batches(len(x), config.batch_size, generator):
            optimiser.zero_grad()
            loss = loss_fn(model(x[idx]), y[idx])
            loss.backward()
            optimiser.step()
            schedule.step()
        val_loss = mean_loss(model, loss_fn, x_val, y_val)
        if val_loss < best_loss:
            best_loss = val_loss
            best_state = {k: v.clone() for k, v in model.state_dict().items()}
    model.load_state_dict(best_state)
    model.eval()
    return model


__all__ = [
    "Classifier",
    "Encoder",
    "Inverter",
    "RegionInverter",
    "Standardiser",
    "batches",
    "fit",
    "mean_loss",
]
