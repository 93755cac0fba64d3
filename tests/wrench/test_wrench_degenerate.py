"""Every degenerate input gives a specific exception (never a silent 0)."""

import numpy as np
import pytest
import scipy.spatial
from _wrench_testlib import CHAR_LENGTH, random_grasp

import taskgrasp.wrench.hull as hull_mod
from taskgrasp.wrench import (
    DegenerateGraspError,
    GraspWrenchSpace,
    WrenchInputError,
    WrenchSpaceTooLargeError,
    primitive_wrenches,
)


@pytest.mark.parametrize("n_contacts", [0, 1])
def test_fewer_than_two_contacts(n_contacts):
    p = np.array([[0.02, 0.0, 0.0]])[:n_contacts]
    n = np.array([[-1.0, 0.0, 0.0]])[:n_contacts]
    with pytest.raises(DegenerateGraspError, match="contact") as exc:
        GraspWrenchSpace.from_contacts(p, n, char_length=0.05)
    assert exc.value.reason == "too_few_contacts"


def test_two_hard_fingers_cannot_resist_torque_about_their_axis():
    p = np.array([[0.05, 0, 0], [-0.05, 0, 0]])
    with pytest.raises(DegenerateGraspError) as exc:
        GraspWrenchSpace.from_contacts(p, -p / 0.05, char_length=0.05)
    assert exc.value.reason == "rank_deficient" and exc.value.rank == 5
    # ... while two soft fingers can
    g = GraspWrenchSpace.from_contacts(p, -p / 0.05, char_length=0.05, torsional_friction=0.005)
    assert g.force_closure


def test_collinear_contacts():
    rng = np.random.default_rng(61)
    p = np.c_[np.zeros(4), np.zeros(4), np.linspace(-0.03, 0.03, 4)] + [0.01, 0.0, 0.0]
    n = rng.standard_normal((4, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    with pytest.raises(DegenerateGraspError) as exc:
        GraspWrenchSpace.from_contacts(p, n, char_length=0.05, check_inward=False)
    assert exc.value.reason == "rank_deficient" and exc.value.rank == 5


def test_parallel_normals_give_a_flat_hull():
    p = np.array([[0.01, 0.0, -0.02], [-0.01, 0.01, -0.02], [-0.01, -0.01, -0.02]])
    n = np.tile([0.0, 0.0, 1.0], (3, 1))
    with pytest.raises(DegenerateGraspError, match="parallel") as exc:
        GraspWrenchSpace.from_contacts(p, n, char_length=0.03)
    assert exc.value.reason == "rank_deficient"


@pytest.mark.parametrize("thickness", [0.0, 1e-13])
def test_zero_volume_point_sets(thickness):
    rng = np.random.default_rng(62)
    x = rng.standard_normal((40, 6))
    x[:, 5] = x[:, :5] @ rng.standard_normal(5) + thickness * rng.standard_normal(40)
    with pytest.raises(DegenerateGraspError) as exc:
        GraspWrenchSpace(x)
    assert exc.value.reason == "rank_deficient"


def test_qhull_failure_is_wrapped(monkeypatch):
    def fail(points, **kwargs):
        raise scipy.spatial.QhullError("QH6271 simulated precision error")

    monkeypatch.setattr(hull_mod, "ConvexHull", fail)
    p, n = random_grasp(np.random.default_rng(63), 4, require_force_closure=False)
    with pytest.raises(DegenerateGraspError, match="QH6271") as exc:
        GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH)
    assert exc.value.reason == "qhull"


def test_fast_qhull_falls_back_to_default_options(monkeypatch):
    p, n = random_grasp(np.random.default_rng(66), 4)
    calls = []
    real = hull_mod.ConvexHull

    def flaky(points, qhull_options=None):
        calls.append(qhull_options)
        if qhull_options is not None:
            raise scipy.spatial.QhullError("QH6235 simulated precision error without merging")
        return real(points)

    monkeypatch.setattr(hull_mod, "ConvexHull", flaky)
    g = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH)
    assert calls == [hull_mod.FAST_QHULL_OPTIONS, None] and g.force_closure


def test_degenerate_error_survives_pickling():
    import pickle

    e = pickle.loads(pickle.dumps(DegenerateGraspError("x", reason="qhull", rank=4)))
    assert (str(e), e.reason, e.rank) == ("x", "qhull", 4)


def test_linf_size_cap():
    p, n = random_grasp(np.random.default_rng(64), 5)
    w = primitive_wrenches(p, n, char_length=CHAR_LENGTH)
    with pytest.raises(WrenchSpaceTooLargeError, match="max_points"):
        GraspWrenchSpace.from_primitive_wrenches(w, norm="linf", max_points=1000)


@pytest.mark.parametrize(
    "points, match",
    [
        (np.zeros((5, 5)), r"shape \(n, 6\)"),
        ([[0, 0, 0, 0, 0, np.inf]] * 8, "finite"),
        ("abc", "numeric"),
    ],
)
def test_malformed_gws_points(points, match):
    with pytest.raises(WrenchInputError, match=match):
        GraspWrenchSpace(points)


def test_malformed_primitive_and_norm():
    with pytest.raises(WrenchInputError, match="primitive"):
        GraspWrenchSpace.from_primitive_wrenches(np.zeros((3, 8, 5)))
    with pytest.raises(WrenchInputError, match="primitive"):
        GraspWrenchSpace.from_primitive_wrenches(np.full((3, 8, 6), np.nan))
    with pytest.raises(WrenchInputError, match="norm"):
        GraspWrenchSpace.from_primitive_wrenches(np.ones((3, 8, 6)), norm="l2")


def test_membership_and_gauge_inputs():
    p, n = random_grasp(np.random.default_rng(65), 4)
    g = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH)
    with pytest.raises(WrenchInputError, match="k"):
        g.contains(np.zeros(6), k=0.0)
    with pytest.raises(WrenchInputError, match="wrenches"):
        g.gauge(np.zeros((2, 7)))
    assert g.gauge(np.zeros(6)) == 0.0 and g.contains(np.zeros(6)) is True
