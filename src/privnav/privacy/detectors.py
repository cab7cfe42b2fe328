"""Detectors and readers: is a person in view (the paired test), which word is on the poster,
which picture the screen shows; a CNN classifier per seed beside a k-NN vote.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from privnav.evaluation.stats import bootstrap_statistic
from privnav.privacy.networks import Classifier, Standardiser, batches, fit, mean_loss
from privnav.privacy.protocol import (
    AttackConfig,
    AttackDidNotTrain,
    featurise,
    gate,
    paired_auc,
    roc_auc,
    room_interval,
)
from privnav.privacy.retrieval import knn_classifier

logger = logging.getLogger(__name__)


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
    model = fit(model, loss_fn, xt, y, scale(x_val), y_val, config.detector_epochs, config, seed)
    gate(
        f"classifier ({n_classes} classes)",
        mean_loss(model, loss_fn, xt, y),
        baseline,
        config.gate_margin,
    )

    def scores(x_new: NDArray[np.uint8]) -> NDArray[np.float64]:
        with torch.no_grad():
            xs = scale(x_new)
            return torch.cat([model(xs[i]) for i in batches(len(xs), 512)]).double().numpy()

    return scores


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


def seed_average(
    spec: str,
    seeds: tuple[int, ...],
    fit: Callable[[int], Callable[[NDArray[np.uint8]], NDArray[np.float64]]],
    inputs: list[NDArray[np.uint8]],
) -> list[NDArray[np.float64]] | str:
    """Each input's scores, averaged over one classifier per seed; the reason if one failed."""
    outputs: list[list[NDArray[np.float64]]] = [[] for _ in inputs]
    try:
        for seed in seeds:
            score = fit(seed)
            for out, x in zip(outputs, inputs, strict=True):
                out.append(score(x))
    except AttackDidNotTrain as error:
        logger.warning("%s: %s", spec, error)
        return str(error)
    return [np.mean(out, 0) for out in outputs]


def people_attack(
    spec: str,
    x: dict[str, NDArray[np.uint8]],
    data: dict[str, Any],
    seeds: tuple[int, ...],
    config: AttackConfig,
) -> dict[str, Any]:
    test = data["test"]
    scores = seed_average(
        spec,
        seeds,
        lambda seed: train_classifier(
            x["train"], data["train"].person, x["val"], data["val"].person, seed, config
        ),
        [x["test"], featurise(spec, test.camera(spec, hidden=True))],
    )
    if isinstance(scores, str):
        return {"status": "failed", "reason": scores}
    s, sh = scores

    def paired(i: NDArray[np.int64]) -> float:
        pairs = i[test.person[i]]  # poses where the person is in view (resampled rooms repeat)
        if not len(pairs):
            raise ValueError("no pairs in this resample")
        return paired_auc(s[pairs], sh[pairs])

    rooms = test.room
    return {
        "status": "ok",
        "paired_auc": bootstrap_statistic(paired, rooms).to_json(),
        "auc": bootstrap_statistic(lambda i: roc_auc(s[i], test.person[i]), rooms).to_json(),
        "n_pairs": int(test.person.sum()),
    }


def read_attack(
    spec: str,
    x: dict[str, NDArray[np.uint8]],
    data: dict[str, Any],
    seeds: tuple[int, ...],
    config: AttackConfig,
    column: str,
    n_classes: int,
) -> dict[str, Any]:
    """Which class (word, picture) is in view: the better of a CNN and a k-NN reader on the
    validation rooms, scored on the test rooms' frames that show one."""
    labels = {s: getattr(data[s], column) for s in ("train", "val", "test")}
    masks = {s: labels[s] >= 0 for s in labels}
    xs = {s: x[s][masks[s]] for s in labels}
    ys = {s: labels[s][masks[s]] for s in labels}
    readers: dict[str, dict[str, Any]] = {}
    scores: dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]] = {}
    cnn = seed_average(
        spec,
        seeds,
        lambda seed: train_classifier(
            xs["train"], ys["train"], xs["val"], ys["val"], seed, config, n_classes=n_classes
        ),
        [xs["val"], xs["test"]],
    )
    if isinstance(cnn, str):
        readers["cnn"] = {"status": "failed", "reason": cnn}
    else:
        scores["cnn"] = (cnn[0], cnn[1])
    try:
        knn = knn_classifier(
            xs["train"], ys["train"], xs["val"], ys["val"], n_classes, config.gate_margin
        )
        scores["knn"] = (knn(xs["val"]), knn(xs["test"]))
    except AttackDidNotTrain as error:
        logger.warning("%s: %s", spec, error)
        readers["knn"] = {"status": "failed", "reason": str(error)}
    rooms = data["test"].room[masks["test"]]
    for name, (val, test) in scores.items():
        readers[name] = {
            "status": "ok",
            "val_top1": round(float(np.mean(val.argmax(1) == ys["val"])), 4),
            "top1": room_interval((test.argmax(1) == ys["test"]).astype(float), rooms),
        }
    trained = [name for name in readers if readers[name]["status"] == "ok"]
    if not trained:
        return {
            "status": "failed",
            "reason": "; ".join(r["reason"] for r in readers.values()),
            "readers": readers,
        }
    best = max(trained, key=lambda name: readers[name]["val_top1"])
    return {"status": "ok", "reader": best, "top1": readers[best]["top1"], "readers": readers}


__all__ = [
    "people_attack",
    "pose_baseline_scores",
    "read_attack",
    "seed_average",
    "train_classifier",
]
