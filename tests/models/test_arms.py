"""Arm models: PUMA 560 dynamics against roboticstoolbox-python and MODELS.md, FANUC kinematics
against the public description's joint origins, URDF export against pybullet."""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

from taskgrasp.models.arms import (
    ARMS,
    Payload,
    arm_urdf,
    build_arm,
    fanuc_lrmate200ic,
    fk_dh,
    puma560,
    write_arm_urdf,
)
from taskgrasp.models.arms.fanuc_lrmate200ic import ARM_MASS


def _rtb_puma(*, motor_and_friction: bool, like: bool = True):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import roboticstoolbox as rtb

        robot = rtb.models.DH.Puma560()
    spec = puma560()
    if not motor_and_friction:
        robot = robot.nofriction(coulomb=True, viscous=True)
        for link in robot.links:
            link.Jm = 0.0
    elif like:  # the toolbox carries more digits of G than MODELS.md: compare like with like
        for link, gear in zip(robot.links, spec.gear_ratio, strict=True):
            link.G = gear
        robot.delete_rne()
    return robot


def _random_states(seed: int, n: int):
    rng = np.random.default_rng(seed)
    return (
        rng.uniform(-np.pi, np.pi, (n, 6)),
        rng.uniform(-3, 3, (n, 6)),
        rng.uniform(-5, 5, (n, 6)),
    )


def test_puma_gravity_at_qn_matches_models_md_check_value():
    arm = build_arm(puma560(pedestal=False))
    qn = np.array(arm.spec.named_poses["qn"])
    tau = pin.rnea(arm.model, arm.data, qn, np.zeros(6), np.zeros(6))
    np.testing.assert_allclose(tau, [0, 31.64, 6.035, 0, 0.028, 0], atol=5e-3)


def test_puma_rnea_equals_roboticstoolbox_without_motor_and_friction():
    robot = _rtb_puma(motor_and_friction=False)
    arm = build_arm(puma560())
    q, qd, qdd = _random_states(0, 50)
    ours = np.stack([pin.rnea(arm.model, arm.data, *s) for s in zip(q, qd, qdd, strict=True)])
    theirs = robot.rne(q, qd, qdd)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9)


def test_puma_rnea_equals_roboticstoolbox_with_motor_inertia_and_friction():
    robot = _rtb_puma(motor_and_friction=True)
    arm = build_arm(puma560(), motor_inertia=True, friction=True)
    q, qd, qdd = _random_states(1, 50)
    ours = np.stack(
        [pin.rnea(arm.model, arm.data, *s) for s in zip(q, qd, qdd, strict=True)]
    ) + arm.friction_torque(qd)
    np.testing.assert_allclose(ours, robot.rne(q, qd, qdd), rtol=0, atol=1e-9)


def test_toolbox_gear_ratios_differ_from_models_md_in_the_last_digits():
    """Documents why the like-with-like test copies G: rtb has -62.6111, MODELS.md -62.61."""
    robot = _rtb_puma(motor_and_friction=True, like=False)
    gears = np.array([link.G for link in robot.links])
    np.testing.assert_allclose(gears, puma560().gear_ratio, rtol=2e-4)
    assert not np.allclose(gears, puma560().gear_ratio, rtol=0, atol=1e-6)


def test_puma_fk_matches_roboticstoolbox():
    robot = _rtb_puma(motor_and_friction=False)
    spec = puma560().with_dh(d=(robot.links[0].d, 0.0, 0.15005, 0.4318, 0.0, 0.0))
    arm = build_arm(spec)
    q, _, _ = _random_states(2, 20)
    for qk in q:
        np.testing.assert_allclose(arm.fk(qk), robot.fkine(qk).A, atol=1e-12)
        np.testing.assert_allclose(fk_dh(spec, qk), arm.fk(qk), atol=1e-12)


# --- FANUC LR Mate 200iC: the public description's joint origins and axes (MODELS.md) ---
DESCRIPTION = (
    ((0, 0, 0.330), (0, 0, 1)),
    ((0.075, 0, 0), (0, 1, 0)),
    ((0, 0, 0.300), (0, -1, 0)),
    ((0, 0, 0.075), (-1, 0, 0)),
    ((0.320, 0, 0), (0, -1, 0)),
    ((0.080, 0, 0), (-1, 0, 0)),
)


def _description_frames(q):
    """Joint frames (6) and the flange of the URDF-style chain, independent of DH."""
    T = np.eye(4)
    frames = []
    for (origin, axis), angle in zip(DESCRIPTION, q, strict=True):
        step = np.eye(4)
        step[:3, 3] = origin
        T = T @ step
        rot = np.eye(4)
        rot[:3, :3] = Rotation.from_rotvec(np.asarray(axis, float) * angle).as_matrix()
        T = T @ rot
        frames.append(T)
    flange = np.eye(4)
    flange[:3, :3] = Rotation.from_euler("xyz", [np.pi, -np.pi / 2, 0]).as_matrix()
    return frames, T @ flange


def test_fanuc_fk_reproduces_description_joint_origins_and_flange():
    spec = fanuc_lrmate200ic()
    arm = build_arm(spec)
    rng = np.random.default_rng(3)
    for q in [np.zeros(6), *rng.uniform(spec.lower, spec.upper, (20, 6))]:
        frames, flange = _description_frames(q)
        ours = arm.joint_frames(q)
        for k in range(6):  # joint k's origin lies on the description's joint k axis line
            axis_world = frames[k][:3, :3] @ np.asarray(DESCRIPTION[k][1], float)
            offset = ours[k][:3, 3] - frames[k][:3, 3]
            np.testing.assert_allclose(np.cross(offset, axis_world), 0, atol=1e-12)
            # and turns about the same line: our z axis (times the joint sign) = description axis
            np.testing.assert_allclose(spec.sign[k] * ours[k][:3, 2], axis_world, atol=1e-12)
        np.testing.assert_allclose(arm.fk(q), flange, atol=1e-12)
        np.testing.assert_allclose(fk_dh(spec, q), flange, atol=1e-12)


def test_fanuc_home_pose_numbers():
    """At q = 0 the flange sits at (0.075 + 0.320 + 0.080, 0, 0.330 + 0.300 + 0.075)."""
    flange = build_arm(fanuc_lrmate200ic()).fk(np.zeros(6))
    np.testing.assert_allclose(flange[:3, 3], [0.475, 0.0, 0.705], atol=1e-12)
    np.testing.assert_allclose(flange[:3, 2], [1.0, 0.0, 0.0], atol=1e-12)  # z out of the face


def test_fanuc_inertials_are_marked_estimates_and_sum_below_arm_mass():
    spec = fanuc_lrmate200ic()
    assert spec.inertial_source == "estimated"
    assert "ESTIMATE" in spec.reference
    moving = sum(link.mass for link in spec.links)
    assert 0.6 * ARM_MASS < moving < ARM_MASS  # the rest is the fixed base cylinder
    for link in spec.links:
        eig = np.linalg.eigvalsh(np.asarray(link.inertia))
        assert eig.min() > 0 and 2 * eig.max() <= eig.sum() + 1e-12  # triangle inequality


def test_payload_at_flange_adds_its_gravity_torque():
    spec = puma560()
    bare, loaded = build_arm(spec), build_arm(spec, payload=Payload(2.0, (0.0, 0.0, 0.1)))
    rng = np.random.default_rng(4)
    for q in rng.uniform(-2, 2, (5, 6)):
        extra = pin.computeGeneralizedGravity(loaded.model, loaded.data, q) - (
            pin.computeGeneralizedGravity(bare.model, bare.data, q)
        )
        # a point mass m at p: tau = -J_p^T (m g) with J_p the positional Jacobian at p
        point = np.eye(4)
        point[:3, 3] = [0.0, 0.0, 0.1]
        fid = loaded.model.addFrame(
            pin.Frame(
                "p",
                6,
                0,
                loaded.model.frames[loaded.flange_frame_id].placement * pin.SE3(point),
                pin.FrameType.OP_FRAME,
            )
        )
        data = loaded.model.createData()
        J = pin.computeFrameJacobian(
            loaded.model, data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        np.testing.assert_allclose(extra, -J[:3].T @ (2.0 * np.array([0, 0, -9.81])), atol=1e-10)


@pytest.mark.parametrize("name", sorted(ARMS))
def test_urdf_loads_in_pybullet_and_matches_pinocchio_fk(name, tmp_path):
    import pybullet

    arm = build_arm(ARMS[name](), payload=Payload(1.2, (0.0, 0.0, 0.08)))
    path = write_arm_urdf(arm, tmp_path / f"{name}.urdf")
    assert "<collision>" in arm_urdf(arm) and "<visual>" in arm_urdf(arm)
    client = pybullet.connect(pybullet.DIRECT)
    try:
        body = pybullet.loadURDF(str(path), useFixedBase=True, physicsClientId=client)
        assert pybullet.getNumJoints(body, physicsClientId=client) == 7
        link6_mass = pybullet.getDynamicsInfo(body, 5, physicsClientId=client)[0]
        assert link6_mass == pytest.approx(arm.spec.links[5].mass + 1.2, rel=1e-9)
        rng = np.random.default_rng(5)
        for q in rng.uniform(arm.lower, arm.upper, (10, 6)):
            for j in range(6):
                pybullet.resetJointState(body, j, q[j], physicsClientId=client)
            state = pybullet.getLinkState(
                body, 6, computeForwardKinematics=True, physicsClientId=client
            )
            T = arm.fk(q)
            np.testing.assert_allclose(state[4], T[:3, 3], atol=1e-6)
            R = np.asarray(pybullet.getMatrixFromQuaternion(state[5])).reshape(3, 3)
            np.testing.assert_allclose(R, T[:3, :3], atol=1e-6)
    finally:
        pybullet.disconnect(client)


def test_negative_payload_mass_is_a_clear_error():
    with pytest.raises(ValueError, match="expected a finite mass >= 0 kg"):
        Payload(-1.0)
