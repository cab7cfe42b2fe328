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
    (:class:`~privnav.training.policies.CellGridCNN`, also inside a command network): its CNN as
    a graph module that sums the cells' first layer over the hash's non-zero bins alone
    (``NonZero``, ``Gather`` and a one-hot ``MatMul``; onnxruntime's ``ScatterElements``
    with a sum was 5x slower), as training's
    :meth:`~privnav.training.policies.CellGridCNN.forward_sparse` does. That layer, a 1x1
    convolution over ~6,000 channels a cell that are ~99 % zeros, is nearly all of a dense
    pass's multiplies. None for any other network (it exports as it is).

    ``entries(observation)`` gives the non-zero bins of a uint8 batch (row, flat index, value as
    SB3 scales it), once for every policy that reads the same hash; ``forward(entries, batch)``
    the CNN's features."""
    import torch
    from torch import nn

    from privnav.training.policies import CellGridCNN, CommandCNN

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

        @staticmethod
        def entries(observation: torch.Tensor) -> tuple[torch.Tensor, ...]:
            flat = observation.reshape(observation.shape[0], -1)
            where = torch.nonzero(flat)  # (entries, 2): row, flat index
            row, index = where[:, 0], where[:, 1]
            value = torch.index_select(flat.reshape(-1), 0, row * flat.shape[1] + index)
            return row, index, value.float() / 255.0  # SB3 normalises image observations so

        def forward(self, entries: tuple[torch.Tensor, ...], batch: int) -> torch.Tensor:
            row, index, value = entries
            n_cells = rows * cols
            channel = torch.index_select(self.channel_of, 0, index)
            terms = torch.index_select(self.weight, 0, channel) * value[:, None]
            bag = row * n_cells + torch.index_select(self.cell_of, 0, index)
            bags = torch.arange(batch * n_cells, device=bag.device)
            summed = (bag[None, :] == bags[:, None]).to(terms.dtype) @ terms  # a sum a cell
            hidden = (summed + self.bias).view(batch, rows, cols, -1).permute(0, 3, 1, 2)
            return self.head(self.grid(self.rest(hidden)))

    return SparseCells()


__all__ = ["commanded_branch", "sparse_cells"]
