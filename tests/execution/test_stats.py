"""Rate CIs, exact McNemar and the paired bootstrap against hand-computed cases."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.execution.stats import (
    bootstrap_mean_ci,
    mcnemar_exact,
    paired_bootstrap_diff,
    rate_ci,
)


def _pairs(n11, n10, n01, n00):
    a = [True] * n11 + [True] * n10 + [False] * n01 + [False] * n00
    b = [True] * n11 + [False] * n10 + [True] * n01 + [False] * n00
    return np.array(a), np.array(b)


def test_mcnemar_counts_discordant_pairs_and_its_exact_p():
    a, b = _pairs(5, 8, 2, 3)
    r = mcnemar_exact(a, b)
    assert (r["pairs"], r["b"], r["c"]) == (18, 8, 2)
    # two-sided: 2 * P(X <= 2), X ~ Bin(10, 1/2) = 2 * (1 + 10 + 45) / 1024
    assert r["p"] == pytest.approx(0.109375, abs=1e-12)
    assert mcnemar_exact(b, a)["p"] == pytest.approx(0.109375, abs=1e-12)


def test_mcnemar_without_discordant_pairs_is_p_one():
    a, b = _pairs(4, 0, 0, 6)
    assert mcnemar_exact(a, b) == {"pairs": 10, "b": 0, "c": 0, "p": 1.0}


def test_wilson_interval_of_5_of_10_is_the_closed_form():
    z = 1.959963984540054
    n, p = 10, 0.5
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    rate, lo, hi = rate_ci(5, 10)
    assert rate == 0.5
    assert (lo, hi) == pytest.approx((centre - half, centre + half), abs=1e-9)
    assert (lo, hi) == pytest.approx((0.236593, 0.763407), abs=1e-6)


def test_clopper_pearson_of_zero_successes():
    # upper bound solves (1 - p)^n = alpha / 2
    _, lo, hi = rate_ci(0, 10, method="exact")
    assert lo == 0.0 and hi == pytest.approx(1 - 0.025 ** (1 / 10), abs=1e-9)


def test_rate_of_no_trials_is_nan_and_bad_counts_raise():
    assert all(np.isnan(rate_ci(0, 0)))
    with pytest.raises(ValueError, match="0 <= k <= n"):
        rate_ci(11, 10)


def test_bootstrap_of_identical_arms_is_zero():
    a = np.array([True, False, True, True, False] * 4)
    assert paired_bootstrap_diff(a, a, np.random.default_rng(0)) == (0.0, 0.0, 0.0)


def test_bootstrap_of_a_sure_difference_is_one():
    a, b = np.ones(12, bool), np.zeros(12, bool)
    assert paired_bootstrap_diff(a, b, np.random.default_rng(0)) == (1.0, 1.0, 1.0)


def test_bootstrap_is_seeded_and_brackets_the_difference():
    a, b = _pairs(6, 9, 3, 2)
    r1 = paired_bootstrap_diff(a, b, np.random.default_rng(3))
    r2 = paired_bootstrap_diff(a, b, np.random.default_rng(3))
    assert r1 == r2
    d, lo, hi = r1
    assert d == pytest.approx(6 / 20) and lo < d < hi
    # the normal approximation of the paired difference: sd of d_i / sqrt(n)
    di = a.astype(float) - b
    se = di.std() / np.sqrt(len(di))
    assert hi - lo == pytest.approx(2 * 1.96 * se, rel=0.25)


def test_stratified_bootstrap_keeps_every_group():
    # group 0: all pairs differ by 1, group 1: none. Resampling within groups keeps the mean
    # at 8/20 exactly; resampling all pairs together would not.
    d = np.array([1.0] * 8 + [0.0] * 12)
    g = np.array([0] * 8 + [1] * 12)
    assert bootstrap_mean_ci(d, np.random.default_rng(0), groups=g) == pytest.approx(
        (0.4, 0.4, 0.4)
    )
    _, lo, hi = bootstrap_mean_ci(d, np.random.default_rng(0))
    assert lo < 0.4 < hi


def test_unpaired_inputs_raise():
    with pytest.raises(ValueError, match="pair up"):
        mcnemar_exact([True, False], [True])
    with pytest.raises(ValueError, match="booleans"):
        mcnemar_exact([0.5, 1.0], [1, 0])
