import numpy as np
import pytest

from taskgrasp.wrench import (
    WrenchInputError,
    cone_edges_local,
    friction_cone_edges,
    primitive_wrenches,
    tangent_basis,
)


def _unit(rng, n):
    v = rng.standard_normal((n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def test_local_edges_have_unit_normal_component_and_mu_tangent():
    e = cone_edges_local(mu=0.7, m=8)
    assert e.shape == (8, 3)
    np.testing.assert_allclose(e[:, 2], 1.0)
    np.testing.assert_allclose(np.linalg.norm(e[:, :2], axis=1), 0.7)
    ang = np.unwrap(np.arctan2(e[:, 1], e[:, 0]))
    np.testing.assert_allclose(np.diff(ang), 2 * np.pi / 8)


def test_object_frame_edges_lie_on_the_cone_boundary():
    rng = np.random.default_rng(1)
    n = _unit(rng, 5)
    mu = np.array([0.2, 0.5, 1.0, 1.5, 0.9])
    f = friction_cone_edges(n, mu, m=6)
    assert f.shape == (5, 6, 3)
    np.testing.assert_allclose(np.einsum("nmk,nk->nm", f, n), 1.0, atol=1e-14)
    tang = f - n[:, None, :]
    np.testing.assert_allclose(np.linalg.norm(tang, axis=2), mu[:, None] + 0 * tang[..., 0])
    # consecutive tangential parts are 60 degrees apart
    cosang = np.einsum("nmk,nmk->nm", tang, np.roll(tang, -1, axis=1)) / mu[:, None] ** 2
    np.testing.assert_allclose(cosang, np.cos(2 * np.pi / 6), atol=1e-12)


def test_tangent_basis_is_right_handed_and_follows_given_tangent():
    rng = np.random.default_rng(2)
    n = _unit(rng, 7)
    t1, t2 = tangent_basis(n)
    np.testing.assert_allclose(np.cross(t1, t2), n, atol=1e-14)
    np.testing.assert_allclose(np.einsum("ij,ij->i", t1, n), 0.0, atol=1e-14)
    hint = rng.standard_normal((7, 3))
    u1, _ = tangent_basis(n, hint)
    proj = hint - np.einsum("ij,ij->i", hint, n)[:, None] * n
    np.testing.assert_allclose(u1, proj / np.linalg.norm(proj, axis=1, keepdims=True))
    with pytest.raises(WrenchInputError, match="parallel"):
        tangent_basis(n[:1], 2.0 * n[:1])


def test_soft_finger_adds_two_pure_torsion_edges():
    p = np.array([[0.03, 0.01, 0.0], [-0.03, 0.0, 0.01]])
    n = -p / np.linalg.norm(p, axis=1, keepdims=True)
    L, g = 0.05, 0.004
    w = primitive_wrenches(p, n, char_length=L, mu=0.5, m=8, torsional_friction=g)
    assert w.shape == (2, 10, 6)
    tors = w[:, 8:, :]
    np.testing.assert_allclose(tors[:, :, :3], np.repeat(n[:, None, :], 2, axis=1))
    base = np.cross(p, n) / L
    along = np.einsum("ijk,ik->ij", tors[:, :, 3:] - base[:, None, :], n)
    np.testing.assert_allclose(along, [[g / L, -g / L]] * 2)


@pytest.mark.parametrize("mu", [0.0, -0.1, np.nan, np.inf])
def test_bad_friction_is_rejected(mu):
    with pytest.raises(WrenchInputError, match="mu"):
        friction_cone_edges([[0.0, 0.0, 1.0]], mu)


@pytest.mark.parametrize("m", [2, 0, 8.5, True])
def test_bad_edge_count_is_rejected(m):
    with pytest.raises(WrenchInputError, match="m:"):
        cone_edges_local(1.0, m)
