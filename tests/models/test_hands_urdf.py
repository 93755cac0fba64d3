"""URDF export: pybullet loads every hand and its link poses equal the numpy FK."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest
from scipy.spatial.transform import Rotation

from taskgrasp.models.hands import HANDS, hand_pinocchio_model, hand_urdf, write_hand_urdf


def _hand(name):
    return HANDS[name]()


@pytest.fixture(scope="module")
def client():
    cid = p.connect(p.DIRECT)
    yield cid
    p.disconnect(cid)


@pytest.mark.parametrize("capsules", ["native", "cylinder_spheres"])
@pytest.mark.parametrize("name", sorted(HANDS))
def test_pybullet_link_poses_equal_numpy_fk(name, capsules, client, tmp_path):
    hand = _hand(name)
    path = write_hand_urdf(hand, tmp_path / f"{name}.urdf", capsules=capsules)
    body = p.loadURDF(str(path), useFixedBase=True, physicsClientId=client)
    try:
        n = p.getNumJoints(body, physicsClientId=client)
        info = [p.getJointInfo(body, i, physicsClientId=client) for i in range(n)]
        joint_index = {i[1].decode(): i[0] for i in info}
        link_index = {i[12].decode(): i[0] for i in info}
        movable = [i[1].decode() for i in info if i[2] != p.JOINT_FIXED]
        assert sorted(movable) == sorted(hand.joint_names)
        assert n == len(hand.joints) + len(hand.frames)
        for jn, lo, hi in zip(hand.joint_names, hand.lower, hand.upper, strict=True):
            ji = info[joint_index[jn]]
            assert (ji[8], ji[9]) == pytest.approx((lo, hi), abs=1e-12)
        rng = np.random.default_rng(2)
        for _ in range(5):
            q = rng.uniform(hand.lower, hand.upper)
            for jn, v in zip(hand.joint_names, q, strict=True):
                p.resetJointState(body, joint_index[jn], v, physicsClientId=client)
            poses = hand.fk(q)
            for ln, li in link_index.items():
                s = p.getLinkState(body, li, computeForwardKinematics=True, physicsClientId=client)
                T = np.eye(4)
                T[:3, :3] = Rotation.from_quat(s[5]).as_matrix()
                T[:3, 3] = s[4]
                ref = poses[ln] if ln in poses else hand.frame_pose(q, ln)
                np.testing.assert_allclose(T, ref, atol=1e-6, err_msg=f"{name} link {ln}")
        # the collision primitives were loaded
        shapes = p.getCollisionShapeData(body, -1, physicsClientId=client)
        count = len(shapes) + sum(
            len(p.getCollisionShapeData(body, i, physicsClientId=client)) for i in range(n)
        )
        per_capsule = 1 if capsules == "native" else 3
        expected = sum(per_capsule if s.kind == "capsule" else 1 for s in hand.shapes)
        assert count == expected
    finally:
        p.removeBody(body, physicsClientId=client)


def test_barrett_pinocchio_matches_fk():
    import pinocchio as pin

    hand = HANDS["barrett"]()
    pm = hand_pinocchio_model(hand)
    pd = pm.createData()
    q = np.random.default_rng(4).uniform(hand.lower, hand.upper)
    qp = np.zeros(pm.nq)
    for jn, v in zip(hand.joint_names, q, strict=True):
        qp[pm.joints[pm.getJointId(jn)].idx_q] = v
    pin.forwardKinematics(pm, pd, qp)
    pin.updateFramePlacements(pm, pd)
    for ln, T in hand.fk(q).items():
        np.testing.assert_allclose(pd.oMf[pm.getFrameId(ln, pin.BODY)].homogeneous, T, atol=1e-12)
    tip = pd.oMf[pm.getFrameId("f3_tip", pin.BODY)].homogeneous
    np.testing.assert_allclose(tip, hand.frame_pose(q, "f3_tip"), atol=1e-12)


def test_urdf_text_has_mimic_and_limits():
    text = hand_urdf(HANDS["barrett"]())
    assert text.count("<mimic") == 4
    assert text.count('type="revolute"') == 8
    with pytest.raises(ValueError, match="capsules"):
        hand_urdf(HANDS["barrett"](), capsules="mesh")
