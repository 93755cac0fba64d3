"""The parallel jaw on antipodal pad placements: contacts where the geometry puts them.

A box of 0.08 x 0.06 x 0.04 m centred at the origin: every antipodal pair of its surface joins
two opposite faces, so the jaw closed on it stops with one contact on each pad, on those faces,
with opposite normals, and the pads' opening equals the box's width along the closing axis.
"""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.planning.antipodal import (
    PAD_TORSION,
    AntipodalPair,
    antipodal_wrist_poses,
    jaw_poses,
)
from taskgrasp.planning.thumb import PlanningInputError
from taskgrasp.sim import autograsp, evaluate_candidate
from taskgrasp.sim.autograsp import CONTACT_TOL

BOX = np.array([0.08, 0.06, 0.04])


@pytest.fixture(scope="module")
def box():
    from taskgrasp.models.objects import get_object

    obj = get_object("box")
    verts = np.concatenate([p.vertices for p in obj.parts])
    np.testing.assert_allclose(verts.max(0) - verts.min(0), BOX, atol=1e-12)
    return obj


def _pair_along_y() -> AntipodalPair:
    half = BOX[1] / 2
    p, q = np.array([0.0, -half, 0.0]), np.array([0.0, half, 0.0])
    n = np.array([0.0, -1.0, 0.0])
    return AntipodalPair(p, q, n, -n, -n, float(BOX[1]), 0.0)


def test_jaw_on_a_box_touches_both_faces_with_opposite_normals(hands, box):
    """Closing axis (wrist x) +y, approach (wrist z) -z, pad depth (wrist y) +x: contacts on
    the faces y = -0.03 and y = +0.03, inward normals +y and -y, inside the overlap of the pad
    (0.022 m along x, 0.040 m along z, centred on the pair) and the face, each pad stopped at
    the half width."""
    hand = hands["parallel_jaw"]
    (T,) = jaw_poses(hand, _pair_along_y(), [np.pi / 2])
    np.testing.assert_allclose(T[:3, :3], [[0, 1, 0], [1, 0, 0], [0, 0, -1]], atol=1e-12)
    result = autograsp(hand, box, T, hand.upper)
    assert result.success and set(result.stopped.values()) == {"contact"}
    c = result.contacts
    assert sorted(c.links) == ["left_finger", "right_finger"]
    half = BOX[1] / 2
    for point, normal in zip(c.points, c.normals, strict=True):
        side = np.sign(point[1])
        assert abs(point[1]) == pytest.approx(half, abs=1e-6)  # on a y face
        np.testing.assert_allclose(normal, [0.0, -side, 0.0], atol=1e-9)  # inward
        # within the pad (x in +-0.011, z in +-0.020) and the face (x in +-0.04, z in +-0.02)
        assert abs(point[0]) <= 0.011 + 1e-6 and abs(point[2]) <= 0.02 + 1e-6
    assert c.normals[0] @ c.normals[1] == pytest.approx(-1.0, abs=1e-12)
    # each pad's joint is its inner face's distance from the centre plane: the half width
    for finger in ("left_finger", "right_finger"):
        assert result.q[hand.joint_index(finger)] == pytest.approx(half, abs=CONTACT_TOL)
    _, quality = evaluate_candidate(hand, box, T, hand.upper, torsional_friction=PAD_TORSION)
    assert quality.force_closure and quality.epsilon > 0.0 and quality.n_contacts == 2


def test_antipodal_wrist_poses_on_a_box_give_two_pad_grasps(hands, box):
    hand = hands["parallel_jaw"]
    poses = antipodal_wrist_poses(hand, box, np.random.default_rng(0), 40, clearance=0.002)
    assert poses.shape == (40, 4, 4)
    two = 0
    for T in poses:
        result = autograsp(hand, box, T, hand.upper)
        c = result.contacts
        if sorted(c.links) != ["left_finger", "right_finger"]:
            continue
        two += 1
        assert c.normals[0] @ c.normals[1] == pytest.approx(-1.0, abs=1e-9)
        # the opening is the box's size along the closing axis (wrist x) up to the tolerance
        axis = np.abs(T[:3, 0])
        assert np.max(axis) == pytest.approx(1.0, abs=1e-9)  # along a box axis
        width = (
            result.q[hand.joint_index("left_finger")] + result.q[hand.joint_index("right_finger")]
        )
        assert width == pytest.approx(BOX[int(np.argmax(axis))], abs=2 * CONTACT_TOL)
    assert two >= 36  # most candidates are real two-pad grasps


def test_antipodal_wrist_poses_refuse_another_hand(hands, box):
    with pytest.raises(PlanningInputError, match="parallel jaw"):
        antipodal_wrist_poses(hands["barrett"], box, np.random.default_rng(0), 3)
