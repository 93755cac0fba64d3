import functools

import numpy as np
import pytest
from _wrench_testlib import CHAR_LENGTH, random_grasp, random_task_wrenches

from taskgrasp.wrench import (
    DegenerateGraspError,
    GraspWrenchSpace,
    WrenchInputError,
    epsilon_l1,
    k0,
    robust_quality,
    task_coverage,
)

NOISE = dict(position_sigma=0.002, normal_sigma=0.1, friction_sigma=0.2)


@pytest.fixture(scope="module")
def grasp():
    return random_grasp(np.random.default_rng(41), 4)


def test_same_seed_same_result_different_seed_different(grasp):
    p, n = grasp
    kw = dict(quality=epsilon_l1, char_length=CHAR_LENGTH, n_samples=30, **NOISE)
    a = robust_quality(p, n, rng=np.random.default_rng(7), **kw)
    b = robust_quality(p, n, rng=np.random.default_rng(7), **kw)
    c = robust_quality(p, n, rng=np.random.default_rng(8), **kw)
    np.testing.assert_array_equal(a.values, b.values)
    assert (a.mean, a.std, a.fraction_force_closure) == (b.mean, b.std, b.fraction_force_closure)
    assert not np.array_equal(a.values, c.values)
    assert a.n_samples == 30 and a.n_finite == 30 and a.n_degenerate == 0
    assert a.std > 0


def test_zero_noise_reproduces_the_nominal_quality(grasp):
    p, n = grasp
    nominal = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH).epsilon
    r = robust_quality(
        p, n, quality=epsilon_l1, rng=np.random.default_rng(0), char_length=CHAR_LENGTH, n_samples=5
    )
    np.testing.assert_allclose(r.values, nominal, rtol=1e-13)
    assert r.std == pytest.approx(0.0, abs=1e-15) and r.fraction_force_closure == 1.0


def test_noisy_coverage_stays_a_fraction_and_force_closure_can_be_lost(grasp):
    p, n = grasp
    w = random_task_wrenches(np.random.default_rng(1), 300)
    q = functools.partial(task_coverage, wrenches=w, k=k0(w, 20.0))
    big = dict(position_sigma=0.01, normal_sigma=0.5, friction_sigma=0.5)
    r = robust_quality(
        p, n, quality=q, rng=np.random.default_rng(2), char_length=CHAR_LENGTH, n_samples=40, **big
    )
    assert np.all((r.values >= 0) & (r.values <= 1))
    assert r.fraction_force_closure < 1.0
    assert r.std > 0 and r.mean == pytest.approx(np.mean(r.values))


def test_degenerate_samples_are_counted_not_scored(grasp):
    p, n = grasp

    def refuses(gws):
        raise DegenerateGraspError("test", reason="qhull")

    r = robust_quality(
        p, n, quality=refuses, rng=np.random.default_rng(0), char_length=CHAR_LENGTH, n_samples=4
    )
    assert r.n_degenerate == 4 and np.all(np.isnan(r.values)) and np.isnan(r.mean)


def test_bad_arguments(grasp):
    p, n = grasp
    with pytest.raises(WrenchInputError, match="Generator"):
        robust_quality(p, n, quality=epsilon_l1, rng=7, char_length=CHAR_LENGTH)
    with pytest.raises(WrenchInputError, match="normal_sigma"):
        robust_quality(
            p,
            n,
            quality=epsilon_l1,
            rng=np.random.default_rng(0),
            char_length=CHAR_LENGTH,
            normal_sigma=-0.1,
        )
