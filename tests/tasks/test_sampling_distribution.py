"""Down-sampling, KDE sampling and the distribution study against known answers."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.tasks.distribution import distribution_study, qq_points
from taskgrasp.tasks.sampling import downsample, kde_sample, weighted_sample


def test_downsample_is_a_seeded_subset_without_replacement():
    w = np.arange(600, dtype=float).reshape(100, 6)
    a = downsample(w, 30, np.random.default_rng(1))
    b = downsample(w, 30, np.random.default_rng(1))
    np.testing.assert_array_equal(a, b)
    assert len({tuple(r) for r in a}) == 30
    assert {tuple(r) for r in a} <= {tuple(r) for r in w}
    assert len(downsample(w, 500, np.random.default_rng(0))) == 100


def test_sampling_rejects_bad_input():
    with pytest.raises(ValueError, match="NaN"):
        downsample(np.full((3, 6), np.nan), 2, np.random.default_rng(0))
    with pytest.raises(ValueError, match=r"\(n, 6\)"):
        downsample(np.zeros((3, 5)), 2, np.random.default_rng(0))
    with pytest.raises(ValueError, match="weights"):
        weighted_sample(np.zeros((3, 6)), 2, [1, -1, 0], np.random.default_rng(0))


def test_weighted_sample_follows_the_weights():
    w = np.eye(6)[:2]
    s = weighted_sample(w, 20000, [3.0, 1.0], np.random.default_rng(0))
    assert np.mean(s[:, 0]) == pytest.approx(0.75, abs=0.01)


def test_kde_sample_keeps_mean_and_inflates_covariance_by_one_plus_h2():
    rng = np.random.default_rng(0)
    w = rng.normal(size=(4000, 6)) * [1, 2, 3, 0.1, 0.2, 0.3]
    s = kde_sample(w, 200000, np.random.default_rng(1), bandwidth=0.5)
    np.testing.assert_allclose(s.mean(0), w.mean(0), atol=0.02)
    np.testing.assert_allclose(s.var(0), w.var(0, ddof=1) * 1.25, rtol=0.02)


def test_qq_and_study_recognise_uniform_and_normal_samples():
    rng = np.random.default_rng(0)
    u = rng.uniform(-2, 5, size=(5000, 6))
    n = rng.normal(3, 0.5, size=(5000, 6))
    su, sn = distribution_study(u, "u"), distribution_study(n, "n")
    pu = su.set_index(["component", "distribution"]).ppcc
    pn = sn.set_index(["component", "distribution"]).ppcc
    assert (pu.xs("uniform", level=1) > 0.999).all()
    assert (pn.xs("normal", level=1) > 0.999).all()
    assert (pu.xs("normal", level=1) < 0.985).all()  # uniform vs normal: ppcc ~ 0.977
    ku = su.set_index(["component", "distribution"]).ks
    assert (ku.xs("uniform", level=1) < 0.03).all()
    assert (ku.xs("normal", level=1) > 0.05).all()
    q, x = qq_points([3.0, 1.0, 2.0], "uniform")
    np.testing.assert_allclose(q, [1 / 6, 0.5, 5 / 6])
    np.testing.assert_array_equal(x, [1, 2, 3])


def test_constant_component_is_nan_with_a_reason():
    w = np.random.default_rng(0).normal(size=(100, 6))
    w[:, 3] = 0.0
    s = distribution_study(w)
    row = s[(s.component == "tx")]
    assert row.ppcc.isna().all() and (row.reason == "constant").all()
