"""Inversion attacks: rebuild the frame from its hash (a CNN decoder, a region-aware decoder,
ridge regression, k-NN retrieval), each gated against the mean image, and their scores.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from privnav.hashes import HistogramHash, make_hash
from privnav.privacy.networks import (
    Inverter,
    RegionInverter,
    Standardiser,
    batches,
    fit,
    mean_loss,
    target_cells,
)
from privnav.privacy.protocol import (
    CONTROLS,
    TARGET_SHAPE,
    AttackConfig,
    AttackDidNotTrain,
    flat_scaler,
    gate,
    image_scores_per_frame,
    room_interval,
)
from privnav.privacy.retrieval import knn_attack

logger = logging.getLogger(__name__)


def _image_targets(y: NDArray[np.uint8]) -> torch.Tensor:
    return torch.from_numpy(y).float().div_(255.0).unsqueeze(1)


def train_inverter(
    x: NDArray[np.uint8],
    y: NDArray[np.uint8],
    x_val: NDArray[np.uint8],
    y_val: NDArray[np.uint8],
    seed: int,
    config: AttackConfig,
    cells: list[tuple[slice, slice]] | None = None,
) -> Callable[[NDArray[np.uint8]], NDArray[np.uint8]]:
    """Train an inversion decoder; returns hash → 32×40 uint8. With ``cells`` (the hash's
    regions as slices of the target, :func:`~privnav.privacy.networks.target_cells`) it is the
    region-aware decoder.

    Raises:
        AttackDidNotTrain: its training MSE does not beat the mean image's.
    """
    torch.manual_seed(seed)
    scale = Standardiser(x)
    target, target_val = _image_targets(y), _image_targets(y_val)
    mean = target.mean(dim=0)
    channels, size = x.shape[1], min(x.shape[2:])
    model: nn.Module = (
        RegionInverter(channels, size, cells, mean) if cells else Inverter(channels, size, mean)
    )
    xt = scale(x)
    model = fit(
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
        "region decoder" if cells else "CNN decoder",
        mean_loss(model, nn.functional.mse_loss, xt, target),
        baseline,
        config.gate_margin,
    )

    def invert(x_new: NDArray[np.uint8]) -> NDArray[np.uint8]:
        with torch.no_grad():
            xs = scale(x_new)
            out = torch.cat([model(xs[i]) for i in batches(len(xs), 512)])
        return np.clip(np.rint(out.squeeze(1).numpy() * 255.0), 0, 255).astype(np.uint8)

    return invert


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


def image_attacks(
    spec: str,
    x: dict[str, NDArray[np.uint8]],
    y: dict[str, NDArray[np.uint8]],
    rooms: NDArray[Any],
    seeds: tuple[int, ...],
    config: AttackConfig,
) -> tuple[dict[str, Any], NDArray[np.uint8] | None]:
    h = make_hash(spec) if spec not in CONTROLS else None
    cells = (
        target_cells(h.grid, (h.band_top_pct, h.band_bottom_pct))
        if isinstance(h, HistogramHash) and h.n_regions > 1
        else None
    )
    makers: dict[str, Callable[[int], Callable[[NDArray[np.uint8]], NDArray[np.uint8]]]] = {
        "cnn": lambda seed: train_inverter(
            x["train"], y["train"], x["val"], y["val"], seed, config
        ),
        "ridge": lambda seed: ridge_attack(
            x["train"], y["train"], x["val"], y["val"], config.gate_margin
        ),
        "knn": lambda seed: knn_attack(
            x["train"], y["train"], x["val"], y["val"], config.gate_margin
        ),
    }
    if cells:
        makers["region"] = lambda seed: train_inverter(
            x["train"], y["train"], x["val"], y["val"], seed, config, cells=cells
        )
    attacks: dict[str, Any] = {}
    recon: dict[str, NDArray[np.uint8]] = {}
    for name, make in makers.items():
        runs = seeds if name in ("cnn", "region") else seeds[:1]  # ridge and k-NN are deterministic
        try:
            val_psnr, test_ssim, test_psnr = [], [], []
            for seed in runs:
                invert = make(seed)
                val_psnr.append(
                    float(np.mean(image_scores_per_frame(invert(x["val"]), y["val"])[1]))
                )
                rebuilt = invert(x["test"])
                ssim, psnr = image_scores_per_frame(rebuilt, y["test"])
                test_ssim.append(ssim)
                test_psnr.append(psnr)
                if seed == runs[0]:
                    recon[name] = rebuilt
        except AttackDidNotTrain as error:
            logger.warning("%s: %s", spec, error)
            attacks[name] = {"status": "failed", "reason": str(error)}
            continue
        psnr_frames, ssim_frames = np.mean(test_psnr, 0), np.mean(test_ssim, 0)
        attacks[name] = {
            "status": "ok",
            "val_psnr": round(float(np.mean(val_psnr)), 3),
            "psnr": room_interval(psnr_frames, rooms),
            "ssim": room_interval(ssim_frames, rooms),
            "psnr_seed_std": round(float(np.std([p.mean() for p in test_psnr])), 3),
        }
    trained = {k: v for k, v in attacks.items() if v["status"] == "ok"}
    best = max(trained, key=lambda k: trained[k]["val_psnr"]) if trained else None
    return {"attacks": attacks, "strongest": best}, (recon[best] if best else None)


__all__ = ["RIDGE_ALPHAS", "image_attacks", "ridge_attack", "train_inverter"]
