"""CNN feature extractors for SB3 policies, by name (``TrainConfig.features``), and the
``policy_kwargs`` that name one.

* ``nature``: SB3's NatureCNN (Mnih et al. 2015), its convolutions in channels-last memory
  (:class:`ChannelsLastNatureCNN`: the same network, faster on CPU); needs inputs of at least
  36×36.
* ``cifar``: the thesis's network, the PyTorch CIFAR-10 tutorial CNN (conv 5×5 ×6, pool, conv
  5×5 ×16, pool, fc 120, fc 84), adapted to any channel count and any size down to 4×4: inputs
  under 16 pixels a side get "same" padding, so 16×16 hashes (bin 16) and smaller still fit.
* ``hist``: a network for (min, max) histograms and small grids of them: 3×3 kernels (a cell's
  neighbours are the next bins, not the next pixels), stride 2 from 32 bins up, many channels
  read together in the first layer, and an adaptive max-pool to 4×4 that keeps where in the
  histogram the mass is for any side from 4 to 64.
* ``cells``: for a hash on a grid of cells (``grid_rows × grid_cols``), a CNN that reads every
  cell with the same small network and then convolves across the grid, as a CNN on a frame
  shares its weights across pixels: a lane's tape in one column looks to it as it does in the
  next. The others fuse every cell's channels in their first layer, so each cell is learned on
  its own.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from numpy.typing import NDArray
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, NatureCNN
from torch import nn
from torch.optim.optimizer import register_optimizer_step_post_hook

NATURE_MIN_SIZE = 36

_optimiser_steps = [0]
"""Every torch optimiser's steps in this process, counted by a step hook. Some optimisers
(PyTorch's fused Adam) update a weight without moving its version counter, so the cells'
cached first-layer table is keyed on both."""


def _count_step(optimiser: Any, args: Any, kwargs: Any) -> None:
    _optimiser_steps[0] += 1


register_optimizer_step_post_hook(_count_step)


class ChannelsLastNatureCNN(NatureCNN):
    """SB3's :class:`NatureCNN`, the same layers, initial weights and outputs, its convolutions
    run in channels-last memory.

    oneDNN, PyTorch's CPU convolution library, is slow at NatureCNN's first layer (8×8 stride 4
    over one or two input channels) in the default layout: on a minibatch of 64 one-channel
    64×64 hashes that layer's forward and backward took 24 ms, and 6.5 ms channels-last; the
    whole network 66 and 48 ms (one thread; ``benchmarks/train.py`` gives the training's rate).
    Outputs and gradients equal NatureCNN's to float rounding (tested), and a state dict loads
    into either class.

    The first forward moves the convolution weights to channels-last in place (the same
    ``Parameter`` objects, so an optimiser made before still holds them): SB3 initialises the
    weights after building the extractor, and its orthogonal init needs the default layout.
    """

    def __init__(
        self,
        observation_space: spaces.Box,
        features_dim: int = 512,
        normalized_image: bool = False,
    ) -> None:
        super().__init__(observation_space, features_dim, normalized_image)
        self._weights_channels_last = False

    def _move_weights(self) -> None:
        with torch.inference_mode(False), torch.no_grad():
            for param in self.cnn.parameters():
                if param.dim() == 4:  # `to`, not `contiguous`: a one-channel weight is both
                    # layouts at once, and only `to` gives it the strides that pick oneDNN's path
                    param.data = param.data.to(memory_format=torch.channels_last)
        self._weights_channels_last = True

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        if not self._weights_channels_last:
            self._move_weights()
        return self.linear(self.cnn(observations.contiguous(memory_format=torch.channels_last)))


class CifarCNN(BaseFeaturesExtractor):
    """The PyTorch CIFAR-10 tutorial network as a feature extractor (84 features).

    Args:
        observation_space: a channel-first image ``Box`` ``(C, H, W)``.
        features_dim: width of the last layer (84 in the tutorial).
    """

    def __init__(self, observation_space: spaces.Box, features_dim: int = 84) -> None:
        super().__init__(observation_space, features_dim)
        channels, height, width = observation_space.shape
        if min(height, width) < 4:
            raise ValueError(f"CifarCNN: inputs must be at least 4x4; got {height}x{width}")
        padding = 0 if min(height, width) >= 16 else 2
        self.cnn = nn.Sequential(
            nn.Conv2d(channels, 6, 5, padding=padding),
            nn.ReLU(),
            nn.MaxPool2d(2, 2),
            nn.Conv2d(6, 16, 5, padding=padding),
            nn.ReLU(),
            nn.MaxPool2d(2, 2),
            nn.Flatten(),
        )
        with torch.no_grad():
            n_flat = self.cnn(torch.zeros(1, channels, height, width)).shape[1]
        self.head = nn.Sequential(
            nn.Linear(n_flat, 120), nn.ReLU(), nn.Linear(120, features_dim), nn.ReLU()
        )

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        return self.head(self.cnn(observations))


class HistogramCNN(BaseFeaturesExtractor):
    """A feature extractor for histogram hashes, any side from 4 to 64 bins (256 features).

    conv 3×3 ×32 (stride 2 when the side is >= 32), conv 3×3 ×64 stride 2, conv 3×3 ×64,
    adaptive max-pool 4×4, fc 256. Measured against NatureCNN's 8×8 stride-4 first layer, which
    blurs a 64-bin histogram into 15 cells at once.

    Args:
        observation_space: a channel-first ``Box`` ``(C, L, L)``.
        features_dim: width of the last layer.
    """

    def __init__(self, observation_space: spaces.Box, features_dim: int = 256) -> None:
        super().__init__(observation_space, features_dim)
        channels, height, width = observation_space.shape
        if min(height, width) < 4:
            raise ValueError(f"HistogramCNN: inputs must be at least 4x4; got {height}x{width}")
        first_stride = 2 if min(height, width) >= 32 else 1
        self.cnn = nn.Sequential(
            nn.Conv2d(channels, 32, 3, stride=first_stride, padding=1),
            nn.ReLU(),
            nn.Conv2d(32, 64, 3, stride=2, padding=1),
            nn.ReLU(),
            nn.Conv2d(64, 64, 3, padding=1),
            nn.ReLU(),
            nn.AdaptiveMaxPool2d(4),
            nn.Flatten(),
        )
        self.head = nn.Sequential(nn.Linear(64 * 4 * 4, features_dim), nn.ReLU())

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        return self.head(self.cnn(observations))


class CellGridCNN(BaseFeaturesExtractor):
    """A feature extractor for a hash on a grid of cells (256 features): one network shared by
    every cell, then convolutions across the grid.

    Each cell's histograms (its colour planes and feature kinds, ``L × L`` bins each, flattened)
    go through the same two layers, 64 and ``cell_dim`` wide (1×1 convolutions over the grid);
    the cells' features, on their ``rows × cols`` grid, through conv 3×3 ×32 twice (padded, so
    the grid keeps its size) and fc 256 on the whole grid, which keeps where each cell is. It
    costs about what ``cifar`` does (one thread, minibatches of 64, the colour hash's 3 × 7 grid:
    a forward and backward pass in ~0.9x cifar's time).

    Args:
        observation_space: a channel-first ``Box`` ``(C, L, L)``, channel
            ``((plane * rows + row) * cols + col) * kinds + kind`` (a grid hash's order,
            :func:`privnav.hashes.symmetry.cell_layout`; frames stacked along the channels count
            as more planes).
        layout: ``(planes, rows, cols, kinds)``; their product must be ``C``.
        features_dim: width of the last layer.
        cell_dim: features per cell.
    """

    def __init__(
        self,
        observation_space: spaces.Box,
        layout: tuple[int, int, int, int],
        features_dim: int = 256,
        cell_dim: int = 32,
    ) -> None:
        super().__init__(observation_space, features_dim)
        channels, height, width = observation_space.shape
        planes, rows, cols, kinds = (int(n) for n in layout)
        if min(planes, rows, cols, kinds) < 1 or planes * rows * cols * kinds != channels:
            raise ValueError(
                f"CellGridCNN: layout (planes, rows, cols, kinds) must multiply to the "
                f"observation's {channels} channels; got layout={tuple(layout)!r}"
            )
        self.layout = (planes, rows, cols, kinds)
        self.cell = nn.Sequential(
            nn.Conv2d(planes * kinds * height * width, 64, 1),
            nn.ReLU(),
            nn.Conv2d(64, cell_dim, 1),
            nn.ReLU(),
        )
        self.grid = nn.Sequential(
            nn.Conv2d(cell_dim, 32, 3, padding=1),
            nn.ReLU(),
            nn.Conv2d(32, 32, 3, padding=1),
            nn.ReLU(),
            nn.Flatten(),
        )
        self.head = nn.Sequential(nn.Linear(32 * rows * cols, features_dim), nn.ReLU())

    def cell_inputs(self, observations: torch.Tensor) -> torch.Tensor:
        """``(B, C, L, L)`` observations on the grid of cells: ``(B, planes * kinds * L * L,
        rows, cols)``, each cell's histograms along the channels at its place."""
        planes, rows, cols, kinds = self.layout
        batch, _, height, width = observations.shape
        cells = observations.reshape(batch, planes, rows, cols, kinds, height, width)
        return cells.permute(0, 1, 4, 5, 6, 2, 3).reshape(batch, -1, rows, cols)

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        return self.head(self.grid(self.cell(self.cell_inputs(observations))))

    def _bag_tables(self, height: int, width: int) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """For every flat index into a ``(C, L, L)`` observation: its cell (``row * cols +
        col``) and its channel among :meth:`cell_inputs`' (cached)."""
        key = (height, width)
        if getattr(self, "_tables_key", None) != key:
            planes, rows, cols, kinds = self.layout
            channel, i, j = np.unravel_index(
                np.arange(planes * rows * cols * kinds * height * width),
                (planes * rows * cols * kinds, height, width),
            )
            plane, row, col, kind = np.unravel_index(channel, (planes, rows, cols, kinds))
            self._tables = (
                (row * cols + col).astype(np.int64),
                (((plane * kinds + kind) * height + i) * width + j).astype(np.int64),
            )
            self._tables_key = key
        return self._tables

    def forward_sparse(
        self, counts: NDArray[np.int64], flat: NDArray[Any], values: torch.Tensor
    ) -> torch.Tensor:
        """:meth:`forward` of observations given by their non-zero entries alone: row ``b`` has
        ``counts[b]`` of them, each a flat index into ``(C, L, L)`` and a value (``values``,
        as :meth:`forward`'s input would hold it). The cells' first layer, a 1x1 convolution
        over ~6,000 channels that are ~99 % zeros in a hash, becomes a sum of the weights of
        the non-zero ones (:class:`_BagSum`): the same result (to float rounding) and the same
        gradients, without making the dense rows."""
        _, rows, cols, _ = self.layout
        _, height, width = self._observation_space.shape  # type: ignore[misc]
        cell_of, channel_of = self._bag_tables(height, width)
        flat = np.asarray(flat, np.int64)
        n_cells = rows * cols
        bags = np.repeat(np.arange(len(counts)) * n_cells, counts) + cell_of[flat]
        order = _stable_order(bags, len(counts) * n_cells)
        first: nn.Conv2d = self.cell[0]  # type: ignore[assignment]
        summed = _BagSum.apply(
            self._first_table(first.weight),
            torch.as_tensor(channel_of[flat][order]),
            torch.as_tensor(bags[order]),
            len(counts) * n_cells,
            values[torch.as_tensor(order)],
        )
        if first.bias is not None:
            summed = summed + first.bias
        hidden = summed.view(len(counts), rows, cols, -1).permute(0, 3, 1, 2)
        return self.head(self.grid(self.cell[1:](hidden)))

    def _first_table(self, weight: torch.Tensor) -> torch.Tensor:
        """The cells' first-layer weight as a ``(channels, out)`` table: a view of the weight
        while gradients flow; without them (driving) a contiguous copy, kept until the weight
        changes (its version counter moves with a load or an in-place edit, the optimisers' step
        count with every step, fused or not), since looking up
        rows of the transposed view strides through memory (0.95 against ~0.1 ms for the
        recipe's two hashes)."""
        if torch.is_grad_enabled() and weight.requires_grad:
            return weight.view(weight.shape[0], -1).t()
        key = (weight.data_ptr(), weight._version, _optimiser_steps[0])
        if getattr(self, "_table_key", None) != key:
            self._table = weight.detach().view(weight.shape[0], -1).t().contiguous()
            self._table_key = key
        return self._table


def _stable_order(keys: NDArray[np.int64], bound: int) -> NDArray[np.int64]:
    """``np.argsort(keys, kind="stable")`` for keys in ``[0, bound)``: as 16-bit keys where they
    fit, which numpy sorts by radix (~10x faster than its int64 merge sort for a minibatch)."""
    if bound <= np.iinfo(np.int16).max:
        return np.argsort(keys.astype(np.int16), kind="stable")
    return np.argsort(keys, kind="stable")


def _bag_offsets(bag_of: NDArray[np.int64], n_bags: int) -> NDArray[np.int64]:
    """Where each of ``n_bags`` bags starts in entries sorted by bag."""
    counts = np.bincount(bag_of, minlength=n_bags)
    return np.cumsum(counts) - counts


class _BagSum(torch.autograd.Function):
    """``out[b] = sum of weights[e] * table[index[e]]`` over the entries ``e`` of bag ``b``
    (entries sorted by bag), differentiable in ``table``: the first layer of
    :class:`CellGridCNN` on a hash's non-zero bins.

    ``nn.functional.embedding_bag`` computes it, but on the first layer's weight as it lies (a
    transposed view, every looked-up row strided) it took 66 ms for a minibatch of 256
    colour-grid hashes, and its backward about as long again; so the table is made contiguous
    once there are more entries than half its rows (4.4 ms in all, the copy included), and the
    backward is the same sum transposed: the output's gradient rows summed into the table's
    rows, by ``embedding_bag`` again (one thread, 2026-12-24)."""

    @staticmethod
    def forward(
        ctx: Any,
        table: torch.Tensor,
        index: torch.Tensor,
        bag_of: torch.Tensor,
        n_bags: int,
        weights: torch.Tensor,
    ) -> torch.Tensor:
        if len(index) > table.shape[0] // 2:
            table = table.contiguous()
        offsets = torch.as_tensor(_bag_offsets(bag_of.numpy(), n_bags))
        ctx.save_for_backward(index, bag_of, weights)
        ctx.n_rows = table.shape[0]
        return nn.functional.embedding_bag(
            index, table, offsets, mode="sum", per_sample_weights=weights
        )

    @staticmethod
    def backward(ctx: Any, grad: torch.Tensor) -> tuple[torch.Tensor | None, ...]:
        if not ctx.needs_input_grad[0]:
            return None, None, None, None, None
        index, bag_of, weights = ctx.saved_tensors
        order = torch.as_tensor(_stable_order(index.numpy(), ctx.n_rows))
        offsets = torch.as_tensor(_bag_offsets(index.numpy(), ctx.n_rows))
        grad_table = nn.functional.embedding_bag(
            bag_of[order], grad.contiguous(), offsets, mode="sum", per_sample_weights=weights[order]
        )
        return grad_table, None, None, None, None


FEATURE_EXTRACTORS: dict[str, type[BaseFeaturesExtractor]] = {
    "nature": ChannelsLastNatureCNN,
    "cifar": CifarCNN,
    "hist": HistogramCNN,
    "cells": CellGridCNN,
}


def policy_kwargs(
    features: str,
    observation_space: spaces.Space[Any],
    layout: tuple[int, int, int, int] | None = None,
) -> dict[str, Any]:
    """``policy_kwargs`` for SB3's ``CnnPolicy`` with the named feature extractor.

    ``layout`` is the hash's ``(planes, rows, cols, kinds)``, which ``cells`` needs (and the
    others ignore).

    Raises:
        ValueError: an unknown name (lists the valid ones), NatureCNN on inputs under 36×36, or
            ``cells`` without a layout.
    """
    if features not in FEATURE_EXTRACTORS:
        raise ValueError(
            f"unknown features {features!r}; valid feature extractors: {', '.join(FEATURE_EXTRACTORS)}"
        )
    shape = getattr(observation_space, "shape", None)
    if features == "nature" and shape is not None and min(shape[1:]) < NATURE_MIN_SIZE:
        raise ValueError(
            f"features='nature' (NatureCNN) needs inputs of at least {NATURE_MIN_SIZE}x{NATURE_MIN_SIZE}; "
            f"the observation is {shape[1]}x{shape[2]}: use features='cifar'"
        )
    if features == "cells":
        if layout is None:
            raise ValueError(
                "features='cells' (CellGridCNN) needs a hash on a grid of cells (patch, hline, "
                "vline, hvline); got layout=None"
            )
        return {
            "features_extractor_class": CellGridCNN,
            "features_extractor_kwargs": {"layout": tuple(int(n) for n in layout)},
        }
    return {"features_extractor_class": FEATURE_EXTRACTORS[features]}
