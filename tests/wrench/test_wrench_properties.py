"""Hypothesis property tests: invariances and homogeneity of the geometry."""

import numpy as np
from _wrench_testlib import (
    CHAR_LENGTH,
    random_grasp,
    random_rotation,
    random_task_wrenches,
)
from hypothesis import given, settings
from hypothesis import strategies as st

from taskgrasp.wrench import GraspWrenchSpace, coverage_curve, primitive_wrenches

SETTINGS = settings(max_examples=25, deadline=None)
seeds = st.integers(0, 2**32 - 1)


def _case(seed, n_contacts):
    rng = np.random.default_rng(seed)
    p, n = random_grasp(rng, n_contacts, require_force_closure=False)
    t = rng.standard_normal((n_contacts, 3))
    w = random_task_wrenches(rng, 200)
    return rng, p, n, t, w


def _gws(p, n, t, **kw):
    return GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH, tangents=t, **kw)


@SETTINGS
@given(seed=seeds, c=st.floats(1e-3, 1e3))
def test_gauge_is_positively_homogeneous(seed, c):
    rng, p, n, t, w = _case(seed, 4)
    g = _gws(p, n, t)
    lo, hi = g.gauge_interval(w)
    lo_c, hi_c = g.gauge_interval(c * w)
    np.testing.assert_allclose(lo_c, c * lo, rtol=1e-12)
    np.testing.assert_allclose(hi_c, c * hi, rtol=1e-12)


@SETTINGS
@given(seed=seeds, n_contacts=st.integers(3, 5))
def test_rigid_rotation_of_grasp_and_task_keeps_quality(seed, n_contacts):
    rng, p, n, t, w = _case(seed, n_contacts)
    R = random_rotation(rng)
    Rw = np.kron(np.eye(2), R)  # force and torque both rotate
    g = _gws(p, n, t)
    gr = _gws(p @ R.T, n @ R.T, t @ R.T)
    assert gr.force_closure == g.force_closure
    np.testing.assert_allclose(gr.epsilon, g.epsilon, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(gr.volume, g.volume, rtol=1e-9)
    a, b = coverage_curve(g, w), coverage_curve(gr, w @ Rw.T)
    np.testing.assert_allclose(b.lower, a.lower, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(b.upper, a.upper, rtol=1e-9, atol=1e-12)


@SETTINGS
@given(seed=seeds, n_contacts=st.integers(3, 5))
def test_contact_order_and_frame_translation_do_not_matter(seed, n_contacts):
    rng, p, n, t, w = _case(seed, n_contacts)
    g = _gws(p, n, t)
    perm = rng.permutation(n_contacts)
    shift = rng.standard_normal(3)
    gp = _gws(p[perm] + shift, n[perm], t[perm], com=shift)
    np.testing.assert_allclose(gp.epsilon, g.epsilon, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(gp.volume, g.volume, rtol=1e-9)
    # a gauge ~1/b of a facet offset b near 0 carries b's rounding, relative ~1e-16 x gauge:
    # the tolerance grows with it (seed 291 has gauges ~2e8 that differ by 2e-9 relative)
    a, b = np.asarray(gp.gauge_interval(w)), np.asarray(g.gauge_interval(w))
    rtol = 1e-9 + 1e-14 * np.abs(b)
    assert np.array_equal(np.isfinite(a), np.isfinite(b))
    a, b, rtol = a[np.isfinite(b)], b[np.isfinite(b)], rtol[np.isfinite(b)]
    assert np.all(np.abs(a - b) <= rtol * np.abs(b) + 1e-12), np.abs(a - b).max()


@SETTINGS
@given(seed=seeds, s=st.floats(1e-2, 1e2))
def test_scaling_the_wrench_space(seed, s):
    rng, p, n, t, w = _case(seed, 4)
    prim = primitive_wrenches(p, n, char_length=CHAR_LENGTH, tangents=t)
    g = GraspWrenchSpace.from_primitive_wrenches(prim)
    gs = GraspWrenchSpace.from_primitive_wrenches(s * prim)
    np.testing.assert_allclose(gs.epsilon, s * g.epsilon, rtol=1e-9, atol=1e-12 * s)
    np.testing.assert_allclose(gs.volume, s**6 * g.volume, rtol=1e-9)
    np.testing.assert_allclose(gs.gauge_interval(w), np.divide(g.gauge_interval(w), s), rtol=1e-9)
