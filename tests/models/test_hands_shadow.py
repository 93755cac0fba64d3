"""Shadow hand converted from the gymnasium-robotics MJCF: joints, limits, couplings and
kinematics against mujoco (read independently here), pinocchio model, eigengrasps."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from taskgrasp.models.hands import HANDS, HandInputError, JointLimitError, shadow_hand
from taskgrasp.models.hands.shadow import shadow_mjcf_path


@pytest.fixture(scope="module")
def hand():
    return shadow_hand()


@pytest.fixture(scope="module")
def mj():
    """The MJCF compiled here, independently of the converter."""
    m = mujoco.MjModel.from_xml_path(shadow_mjcf_path())
    return m, mujoco.MjData(m)


def mj_joints(m):
    out = []
    for j in range(m.njnt):
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE:
            name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j).removeprefix("robot0:")
            out.append((name, *m.jnt_range[j]))
    return out


def test_joint_count_names_limits_match_mjcf(hand, mj):
    m, _ = mj
    ref = mj_joints(m)
    assert HANDS["shadow"] is shadow_hand
    assert hand.n_joints == 24 == len(ref)
    assert hand.joint_names == tuple(r[0] for r in ref)
    np.testing.assert_array_equal(hand.lower, [r[1] for r in ref])
    np.testing.assert_array_equal(hand.upper, [r[2] for r in ref])
    assert len(hand.extra["finger_joints"]) == 22  # dissertation: D = 22 without the wrist
    assert hand.n_motors == m.nu == 20


def test_couplings_match_the_tendons_in_the_xml(hand):
    # read shared.xml as text (not through the converter or mujoco)
    path = os.path.join(os.path.dirname(shadow_mjcf_path()), "shared.xml")
    ref = {}
    for fixed in ET.parse(path).getroot().iter("fixed"):
        if fixed.get("name", "").endswith("J1c"):
            (j0, c0), (j1, c1) = ((e.get("joint"), float(e.get("coef"))) for e in fixed)
            ref[j0.removeprefix("robot0:")] = (j1.removeprefix("robot0:"), -c1 / c0)
    assert len(ref) == 4
    got = {c.follower: (c.leader, c.ratio) for c in hand.couplings}
    assert got.keys() == ref.keys()
    for k, (leader, ratio) in ref.items():
        assert got[k][0] == leader and got[k][1] == pytest.approx(ratio, rel=1e-12)
    # the motor map applies them: FFJ0 follows FFJ1
    m = np.zeros(hand.n_motors)
    m[hand.motor_names.index("FFJ1")] = 0.5
    q = hand.joints_from_motors(m)
    assert q[hand.joint_index("FFJ0")] == pytest.approx(0.5 * ref["FFJ0"][1])


def _mj_pose(m, d, body):
    b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "robot0:" + body)
    T = np.eye(4)
    T[:3, :3] = d.xmat[b].reshape(3, 3)
    T[:3, 3] = d.xpos[b]
    return T


def test_fk_equals_mujoco(hand, mj):
    m, d = mj
    rng = np.random.default_rng(11)
    for _ in range(20):
        q = rng.uniform(hand.lower, hand.upper)
        d.qpos[:] = 0
        for name, v in zip(hand.joint_names, q, strict=True):
            d.qpos[
                m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "robot0:" + name)]
            ] = v
        mujoco.mj_kinematics(m, d)
        T_root = np.linalg.inv(_mj_pose(m, d, "forearm"))
        poses = hand.fk(q)
        for link, T in poses.items():
            np.testing.assert_allclose(T, T_root @ _mj_pose(m, d, link), atol=1e-9)
        # fingertip frames = far ends of the distal capsules as mujoco places them
        for k, f in enumerate(("ff", "mf", "rf", "lf", "th")):
            g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"robot0:C_{f}distal")
            r, half = m.geom_size[g][:2]
            tip = d.geom_xpos[g] + d.geom_xmat[g].reshape(3, 3)[:, 2] * (half + r)
            ref = (T_root @ np.r_[tip, 1.0])[:3]
            np.testing.assert_allclose(hand.fingertip_positions(q)[k], ref, atol=1e-9)


def test_collision_primitives_are_the_mjcf_capsules_and_boxes(hand, mj):
    m, _ = mj
    n_prim = sum(
        1
        for g in range(m.ngeom)
        if m.geom_group[g] == 4
        and int(m.geom_type[g])
        in (int(mujoco.mjtGeom.mjGEOM_CAPSULE), int(mujoco.mjtGeom.mjGEOM_BOX))
    )
    kinds = [s.kind for s in hand.shapes]
    assert set(kinds) <= {"capsule", "box"}
    assert len(kinds) == n_prim + 1  # + the forearm mesh's bounding box


def test_pinocchio_model_matches(hand):
    import pinocchio as pin

    from taskgrasp.models.hands import hand_pinocchio_model

    pm = hand_pinocchio_model(hand)
    pd = pm.createData()
    assert pm.nq == 24
    rng = np.random.default_rng(5)
    for _ in range(5):
        q = rng.uniform(hand.lower, hand.upper)
        qp = np.zeros(pm.nq)
        for name, v in zip(hand.joint_names, q, strict=True):
            jid = pm.getJointId(name)
            qp[pm.joints[jid].idx_q] = v
            assert pm.lowerPositionLimit[pm.joints[jid].idx_q] == pytest.approx(
                hand.lower[hand.joint_index(name)]
            )
        pin.forwardKinematics(pm, pd, qp)
        pin.updateFramePlacements(pm, pd)
        for link, T in hand.fk(q).items():
            np.testing.assert_allclose(
                pd.oMf[pm.getFrameId(link, pin.BODY)].homogeneous, T, atol=1e-9
            )


def test_eigengrasps(hand):
    E = hand.eigengrasps
    assert E.shape == (2, 24)
    np.testing.assert_allclose(np.linalg.norm(E, axis=1), 1.0)
    assert "not published" in hand.eigengrasp_source
    assert np.all(E[:, :2] == 0)  # no wrist motion
    # E1 closes the hand: fingertips approach the palm face; thumb approaches the middle finger
    palm = hand.frame_pose(hand.zero(), "palm_center")[:3, 3]
    tips0 = hand.fingertip_positions(hand.eigengrasp_posture([0.0, 0.0]))
    tips1 = hand.fingertip_positions(hand.eigengrasp_posture([2.0, 0.0]))
    d0, d1 = (np.linalg.norm(t[:4] - palm, axis=1) for t in (tips0, tips1))
    assert np.all(d1 < d0)
    assert np.linalg.norm(tips1[4] - tips1[1]) < np.linalg.norm(tips0[4] - tips0[1])
    # E2 spreads: index-to-little distance grows
    tips2 = hand.fingertip_positions(hand.eigengrasp_posture([0.0, 0.5]))
    assert np.linalg.norm(tips2[0] - tips2[3]) > np.linalg.norm(tips0[0] - tips0[3]) + 0.01
    # E1 respects the J0/J1 coupling
    for c in hand.couplings:
        i, j = hand.joint_index(c.follower), hand.joint_index(c.leader)
        assert E[0, i] == pytest.approx(c.ratio * E[0, j])


def test_bad_input(hand):
    q = hand.zero()
    q[hand.joint_index("THJ0")] = 0.5
    with pytest.raises(JointLimitError, match="THJ0"):
        hand.fk(q)
    with pytest.raises(HandInputError, match=r"shape \(24,\)"):
        hand.fk(np.zeros(22))
    with pytest.raises(HandInputError, match="2 finite"):
        hand.eigengrasp_posture([np.nan, 0.0])


def test_pinocchio_mimic_model_applies_the_couplings(hand):
    import pinocchio as pin

    from taskgrasp.models.hands import hand_pinocchio_model

    pm = hand_pinocchio_model(hand, mimic=True)
    assert pm.nq == 20
    pd = pm.createData()
    followers = {c.follower for c in hand.couplings}
    m = np.random.default_rng(8).uniform(0.0, 1.0, hand.n_motors) * 0.5
    q = hand.joints_from_motors(m)  # amplitudes small enough that no follower is clipped
    qp = np.zeros(pm.nq)
    for name, v in zip(hand.joint_names, q, strict=True):
        if name not in followers:
            qp[pm.joints[pm.getJointId(name)].idx_q] = v
    pin.forwardKinematics(pm, pd, qp)
    pin.updateFramePlacements(pm, pd)
    for link, T in hand.fk(q).items():
        np.testing.assert_allclose(pd.oMf[pm.getFrameId(link, pin.BODY)].homogeneous, T, atol=1e-9)
