import numpy as np
import pytest

from taskgrasp.wrench import (
    WrenchInputError,
    characteristic_length,
    cone_edges_local,
    contact_frames,
    grasp_matrix,
    primitive_wrenches,
)


@pytest.fixture
def contacts():
    rng = np.random.default_rng(3)
    p = rng.uniform(-0.04, 0.04, size=(4, 3))
    n = -p / np.linalg.norm(p, axis=1, keepdims=True)
    return p, n


def test_grasp_matrix_maps_local_edges_to_primitive_wrenches(contacts):
    p, n = contacts
    com, L, mu, m = np.array([0.002, -0.001, 0.003]), 0.06, 0.8, 8
    G = grasp_matrix(p, n, char_length=L, com=com)
    assert G.shape == (6, 12)
    e = cone_edges_local(mu, m)  # (m, 3) in (t1, t2, n)
    w = primitive_wrenches(p, n, char_length=L, com=com, mu=mu, m=m)
    for i in range(4):
        np.testing.assert_allclose((G[:, 3 * i : 3 * i + 3] @ e.T).T, w[i], atol=1e-15)


def test_torque_is_about_the_com_and_scaled_by_char_length(contacts):
    p, n = contacts
    com, L = np.array([0.01, 0.0, -0.02]), 0.05
    w = primitive_wrenches(p, n, char_length=L, com=com, mu=0.5, m=4)
    f = w[..., :3]
    np.testing.assert_allclose(w[..., 3:], np.cross((p - com)[:, None, :], f) / L, atol=1e-15)


def test_soft_finger_grasp_matrix_column(contacts):
    p, n = contacts
    G = grasp_matrix(p, n, char_length=0.1, soft_finger=True)
    assert G.shape == (6, 16)
    np.testing.assert_allclose(G[:3, 3::4], 0.0)
    np.testing.assert_allclose(G[3:, 3::4].T, n / 0.1)


def test_contact_frames_are_rotations(contacts):
    _, n = contacts
    R = contact_frames(n)
    np.testing.assert_allclose(
        R @ R.transpose(0, 2, 1), np.broadcast_to(np.eye(3), R.shape), atol=1e-14
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0)
    np.testing.assert_allclose(R[:, :, 2], n)


def test_translation_of_points_and_com_together_changes_nothing(contacts):
    p, n = contacts
    t = np.array([0.3, -0.2, 1.0])
    a = primitive_wrenches(p, n, char_length=0.05, com=(0, 0, 0))
    b = primitive_wrenches(p + t, n, char_length=0.05, com=t)
    np.testing.assert_allclose(a, b, atol=1e-14)


def test_characteristic_length_is_largest_com_distance():
    pts = np.array([[0.05, 0, 0], [0, -0.03, 0], [0, 0, 0.02]])
    assert characteristic_length(pts) == pytest.approx(0.05)
    assert characteristic_length(pts, com=(0.03, 0, 0)) == pytest.approx(np.hypot(0.03, 0.03))


def test_normalize_rule(contacts):
    p, n = contacts
    a = primitive_wrenches(p, n, char_length=0.05)
    b = primitive_wrenches(p, 3.0 * n, char_length=0.05, normalize=True)
    np.testing.assert_allclose(a, b, atol=1e-15)
    # within 1e-6 of unit length is accepted (and renormalised)
    c = primitive_wrenches(p, n * (1 + 5e-7), char_length=0.05)
    np.testing.assert_allclose(a, c, atol=1e-15)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"points": np.zeros((3, 2))}, "points: expected shape"),
        ({"normals": np.ones((2, 3)) / np.sqrt(3)}, "normals: expected 3 rows"),
        ({"points": [[np.nan, 0, 0], [0, 1, 0], [0, 0, 1]]}, "points: expected finite"),
        ({"normals": [[np.inf, 0, 0], [0, 1, 0], [0, 0, 1]]}, "normals: expected finite"),
        ({"normals": [[2.0, 0, 0], [0, 1, 0], [0, 0, 1]]}, "expected unit vectors"),
        ({"normals": [[0.0, 0, 0], [0, 1, 0], [0, 0, 1]]}, "zero length"),
        ({"char_length": 0.0}, "char_length"),
        ({"char_length": -1.0}, "char_length"),
        ({"com": (0.0, 0.0)}, "com"),
        ({"mu": [0.5, 0.5]}, "mu"),
    ],
)
def test_malformed_inputs_are_rejected(kwargs, match):
    args = {
        "points": np.eye(3) * 0.02,
        "normals": -np.eye(3),
        "char_length": 0.05,
    }
    args.update(kwargs)
    with pytest.raises(WrenchInputError, match=match):
        primitive_wrenches(args.pop("points"), args.pop("normals"), **args)


def test_outward_normals_are_detected():
    p = np.array([[0.02, 0, 0], [-0.02, 0.001, 0], [0, 0.02, 0.001]])
    n = p / np.linalg.norm(p, axis=1, keepdims=True)  # outward
    with pytest.raises(WrenchInputError, match="inward"):
        primitive_wrenches(p, n, char_length=0.05)
    w = primitive_wrenches(p, n, char_length=0.05, check_inward=False)  # internal grasp
    assert w.shape == (3, 8, 6)
