from __future__ import annotations

import numpy as np
import pytest

from privnav.evaluation.stats import bootstrap_ci, iqm, iqm_ci


def test_bootstrap_ci_of_a_known_proportion_matches_the_normal_approximation():
    values = np.r_[np.ones(200), np.zeros(200)]
    interval = bootstrap_ci(values, seed=1)
    half = 1.96 * np.sqrt(0.25 / 400)  # 0.049
    assert interval.estimate == 0.5
    assert interval.low == pytest.approx(0.5 - half, abs=0.01)
    assert interval.high == pytest.approx(0.5 + half, abs=0.01)


def test_cluster_bootstrap_resamples_whole_groups():
    # two rooms: one always succeeds, one never. Attempts look like 0.5 +- 0.05, rooms do not.
    values = [1.0] * 50 + [0.0] * 50
    rooms = [0] * 50 + [1] * 50
    naive, clustered = bootstrap_ci(values), bootstrap_ci(values, rooms)
    assert naive.high - naive.low < 0.3
    assert clustered.low == 0.0 and clustered.high == 1.0
    with pytest.raises(ValueError, match="group labels"):
        bootstrap_ci(values, rooms[:3])


def test_iqm_is_the_mean_of_the_middle_half():
    assert iqm([0, 1, 2, 3, 4, 5, 6, 100]) == 3.5
    assert iqm([0.2, 0.4, 0.9]) == pytest.approx(0.5)  # int(0.75) = 0 cut: all three
    assert iqm_ci([1.0, 1.0, 1.0]).low == 1.0
    with pytest.raises(ValueError):
        iqm([])


@pytest.mark.parametrize("n", [1, 3, 8, 21])
def test_iqm_ci_is_the_percentile_bootstrap_of_the_iqm_over_seeds(n: int):
    """The interval's ends are the percentiles of the IQMs of resampled seeds, as drawn one
    resample at a time from the same generator (equal up to rounding in the sums)."""
    x = np.random.default_rng(n).random(n)
    rng = np.random.default_rng(7)
    boots = [iqm(x[rng.integers(n, size=n)]) for _ in range(500)]
    interval = iqm_ci(x, n_boot=500, seed=7)
    assert interval.estimate == iqm(x)
    low, high = np.percentile(boots, [2.5, 97.5])
    assert (interval.low, interval.high) == (pytest.approx(low), pytest.approx(high))
    assert interval.low <= interval.estimate <= interval.high
