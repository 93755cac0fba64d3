import functools
import itertools

import numpy as np
import pytest
from _wrench_testlib import CHAR_LENGTH, random_grasp, random_task_wrenches

from taskgrasp.wrench import (
    METRICS,
    GraspWrenchSpace,
    WrenchInputError,
    coverage_curve,
    epsilon_l1,
    epsilon_linf,
    k0,
    k_min,
    robust_quality,
    task_coverage,
    task_ellipsoid,
    volume,
)

CUBE = np.array(list(itertools.product([-1.0, 1.0], repeat=6)))


def test_registry_holds_the_callables():
    assert METRICS == {
        "epsilon_l1": epsilon_l1,
        "epsilon_linf": epsilon_linf,
        "volume": volume,
        "task_coverage": task_coverage,
        "coverage_curve": coverage_curve,
        "k_min": k_min,
        "k0": k0,
        "task_ellipsoid": task_ellipsoid,
        "robust_quality": robust_quality,
    }
    g = GraspWrenchSpace(CUBE)
    assert METRICS["epsilon_l1"](g) == 1.0 and METRICS["volume"](g) == pytest.approx(64.0)


def test_epsilon_l1_of_an_linf_gws_uses_the_l1_hull():
    p, n = random_grasp(np.random.default_rng(31), 4, m=4)
    g1 = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH, m=4)
    ginf = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH, m=4, norm="linf")
    assert epsilon_l1(ginf) == pytest.approx(g1.epsilon, rel=1e-12)
    assert epsilon_linf(g1) == pytest.approx(ginf.epsilon, rel=1e-12)
    with pytest.raises(WrenchInputError, match="primitive"):
        epsilon_linf(GraspWrenchSpace(CUBE))


def _ellipsoid_case(rng, n=500):
    A = rng.standard_normal((6, 6)) * 0.1
    c = rng.standard_normal(6) * 0.1
    return c + rng.standard_normal((n, 6)) @ A.T


@pytest.mark.parametrize("center", ["mean", "origin"])
def test_task_ellipsoid_on_the_cube_has_closed_form(center):
    rng = np.random.default_rng(32)
    w = _ellipsoid_case(rng)
    cov = np.cov(w.T, ddof=0)
    c = w.mean(axis=0) if center == "mean" else np.zeros(6)
    kE = np.max(np.abs(c) + np.sqrt(np.diag(cov)))  # support along +-e_i: +-c_i + sigma_i
    g = GraspWrenchSpace(CUBE)
    assert task_ellipsoid(g, w, center=center) == pytest.approx(1 / kE, rel=1e-12)
    assert task_ellipsoid(g, w, center=center, n_std=2.0) < 1 / kE


def test_task_ellipsoid_is_tight_on_a_grasp():
    rng = np.random.default_rng(33)
    p, n = random_grasp(rng, 5)
    g = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH)
    w = random_task_wrenches(rng, 400)
    s = task_ellipsoid(g, w)
    c = w.mean(axis=0)
    evals, evecs = np.linalg.eigh(np.cov(w.T, ddof=0))
    A = (evecs * np.sqrt(evals)) @ evecs.T
    u = rng.standard_normal((5000, 6))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    surface = c + u @ A.T
    assert np.max(g.gauge(surface)) <= 1 / s * (1 + 1e-12)  # all of E fits in (1/s) GWS
    # the touching point: along the binding facet's normal
    j = np.argmax((g.normals @ c + np.linalg.norm(g.normals @ A, axis=1)) / g.offsets)
    a = A @ (A.T @ g.normals[j])
    touch = c + a / np.linalg.norm(A.T @ g.normals[j])
    assert g.gauge(touch) == pytest.approx(1 / s, rel=1e-12)


def test_task_ellipsoid_without_force_closure():
    g = GraspWrenchSpace(CUBE + np.array([3.0, 0, 0, 0, 0, 0]))  # fx in [2, 4]
    rng = np.random.default_rng(34)
    near = np.array([3.0, 0, 0, 0, 0, 0]) + 0.1 * rng.standard_normal((200, 6))
    s = task_ellipsoid(g, near)
    assert 0.5 < s < 2.0  # some scale of the ellipsoid fits, none too large or small
    assert np.isnan(task_ellipsoid(g, -near))  # behind the origin: no scale fits
    assert task_ellipsoid(GraspWrenchSpace(CUBE), np.zeros((3, 6))) == np.inf
    with pytest.raises(WrenchInputError, match="center"):
        task_ellipsoid(g, near, center="median")


def test_task_coverage_matches_partial_for_robust_use():
    rng = np.random.default_rng(35)
    p, n = random_grasp(rng, 4)
    g = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH)
    w = random_task_wrenches(rng, 300)
    q = functools.partial(task_coverage, wrenches=w, k=k0(w, 20.0))
    assert q(g) == task_coverage(g, w, k0(w, 20.0))
    assert 0.0 <= q(g) <= 1.0
