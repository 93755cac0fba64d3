"""Analytic cases: polytopes and a grasp whose epsilon and gauges are derived by hand."""

import itertools
import math

import numpy as np
import pytest
from _wrench_testlib import CHAR_LENGTH, random_grasp
from scipy.spatial import ConvexHull

from taskgrasp.wrench import GraspWrenchSpace, epsilon_l1, epsilon_linf, primitive_wrenches

CUBE = np.array(list(itertools.product([-1.0, 1.0], repeat=6)))
CROSS = np.vstack([np.eye(6), -np.eye(6)])


def test_cube():
    g = GraspWrenchSpace(CUBE)
    assert g.n_facets == 12
    assert g.epsilon == pytest.approx(1.0, abs=1e-14)
    assert g.volume == pytest.approx(64.0)
    assert g.force_closure
    np.testing.assert_allclose(np.sort(np.abs(g.normals), axis=1)[:, -1], 1.0)
    w = np.array(
        [
            [0.5, 0, 0, 0, 0, 0],
            [0, 0, 0, -3.0, 0, 0],
            [1, 1, 1, 1, 1, 1],
            [0.2, -0.7, 0.1, 0, 0.3, 0],
        ]
    )
    np.testing.assert_allclose(g.gauge(w), [0.5, 3.0, 1.0, 0.7], atol=1e-14)
    assert g.gauge(np.zeros(6)) == 0.0
    np.testing.assert_array_equal(g.contains(w), [True, False, True, True])
    np.testing.assert_array_equal(g.contains(w, k=3.0), [True, True, True, True])


def test_cross_polytope():
    g = GraspWrenchSpace(CROSS)
    assert g.n_facets == 64
    assert g.epsilon == pytest.approx(1 / math.sqrt(6), abs=1e-14)
    assert g.volume == pytest.approx(2**6 / math.factorial(6))
    # the gauge of the cross-polytope is the L1 norm
    w = np.random.default_rng(0).standard_normal((50, 6))
    np.testing.assert_allclose(g.gauge(w), np.abs(w).sum(axis=1), rtol=1e-13)


@pytest.mark.parametrize(
    "shift, dist",
    [
        ((3, 0, 0, 0, 0, 0), 2.0),
        ((3, 3, 0, 0, 0, 0), 2 * math.sqrt(2)),
        ((0, 0, 0, 0, -1.5, 0), 0.5),
    ],
)
def test_shifted_cube_has_negative_signed_epsilon(shift, dist):
    g = GraspWrenchSpace(CUBE + np.array(shift, dtype=float))
    assert not g.force_closure
    assert g.epsilon == pytest.approx(-dist, abs=1e-12)
    expect = np.sign(shift) * (np.abs(shift) - 1.0)
    np.testing.assert_allclose(g.closest_point_to_origin, expect, atol=1e-12)


def test_gauge_interval_when_origin_is_outside():
    g = GraspWrenchSpace(CUBE + np.array([3.0, 0, 0, 0, 0, 0]))  # fx in [2, 4]
    # w in k GWS  iff  2k <= fx <= 4k  and  |other| <= k
    w = np.array(
        [
            [4.0, 0, 0, 0, 0, 0],
            [1.0, 0, 0, 0, 0, 0],
            [0, 1.0, 0, 0, 0, 0],
            [-1.0, 0, 0, 0, 0, 0],
            [3.0, 2.0, 0, 0, 0, 0],
            [3.0, 0, 0, 1.0, 0, 0],
            [0.0, 0, 0, 0, 0, 0],
        ]
    )
    lo, hi = g.gauge_interval(w)
    np.testing.assert_allclose(lo, [1.0, 0.25, np.inf, np.inf, np.inf, 1.0, 0.0])
    np.testing.assert_allclose(hi, [2.0, 0.5, np.inf, np.inf, np.inf, 1.5, 0.0])
    np.testing.assert_allclose(g.gauge(w), lo)
    np.testing.assert_array_equal(
        g.contains(w, 1.5), [True, False, False, False, False, True, False]
    )


def test_origin_on_the_boundary_gives_a_real_zero():
    g = GraspWrenchSpace(CUBE + np.array([1.0, 0, 0, 0, 0, 0]))  # fx in [0, 2]
    assert g.epsilon == 0.0
    assert not g.force_closure


def _soft_antipodal(mu, g_over_L):
    p = np.array([[1.0, 0, 0], [-1.0, 0, 0]])
    return primitive_wrenches(
        p,
        -p,
        char_length=1.0,
        mu=mu,
        m=4,
        torsional_friction=g_over_L,
        tangents=[[0, 1, 0], [0, 1, 0]],
    )


@pytest.mark.parametrize("mu, g", [(0.5, 0.5), (1.0, 0.2), (0.3, 2.0), (1.0, 1.0), (2.0, 0.5)])
def test_two_soft_antipodal_fingers_closed_form(mu, g):
    r"""Two soft fingers at (+-a, 0, 0), inward normals, 4-edge pyramids along y and z, L = a.

    Rotating the (fy, tz) and (fz, ty) planes by 45 degrees, contact 1's wrenches are
    (fx = -1) + r e for e in {+-a, +-d} or +-g e_tx, contact 2's (fx = +1) + r e, e in
    {+-b, +-c} or +-g e_tx, with r = sqrt(2) mu. Writing eps = 1 / max{|u| : h(u) <= 1} with
    the support function h(u) = max(-u_fx + max(r|u_a|, r|u_d|, g|u_tx|),
    u_fx + max(r|u_b|, r|u_c|, g|u_tx|)), the maximum of the convex |u|^2 over that polytope is
    at u_fx in {0, +-1}: |u|^2 = 4/r^2 + 1/g^2 or 1 + 8/r^2. Hence
    eps = 1 / sqrt(max(2/mu^2 + 1/g^2, 1 + 4/mu^2)). Gauges: pure torsion tx: |tx|/g; pure
    fx: |fx|; pure fy: |fy|/mu.
    """
    gws = GraspWrenchSpace.from_primitive_wrenches(_soft_antipodal(mu, g))
    assert gws.epsilon == pytest.approx(
        1 / math.sqrt(max(2 / mu**2 + 1 / g**2, 1 + 4 / mu**2)), rel=1e-12
    )
    w = np.array(
        [[0, 0, 0, 0.3, 0, 0], [-0.7, 0, 0, 0, 0, 0], [0, 0.2, 0, 0, 0, 0], [0, 0, -0.4, 0, 0, 0]]
    )
    np.testing.assert_allclose(gws.gauge(w), [0.3 / g, 0.7, 0.2 / mu, 0.4 / mu], rtol=1e-12)


def test_gauge_is_one_on_every_facet():
    rng = np.random.default_rng(5)
    p, n = random_grasp(rng, 4)
    g = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH)
    simp = g.hull.simplices
    pick = rng.choice(len(simp), 40, replace=False)
    centroids = g.points[simp[pick]].mean(axis=1)
    np.testing.assert_allclose(g.gauge(centroids), 1.0, rtol=1e-12)
    assert np.all(g.contains(centroids))
    assert not np.any(g.contains(centroids * (1 + 1e-6)))


def test_facets_are_unit_supporting_hyperplanes():
    rng = np.random.default_rng(6)
    p, n = random_grasp(rng, 6)
    g = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH)
    np.testing.assert_allclose(np.linalg.norm(g.normals, axis=1), 1.0, atol=1e-13)
    slack = g.normals @ g.points.T - g.offsets[:, None]  # (K, p)
    assert slack.max() < 1e-12
    assert np.all(np.sum(np.abs(slack) < 1e-10, axis=1) >= 6)  # every facet holds >= 6 points
    assert len(np.unique(np.round(np.c_[g.normals, g.offsets], 9), axis=0)) == g.n_facets
    assert g.volume == pytest.approx(ConvexHull(g.points).volume, rel=1e-12)


def test_linf_equals_brute_force_minkowski_sum_and_brackets_l1():
    rng = np.random.default_rng(7)
    p, n = random_grasp(rng, 3, m=4)
    w = primitive_wrenches(p, n, char_length=CHAR_LENGTH, m=4)
    g1 = GraspWrenchSpace.from_primitive_wrenches(w, norm="l1")
    ginf = g1.with_norm("linf")
    assert g1.with_norm("linf") is ginf  # cached
    # brute force: every sum with each contact contributing 0 or one edge, minus the zero sum
    opts = [np.vstack([np.zeros(6), wi]) for wi in w]
    sums = np.array([a + b + c for a in opts[0] for b in opts[1] for c in opts[2]])
    brute = ConvexHull(sums[np.any(sums != 0, axis=1)])
    assert ginf.volume == pytest.approx(brute.volume, rel=1e-10)
    assert epsilon_linf(g1) == pytest.approx(np.min(-brute.equations[:, -1]), rel=1e-10)
    # L1 inside L-infinity inside n * L1  (Ferrari & Canny)
    assert np.all(ginf.contains(g1.points))
    assert np.max(g1.gauge(ginf.points)) <= 3.0 + 1e-12
    assert epsilon_linf(g1) >= epsilon_l1(g1) > 0


def test_linf_of_non_force_closure_grasp_is_negative():
    # three contacts under the object, normals tilted 20 deg from +z, mu = 0.3: every edge
    # force has fz > 0, so no contact force can pull down and the origin is outside
    p = np.array([[0.01, 0.0, -0.02], [-0.01, 0.01, -0.02], [-0.01, -0.01, -0.02]])
    tilt = np.deg2rad(20.0)
    az = np.array([0.0, 2.1, 4.2])
    n = np.c_[np.sin(tilt) * np.cos(az), np.sin(tilt) * np.sin(az), np.full(3, np.cos(tilt))]
    g = GraspWrenchSpace.from_contacts(p, n, char_length=0.03, mu=0.5, norm="linf")
    assert not g.force_closure
    assert epsilon_l1(g) < -1e-3
    # brute force: all sums with each contact contributing 0 or one edge, minus the zero sum
    opts = [np.vstack([np.zeros(6), wi]) for wi in g.primitive]
    sums = np.array([a + b + c for a in opts[0] for b in opts[1] for c in opts[2]])
    brute = GraspWrenchSpace(sums[np.any(sums != 0, axis=1)])
    assert g.volume == pytest.approx(brute.volume, rel=1e-10)
    assert g.epsilon == pytest.approx(brute.epsilon, rel=1e-9)
    assert g.epsilon < -1e-3  # the zero-force vertex is excluded: the origin is outside


def test_fast_qhull_options_match_scipy_defaults():
    """The "Q0" hulls agree with scipy's default ("Qx") hulls on symmetric and random grasps."""
    rng = np.random.default_rng(8)
    sets = [CUBE, CROSS, _soft_antipodal(0.5, 0.5).reshape(-1, 6)]
    ring = np.deg2rad([0.0, 90.0, 180.0, 270.0])
    p4 = np.c_[np.cos(ring), np.sin(ring), np.zeros(4)] * 0.03
    sets.append(primitive_wrenches(p4, -p4 / 0.03, char_length=0.03).reshape(-1, 6))
    for nc in (3, 4, 6, 8):
        p, n = random_grasp(rng, nc, require_force_closure=nc % 2 == 0)
        sets.append(primitive_wrenches(p, n, char_length=CHAR_LENGTH).reshape(-1, 6))
    for V in sets:
        g = GraspWrenchSpace(V)
        ref = ConvexHull(V)  # scipy default options
        ref_planes = np.unique(np.round(ref.equations, 8), axis=0)
        ours = np.unique(np.round(np.c_[g.normals, -g.offsets], 8), axis=0)
        np.testing.assert_allclose(g.volume, ref.volume, rtol=1e-12)
        assert len(ours) == len(ref_planes)
        np.testing.assert_allclose(ours, ref_planes, atol=1e-8)
        ref_b = -ref.equations[:, -1]
        assert g.force_closure == (ref_b.min() > 0)
        if g.force_closure:
            assert g.epsilon == pytest.approx(ref_b.min(), rel=1e-12)
