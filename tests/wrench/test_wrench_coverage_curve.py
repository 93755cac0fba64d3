import itertools

import numpy as np
import pytest
from _wrench_testlib import CHAR_LENGTH, random_grasp, random_task_wrenches

from taskgrasp.wrench import (
    GraspWrenchSpace,
    WrenchInputError,
    coverage_curve,
    k0,
    k_min,
    task_coverage,
)

CUBE = np.array(list(itertools.product([-1.0, 1.0], repeat=6)))


@pytest.fixture(scope="module")
def case():
    rng = np.random.default_rng(21)
    p, n = random_grasp(rng, 4)
    g = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH)
    w = random_task_wrenches(rng, 2000)
    return g, w


def _ks_away_from(gauges, n, rng):
    finite = gauges[np.isfinite(gauges)]
    ks = rng.uniform(0.0, 1.3 * finite.max(), size=4 * n)
    gap = np.min(np.abs(ks[:, None] - finite[None, :]), axis=1)
    ks = ks[(gap > 1e-7 * ks) & (ks > 0)]
    return ks[:n]


def test_curve_equals_direct_task_coverage_at_many_k(case):
    g, w = case
    curve = coverage_curve(g, w)
    ks = _ks_away_from(curve.lower, 60, np.random.default_rng(0))
    direct = np.array([task_coverage(g, w, k) for k in ks])
    np.testing.assert_array_equal(curve(ks), direct)
    assert direct.min() < 0.05 and direct.max() == 1.0  # the ks span the whole curve
    assert np.sum((direct > 0) & (direct < 1)) > 20


def test_curve_is_monotone_and_reaches_one_exactly_at_k_min(case):
    g, w = case
    curve = coverage_curve(g, w)
    km = curve.k_min
    assert km == pytest.approx(np.max(g.gauge(w)), rel=0, abs=0)
    assert km == k_min(g, w)
    q = curve(np.linspace(1e-3, 2 * km, 3000))
    assert np.all(np.diff(q) >= 0)
    assert curve(km) == 1.0
    assert curve(km * (1 - 1e-9)) < 1.0
    assert task_coverage(g, w, km) == 1.0  # membership tolerance includes the boundary
    assert task_coverage(g, w, km * (1 - 1e-6)) < 1.0
    assert curve.force_closure


def test_steps_match_evaluation(case):
    g, w = case
    curve = coverage_curve(g, w[:300])
    k, q = curve.steps()
    assert k[0] == 0.0 and q[0] == 0.0
    np.testing.assert_array_equal(curve(k[1:]), q[1:])
    mid = (k[1:] + np.r_[k[2:], k[-1] + 1][: len(k) - 1]) / 2
    np.testing.assert_array_equal(curve(mid), q[1:])


def test_non_force_closure_curve_rises_then_falls():
    g = GraspWrenchSpace(CUBE + np.array([3.0, 0, 0, 0, 0, 0]))  # fx in [2, 4]
    w = np.array(
        [[4.0, 0, 0, 0, 0, 0], [1.0, 0, 0, 0, 0, 0], [3.0, 1.0, 0, 0, 0, 0], [0, 1.0, 0, 0, 0, 0]]
    )
    # intervals: [1, 2], [0.25, 0.5], [1, 1.5], empty
    curve = coverage_curve(g, w)
    assert not curve.force_closure
    ks = np.array([0.2, 0.3, 0.75, 1.2, 1.75, 2.5])
    np.testing.assert_allclose(curve(ks), [0, 0.25, 0, 0.5, 0.25, 0])
    np.testing.assert_allclose([task_coverage(g, w, k) for k in ks], curve(ks))
    assert curve.k_min == np.inf and k_min(g, w) == np.inf
    assert coverage_curve(g, w[[0, 2]]).k_min == 1.0


def test_k0_is_largest_force_capped_by_hand():
    w = np.zeros((3, 6))
    w[:, :3] = [[3.0, 4.0, 0.0], [1.0, 1.0, 1.0], [0.0, 0.0, -2.0]]
    w[:, 3:] = 100.0  # torques are ignored
    assert k0(w, 20.0) == 5.0
    assert k0(w, 2.6) == 2.6
    assert k0(w) == 5.0
    with pytest.raises(WrenchInputError, match="f_max"):
        k0(w, 0.0)
    with pytest.raises(WrenchInputError, match="zero"):
        k0(np.zeros((2, 6)), 20.0)


@pytest.mark.parametrize("k", [0.0, -1.0, np.nan, np.inf])
def test_bad_k_is_rejected(case, k):
    g, w = case
    with pytest.raises(WrenchInputError, match="k"):
        task_coverage(g, w, k)
    with pytest.raises(WrenchInputError, match="k"):
        coverage_curve(g, w)(k)


def test_empty_or_malformed_task_wrenches_are_rejected(case):
    g, _ = case
    with pytest.raises(WrenchInputError, match="empty"):
        coverage_curve(g, np.zeros((0, 6)))
    with pytest.raises(WrenchInputError, match="empty"):
        task_coverage(g, np.zeros((0, 6)), 1.0)
    with pytest.raises(WrenchInputError, match=r"shape \(n, 6\)"):
        coverage_curve(g, np.zeros((4, 3)))
    with pytest.raises(WrenchInputError, match="finite"):
        task_coverage(g, [[np.nan, 0, 0, 0, 0, 0]], 1.0)
