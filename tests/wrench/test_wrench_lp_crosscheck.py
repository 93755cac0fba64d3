"""Epsilon, membership and the signed distance against LPs on the generating points only."""

import numpy as np
import pytest
from _wrench_testlib import CHAR_LENGTH, lp_member, lp_ray_distance, lp_support, random_grasp
from scipy.optimize import linprog, minimize

from taskgrasp.wrench import GraspWrenchSpace


@pytest.fixture(scope="module", params=[(3, 11), (4, 12), (6, 13)], ids=lambda p: f"{p[0]}c")
def fc_gws(request):
    nc, seed = request.param
    p, n = random_grasp(np.random.default_rng(seed), nc)
    return GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH)


def test_epsilon_equals_lp_support_along_nearest_facet_normal(fc_gws):
    j = int(np.argmin(fc_gws.offsets))
    assert lp_support(fc_gws.points, fc_gws.normals[j]) == pytest.approx(fc_gws.epsilon, abs=1e-9)


def test_epsilon_equals_min_over_ray_casting_lps(fc_gws):
    g = fc_gws
    rng = np.random.default_rng(0)
    # along the facet normals: the ray along the nearest facet's normal exits at distance eps
    order = np.argsort(g.offsets)[:25]
    rays = [lp_ray_distance(g.points, g.normals[j]) for j in order]
    assert min(rays) == pytest.approx(g.epsilon, abs=1e-9)
    # random rays never exit closer than eps, and their exit point has gauge 1
    d = rng.standard_normal((40, 6))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    t = np.array([lp_ray_distance(g.points, di) for di in d])
    assert t.min() >= g.epsilon - 1e-9
    np.testing.assert_allclose(g.gauge(t[:, None] * d), 1.0, rtol=1e-8)


def test_membership_matches_lp_feasibility_including_near_boundary(fc_gws):
    g = fc_gws
    rng = np.random.default_rng(1)
    k = 2.5
    d = rng.standard_normal((100, 6))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    t = np.array([lp_ray_distance(g.points, di) for di in d])
    near_in = k * (t * (1 - 1e-5))[:, None] * d
    near_out = k * (t * (1 + 1e-5))[:, None] * d
    bulk = k * rng.uniform(0.2, 1.6, size=(100, 1)) * t[:, None] * d
    w = np.vstack([near_in, near_out, bulk])
    ours = g.contains(w, k)
    ref = np.array([lp_member(g.points, wi, k) for wi in w])
    np.testing.assert_array_equal(ours, ref)
    assert ours[:100].all() and not ours[100:200].any()


def _non_fc_gws():
    p = np.array(
        [[0.01, 0.0, -0.02], [-0.01, 0.01, -0.02], [-0.01, -0.01, -0.02], [0.0, 0.02, -0.015]]
    )
    tilt = np.deg2rad([20.0, 25.0, 15.0, 30.0])
    az = np.array([0.0, 2.1, 4.2, 1.0])
    n = np.c_[np.sin(tilt) * np.cos(az), np.sin(tilt) * np.sin(az), np.cos(tilt)]
    return GraspWrenchSpace.from_contacts(p, n, char_length=0.03, mu=0.3)


def test_signed_epsilon_is_negative_distance_for_non_force_closure_grasp():
    g = _non_fc_gws()
    assert not g.force_closure
    assert g.epsilon < 0
    x = g.closest_point_to_origin
    assert np.linalg.norm(x) == pytest.approx(-g.epsilon, rel=1e-12)
    V = g.points
    # certificate 1: x is in conv(V) (LP feasibility with k = 1)
    assert lp_member(V, x, 1.0)
    # certificate 2: x is the minimum-norm point: x . (v - x) >= 0 for every generator v
    assert np.min(V @ x - x @ x) >= -1e-12
    # independent optimiser on the convex weights
    p = len(V)
    res = minimize(
        lambda lam: np.sum((V.T @ lam) ** 2),
        np.full(p, 1 / p),
        jac=lambda lam: 2 * V @ (V.T @ lam),
        method="SLSQP",
        bounds=[(0, None)] * p,
        constraints=[{"type": "eq", "fun": lambda lam: lam.sum() - 1}],
        options={"ftol": 1e-15, "maxiter": 500},
    )
    assert np.sqrt(res.fun) == pytest.approx(-g.epsilon, rel=1e-6)


def test_force_closure_agrees_with_lp_internal_force_test(fc_gws):
    """Force closure iff the primitive wrenches positively span R^6: origin strictly inside."""
    for g, expect in ((fc_gws, True), (_non_fc_gws(), False)):
        V = g.points
        # max s such that s * ball directions... simple test: origin in interior of conv(V)
        # iff the LP  max t  s.t.  sum lam v = 0, sum lam = 1, lam >= t  has t > 0
        p = len(V)
        A = np.vstack([V.T, np.ones(p)])
        c = np.zeros(p + 1)
        c[-1] = -1.0
        A_ub = np.hstack([-np.eye(p), np.ones((p, 1))])  # t - lam <= 0
        res = linprog(
            c,
            A_ub=A_ub,
            b_ub=np.zeros(p),
            A_eq=np.hstack([A, np.zeros((7, 1))]),
            b_eq=np.r_[np.zeros(6), 1.0],
            bounds=[(0, None)] * p + [(None, 1)],
            method="highs",
        )
        interior = res.status == 0 and -res.fun > 1e-9
        assert g.force_closure == interior == expect
