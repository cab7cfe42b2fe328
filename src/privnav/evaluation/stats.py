"""Statistics for few seeds and few rooms: bootstrap confidence intervals and the IQM.

A percentile bootstrap of a mean, optionally resampling whole groups (rooms, seeds) rather than
single attempts, since attempts in one room are not independent; and the interquartile mean
(Agarwal et al. 2021, *Deep RL at the edge of the statistical precipice*; rliable's IQM),
implemented here in numpy and tested against known cases.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


@dataclasses.dataclass(frozen=True)
class Interval:
    """A point estimate with a confidence interval."""

    estimate: float
    low: float
    high: float

    def to_json(self) -> dict[str, float]:
        return {
            "estimate": round(self.estimate, 4),
            "low": round(self.low, 4),
            "high": round(self.high, 4),
        }

    def __str__(self) -> str:
        return f"{self.estimate:.2f} [{self.low:.2f}, {self.high:.2f}]"


def iqm(values: ArrayLike) -> float:
    """Interquartile mean: the mean of the middle 50 % (``scipy.stats.trim_mean(x, 0.25)``).

    >>> iqm([0, 1, 2, 3, 4, 5, 6, 100])
    3.5
    """
    x = np.sort(np.asarray(values, dtype=np.float64).ravel())
    if not len(x):
        raise ValueError("iqm: no values")
    cut = int(0.25 * len(x))
    return float(np.mean(x[cut : len(x) - cut]))


def _resample_groups(
    rng: np.random.Generator, values: NDArray[np.float64], groups: NDArray[Any], n_boot: int
) -> NDArray[np.float64]:
    labels = np.unique(groups)
    members = [values[groups == g] for g in labels]
    sums = np.array([m.sum() for m in members])
    counts = np.array([len(m) for m in members], dtype=np.float64)
    picks = rng.integers(len(labels), size=(n_boot, len(labels)))
    return sums[picks].sum(axis=1) / counts[picks].sum(axis=1)


def bootstrap_ci(
    values: ArrayLike,
    groups: Sequence[Any] | NDArray[Any] | None = None,
    confidence: float = 0.95,
    n_boot: int = 5000,
    seed: int = 0,
) -> Interval:
    """The mean of ``values`` with a percentile-bootstrap confidence interval.

    Args:
        values: one number per attempt (1/0 for success rates).
        groups: a label per value (room, seed); whole groups are resampled (cluster bootstrap).
        confidence: coverage of the interval.
        n_boot: bootstrap resamples.
        seed: seeds the resampling, so a report is reproducible.

    >>> bootstrap_ci([1.0] * 10).low
    1.0
    """
    x = np.asarray(values, dtype=np.float64).ravel()
    if not len(x):
        raise ValueError("bootstrap_ci: no values")
    if not 0 < confidence < 1:
        raise ValueError(f"bootstrap_ci: confidence must be in (0, 1); got {confidence!r}")
    rng = np.random.default_rng(seed)
    if groups is None:
        means = x[rng.integers(len(x), size=(n_boot, len(x)))].mean(axis=1)
    else:
        labels = np.asarray(groups)
        if labels.shape != x.shape:
            raise ValueError(f"bootstrap_ci: {len(labels)} group labels for {len(x)} values")
        means = _resample_groups(rng, x, labels, n_boot)
    tail = 100 * (1 - confidence) / 2
    low, high = np.percentile(means, [tail, 100 - tail])
    return Interval(float(x.mean()), float(low), float(high))


def bootstrap_statistic(
    statistic: Callable[[NDArray[np.int64]], float],
    groups: Sequence[Any] | NDArray[Any],
    confidence: float = 0.95,
    n_boot: int = 1000,
    seed: int = 0,
) -> Interval:
    """Any statistic of the items (given their indices), with whole groups resampled.

    For numbers that are not means, such as an AUC over the test rooms: each resample draws
    rooms with replacement and recomputes ``statistic`` on all their items (resamples where it
    cannot be computed, e.g. one class only, are skipped).
    """
    labels = np.asarray(groups)
    members = [np.flatnonzero(labels == g) for g in np.unique(labels)]
    rng = np.random.default_rng(seed)
    values = []
    for _ in range(n_boot):
        picks = rng.integers(len(members), size=len(members))
        try:
            values.append(statistic(np.concatenate([members[i] for i in picks])))
        except ValueError:
            continue
    if not values:
        raise ValueError("bootstrap_statistic: no resample could be scored")
    tail = 100 * (1 - confidence) / 2
    low, high = np.percentile(values, [tail, 100 - tail])
    return Interval(statistic(np.arange(len(labels))), float(low), float(high))


def iqm_ci(
    per_seed: ArrayLike, confidence: float = 0.95, n_boot: int = 5000, seed: int = 0
) -> Interval:
    """IQM across seeds with a bootstrap interval over seeds (rliable's aggregate, one task)."""
    x = np.asarray(per_seed, dtype=np.float64).ravel()
    if not len(x):
        raise ValueError("iqm_ci: no values")
    rng = np.random.default_rng(seed)
    # every resample at once, a row each: the draws of one resample at a time, and their IQMs
    # up to rounding, in 1.7 ms instead of 140 ms (a report's 28 intervals took 4 s)
    resamples = np.sort(x[rng.integers(len(x), size=(n_boot, len(x)))], axis=1)
    cut = int(0.25 * len(x))
    boots = resamples[:, cut : len(x) - cut].mean(axis=1)
    tail = 100 * (1 - confidence) / 2
    low, high = np.percentile(boots, [tail, 100 - tail])
    return Interval(iqm(x), float(low), float(high))


def average_ranks(values: ArrayLike) -> NDArray[np.float64]:
    """1-based ranks of ``values``, ties given the mean of the ranks they span.

    >>> average_ranks([10.0, 30.0, 20.0, 20.0]).tolist()
    [1.0, 4.0, 2.5, 2.5]
    """
    x = np.asarray(values, dtype=float)
    order = np.argsort(x, kind="mergesort")
    ranks = np.empty(len(x))
    sorted_x = x[order]
    start = 0
    for end in range(1, len(x) + 1):
        if end == len(x) or sorted_x[end] != sorted_x[start]:
            ranks[order[start:end]] = 0.5 * (start + end - 1) + 1
            start = end
    return ranks


__all__ = [
    "Interval",
    "average_ranks",
    "bootstrap_ci",
    "bootstrap_statistic",
    "iqm",
    "iqm_ci",
]
