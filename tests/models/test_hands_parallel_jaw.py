"""Robotiq-2F-85-like parallel jaw: 85 mm stroke, symmetric pads, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.models.hands import HANDS, HandInputError, JointLimitError, parallel_jaw


@pytest.fixture(scope="module")
def jaw():
    return parallel_jaw()


def pad_gap(jaw, q):
    """Distance between the pads' inner faces, measured on the collision boxes."""
    (_, T0), (s_left, Tl), (s_right, Tr) = jaw.shape_poses(q)
    inner_left = Tl[:3, 3] + Tl[:3, 0] * s_left.size[0] / 2
    inner_right = Tr[:3, 3] - Tr[:3, 0] * s_right.size[0] / 2
    return inner_right[0] - inner_left[0]


def test_stroke_is_85_mm(jaw):
    assert HANDS["parallel_jaw"] is parallel_jaw
    assert jaw.n_joints == 2 and jaw.n_motors == 1
    np.testing.assert_allclose(jaw.upper, [0.0425, 0.0425])
    assert pad_gap(jaw, jaw.upper) == pytest.approx(0.085, abs=1e-12)
    assert pad_gap(jaw, jaw.lower) == pytest.approx(0.0, abs=1e-12)
    for w in np.linspace(0, 0.085, 7):
        q = jaw.joints_from_motors([w])
        assert pad_gap(jaw, q) == pytest.approx(w, abs=1e-12)
        tips = jaw.fingertip_positions(q)
        assert np.linalg.norm(tips[1] - tips[0]) == pytest.approx(w, abs=1e-12)


def test_pad_frames_face_each_other(jaw):
    q = jaw.joints_from_motors([0.05])
    Tl, Tr = (jaw.frame_pose(q, n) for n in jaw.fingertip_frames)
    np.testing.assert_allclose(Tl[:3, 2], [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(Tr[:3, 2], [-1, 0, 0], atol=1e-15)
    d = Tr[:3, 3] - Tl[:3, 3]
    assert d @ Tl[:3, 2] > 0


def test_bad_input(jaw):
    with pytest.raises(JointLimitError, match="left_finger"):
        jaw.check_q([0.05, 0.01])
    with pytest.raises(HandInputError, match=r"shape \(1,\)"):
        jaw.joints_from_motors([0.01, 0.02])
    with pytest.raises(HandInputError, match="finite"):
        jaw.joints_from_motors([np.nan])
    with pytest.raises(JointLimitError, match="left_finger"):
        jaw.joints_from_motors([0.1], clip=False)
    np.testing.assert_allclose(jaw.joints_from_motors([0.1]), jaw.upper)
    with pytest.raises(HandInputError, match=r"shape \(2,\)"):
        jaw.fk(np.zeros((2, 1)))
