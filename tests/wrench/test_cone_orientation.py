"""Orientation of the friction pyramid about the contact normal (issue #13 item 6).

The pyramid built by :mod:`taskgrasp.wrench.cones` is inscribed in the circular cone, so its
grasp wrench space lies inside the true cone's: a circumscribed pyramid (coefficient
``mu / cos(pi / m)``, which contains the cone) bounds the true epsilon from above. The tests
use that sandwich, exact edge permutations and the nesting of ``m`` in ``2 m`` edges.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from taskgrasp.wrench import (
    GraspWrenchSpace,
    WrenchInputError,
    cone_edges_local,
    friction_cone_edges,
    primitive_wrenches,
    tangent_basis,
)

MU = 0.9


def _three_finger_grasp():
    """Three contacts on a sphere of radius 0.04 m (COM at the origin), not symmetric, so the
    pyramid orientation matters; inward normals."""
    dirs = np.array([[1.0, 0.1, 0.2], [-0.6, 0.8, -0.1], [-0.5, -0.9, 0.3]])
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    return 0.04 * dirs, -dirs, 0.04


@functools.cache  # the 64-edge hulls are shared by several tests
def _eps(m, phase=0.0, mu=MU):
    p, n, L = _three_finger_grasp()
    return GraspWrenchSpace.from_contacts(p, n, char_length=L, mu=mu, m=m, phase=phase).epsilon


def _old_edges(n, mu, m):
    """The pyramid exactly as cones.py built it before ``phase`` existed (frozen copy)."""
    n = n / np.linalg.norm(n, axis=1, keepdims=True)  # as its normal validation does
    t1, t2 = tangent_basis(n)
    theta = 2.0 * np.pi * np.arange(m) / m
    c, s = np.cos(theta), np.sin(theta)
    tang = c[None, :, None] * t1[:, None, :] + s[None, :, None] * t2[:, None, :]
    return n[:, None, :] + mu * tang


def test_phase_zero_is_bit_identical_to_the_unrotated_pyramid():
    p, n, L = _three_finger_grasp()
    for m in (3, 8, 16):
        old = _old_edges(n, MU, m)
        np.testing.assert_array_equal(friction_cone_edges(n, MU, m), old)
        np.testing.assert_array_equal(friction_cone_edges(n, MU, m, phase=0.0), old)
        w = primitive_wrenches(p, n, char_length=L, mu=MU, m=m)
        np.testing.assert_array_equal(w[:, :, :3], old)
        np.testing.assert_array_equal(primitive_wrenches(p, n, char_length=L, mu=MU, m=m,
                                                         phase=np.zeros(3)), w)  # fmt: skip
    a = GraspWrenchSpace.from_contacts(p, n, char_length=L, mu=MU, m=8)
    b = GraspWrenchSpace.from_contacts(p, n, char_length=L, mu=MU, m=8, phase=0.0)
    assert a.epsilon == b.epsilon and a.volume == b.volume


def test_phase_turns_every_edge_about_its_normal():
    rng = np.random.default_rng(3)
    n = rng.standard_normal((4, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    phase = np.array([0.1, -0.7, 2.0, 0.0])
    f0 = friction_cone_edges(n, MU, 8)
    f = friction_cone_edges(n, MU, 8, phase=phase)
    t1, t2 = tangent_basis(n)
    ang0 = np.arctan2(np.einsum("cmk,ck->cm", f0, t2), np.einsum("cmk,ck->cm", f0, t1))
    ang = np.arctan2(np.einsum("cmk,ck->cm", f, t2), np.einsum("cmk,ck->cm", f, t1))
    turned = np.angle(np.exp(1j * (ang - ang0)))
    np.testing.assert_allclose(turned, np.broadcast_to(phase[:, None], (4, 8)), atol=1e-12)
    np.testing.assert_allclose(np.einsum("cmk,ck->cm", f, n), 1.0, atol=1e-14)  # on the cone
    np.testing.assert_allclose(np.linalg.norm(f - n[:, None], axis=2), MU, atol=1e-14)
    local = cone_edges_local(MU, 8, phase=0.3)
    np.testing.assert_allclose(np.arctan2(local[0, 1], local[0, 0]), 0.3, atol=1e-15)


@pytest.mark.parametrize("m", [4, 8, 16])
def test_turning_by_one_edge_spacing_gives_the_same_wrench_space(m):
    for phase in (0.0, 0.17, 0.5):
        a = _eps(m, phase)
        assert _eps(m, phase + 2 * np.pi / m) == pytest.approx(a, abs=1e-9)
        assert _eps(m, phase - 6 * np.pi / m) == pytest.approx(a, abs=1e-9)


def test_the_orientation_changes_epsilon_of_a_coarse_pyramid():
    eps = [_eps(8, np.deg2rad(d)) for d in np.arange(0.0, 45.0, 5.0)]
    assert (max(eps) - min(eps)) / max(eps) > 1e-3  # the arbitrariness issue #13 measured


def test_every_inscribed_pyramid_lies_below_the_true_cone():
    # circumscribed 64-gon (contains the cone): an upper bound on the true epsilon
    upper = _eps(64, mu=MU / np.cos(np.pi / 64))
    lower = _eps(64)  # inscribed 64-gon: a lower bound
    assert lower < upper and (upper - lower) / upper < 5e-3
    for phase in np.linspace(0.0, 2 * np.pi / 8, 9):
        assert _eps(8, float(phase)) <= upper
    # at phases on the 64-grid the 8 edges are edges of the 64-gon: nested hulls
    for k in (0, 3, 5, 7):
        assert _eps(8, 2 * np.pi * k / 64) <= lower + 1e-12
    assert _eps(8, 0.0) < lower  # strictly: the coarse pyramid loses a real part of the cone


def test_epsilon_converges_as_the_pyramid_gets_finer():
    ms = (8, 16, 32, 64)
    eps = np.array([_eps(m) for m in ms])
    assert np.all(np.diff(eps) >= -1e-12)  # nested at phase 0 (m doubles): never smaller
    outer = np.array([_eps(m, mu=MU / np.cos(np.pi / m)) for m in ms])
    gap = outer - eps  # the true epsilon lies in [eps, outer]
    assert np.all(gap > 0)
    assert np.all(np.diff(gap) < 0) and gap[-1] < gap[0] / 10
    # spread over the orientation shrinks too
    spread = [np.ptp([_eps(m, p * 2 * np.pi / m) for p in (0, 0.25, 0.5, 0.75)]) for m in ms[:3]]
    assert spread[0] > spread[1] > spread[2]


def test_a_bad_phase_is_a_clear_error():
    p, n, L = _three_finger_grasp()
    with pytest.raises(WrenchInputError, match=r"phase: expected .* shape \(3,\)"):
        primitive_wrenches(p, n, char_length=L, phase=[0.1, 0.2])
    with pytest.raises(WrenchInputError, match="phase: expected a finite angle"):
        friction_cone_edges(n, phase=np.nan)


def test_a_phase_equals_turning_the_first_tangent():
    rng = np.random.default_rng(5)
    n = rng.standard_normal((6, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    phase = rng.uniform(-np.pi, np.pi, 6)
    t1, t2 = tangent_basis(n)
    turned = np.cos(phase)[:, None] * t1 + np.sin(phase)[:, None] * t2
    by_phase = friction_cone_edges(n, MU, 8, phase=phase)
    np.testing.assert_allclose(by_phase, friction_cone_edges(n, MU, 8, tangents=turned), atol=1e-14)


def test_contacts_pass_the_phase_to_the_wrench_space():
    from taskgrasp.sim.contacts import Contacts

    p, n, L = _three_finger_grasp()
    c = Contacts(p, n, np.zeros(3), ("a", "b", "c"), np.zeros(3, bool), np.ones(3, bool))
    for phase in (0.0, 0.3):
        gws = c.wrench_space(L, mu=MU, m=8, phase=phase)
        assert gws.epsilon == _eps(8, phase)
    assert c.wrench_space(L, mu=MU, m=8, phase=0.3).epsilon != _eps(8, 0.0)
