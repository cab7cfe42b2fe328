"""Graph modules for ``privnav export``: a policy's network rewritten for the car, the same
actions for a fraction of the multiplies (torch modules, traced to ONNX)."""

from __future__ import annotations

from typing import Any


def commanded_branch(extractor: Any) -> Any:
    """For a branched :class:`~privnav.training.policies.CommandCNN`: a graph module that runs
    only the commanded branch's two layers (their weights stacked and gathered by the command),
    where the network as trained runs every branch and keeps one. None where not branched."""
    import torch
    from torch import nn

    if not getattr(extractor, "branched", False):
        return None
    heads = list(extractor.heads)

    def stacked(layer: int, name: str) -> torch.Tensor:
        return torch.stack([getattr(head[layer], name).detach().clone() for head in heads])

    class Branch(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            for layer in (0, 2):
                self.register_buffer(f"weight{layer}", stacked(layer, "weight"))
                self.register_buffer(f"bias{layer}", stacked(layer, "bias"))

        def forward(self, features: torch.Tensor, command: torch.Tensor) -> torch.Tensor:
            x = features
            for layer in (0, 2):
                weight = torch.index_select(getattr(self, f"weight{layer}"), 0, command)
                bias = torch.index_select(getattr(self, f"bias{layer}"), 0, command)
                x = torch.relu(torch.bmm(weight, x[:, :, None])[:, :, 0] + bias)
            return x

    return Branch()


def sparse_cells(features: Any) -> Any:
    """For a policy that reads a grid hash cell by cell
    (:class:`~privnav.training.extractors.CellGridCNN`, also inside a command network): its CNN as
    a graph module that sums the cells' first layer over the hash's non-zero bins alone
    (``NonZero``, which the car's pilot feeds from numpy instead,
    :func:`~privnav.deploy.pilot.session_reading_bins`; ``Gather`` and a one-hot ``MatMul``;
    onnxruntime's ``ScatterElements`` with a sum was 5x slower), as training's
    :meth:`~privnav.training.extractors.CellGridCNN.forward_sparse` does. That layer, a 1x1
    convolution over ~6,000 channels a cell that are ~99 % zeros, is nearly all of a dense
    pass's multiplies. None for any other network (it exports as it is).

    ``entries(observation)`` gives the non-zero bins of a uint8 batch (each one's channel, the
    cell sums it goes into and its value as SB3 scales it), once for every policy that reads the
    same hash (their tables are the hash's); ``forward(entries, batch)`` the CNN's features.
    ``forward(entries, batch, cells)`` adds, after the batch's rows, the features of the batch's
    mirror, whose hash holds the same bins in other cells (its cell ``c`` holds the hash's cell
    ``cells[c]``): the first layer's sums are moved there, not made again."""
    import torch
    from torch import nn

    from privnav.training.extractors import CellGridCNN
    from privnav.training.policies import CommandCNN

    cnn = features.cnn if isinstance(features, CommandCNN) else features
    if not isinstance(cnn, CellGridCNN):
        return None
    _, rows, cols, _ = cnn.layout
    _, height, width = cnn._observation_space.shape  # type: ignore[misc]
    cell_of, channel_of = cnn._bag_tables(height, width)
    first: nn.Conv2d = cnn.cell[0]  # type: ignore[assignment]

    class SparseCells(nn.Module):
        cell_of: torch.Tensor
        channel_of: torch.Tensor
        weight: torch.Tensor
        bias: torch.Tensor

        def __init__(self) -> None:
            super().__init__()
            self.rest: Any = cnn.cell[1:]  # type: ignore[index]
            self.grid: Any = cnn.grid
            self.head: Any = cnn.head
            self.register_buffer("cell_of", torch.as_tensor(cell_of))
            self.register_buffer("channel_of", torch.as_tensor(channel_of))
            weight = first.weight.detach().reshape(first.out_channels, -1).t().contiguous()
            self.register_buffer("weight", weight)
            bias = first.bias if first.bias is not None else torch.zeros(first.out_channels)
            self.register_buffer("bias", bias.detach().clone())

        def entries(self, observation: torch.Tensor) -> tuple[torch.Tensor, ...]:
            """The batch's non-zero bins: each one's channel among a cell's inputs, which row
            and cell it sums into (one-hot, a row a (row, cell)) and its value."""
            flat = observation.reshape(observation.shape[0], -1)
            where = torch.nonzero(flat)  # (entries, 2): row, flat index
            row, index = where[:, 0], where[:, 1]
            value = torch.index_select(flat.reshape(-1), 0, row * flat.shape[1] + index)
            channel = torch.index_select(self.channel_of, 0, index)
            bag = row * (rows * cols) + torch.index_select(self.cell_of, 0, index)
            bags = torch.arange(observation.shape[0] * rows * cols, device=bag.device)
            sums = (bag[None, :] == bags[:, None]).float()
            return channel, sums, value.float() / 255.0  # SB3 normalises image observations so

        def forward(
            self,
            entries: tuple[torch.Tensor, ...],
            batch: int,
            cells: torch.Tensor | None = None,
        ) -> torch.Tensor:
            return self.after_first(self.first_layer(entries, batch, cells))

        def first_layer(
            self,
            entries: tuple[torch.Tensor, ...],
            batch: int,
            cells: torch.Tensor | None = None,
            weight: torch.Tensor | None = None,
            bias: torch.Tensor | None = None,
        ) -> torch.Tensor:
            """The cells' first-layer sums ``(B, cells, width)`` (with ``cells``, the mirror's
            rows after the batch's: its cell c holds what the hash's cells[c] does). ``weight``
            and ``bias``: several policies' first layers side by side instead of this one's."""
            channel, sums, value = entries
            weight = self.weight if weight is None else weight
            bias = self.bias if bias is None else bias
            terms = torch.index_select(weight, 0, channel) * value[:, None]
            hidden = (sums @ terms + bias).view(batch, rows * cols, -1)  # a sum a cell
            if cells is not None:
                hidden = torch.cat([hidden, torch.index_select(hidden, 1, cells)])
            return hidden

        def after_first(self, hidden: torch.Tensor) -> torch.Tensor:
            """The CNN's features from its cells' first-layer sums ``(B, cells, 64)``."""
            hidden = hidden.reshape(-1, rows, cols, hidden.shape[-1]).permute(0, 3, 1, 2)
            return self.head(self.grid(self.rest(hidden)))

    return SparseCells()


__all__ = ["commanded_branch", "sparse_cells"]
