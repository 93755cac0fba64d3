"""The Barrett BH8-280 motor model of the executor (pybullet dynamics, SIMULATED).

A pinned hand (its base held by a fixed constraint at the world origin) closes one finger in
free space, against a box at its proximal link, and against a sphere at its fingertip; the
joint angles and the contact normal forces are read from pybullet.
"""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.execution.executor import (
    ExecutionParams,
    Executor,
    _mj,
    barrett_motor_limits,
    is_barrett,
    joint_torque_limits,
)
from taskgrasp.models.hands import HANDS
from taskgrasp.models.hands.barrett import A3, D3
from taskgrasp.models.objects import get_object


@pytest.fixture(scope="module")
def barrett():
    return HANDS["barrett"]()


class PinnedHand:
    """A hand pinned at the world origin in an executor's client, with obstacles."""

    def __init__(self, hand, params=None):
        import pybullet as pb

        self.pb, self.hand = pb, hand
        self.ex = Executor(hand, params or ExecutionParams())
        far = np.eye(4)
        far[:3, 3] = [2.0, 2.0, 2.0]  # the executor's object, out of the way
        _, self.body, _ = self.ex._reset_world(get_object("cylinder"), far, 1.0,
                                               self.ex.params.friction, None)  # fmt: skip
        self.cid = self.ex.cid
        pos, quat = self.ex._T_base_inertial[:3, 3], _quat(self.ex._T_base_inertial[:3, :3])
        pb.resetBasePositionAndOrientation(self.body, list(pos), quat, physicsClientId=self.cid)
        pb.createConstraint(self.body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0],
                            list(pos), childFrameOrientation=quat,
                            physicsClientId=self.cid)  # fmt: skip
        self.drive = self.ex._drive(self.body)

    def close(self, q_from, q_to, duration=1.0, after=0.5):
        """Ramp the drive from q_from to q_to, then hold; (n_steps, n_joints) joint trace."""
        n, n_after = round(duration / self.ex.params.dt), round(after / self.ex.params.dt)
        self.drive.ramp(q_from, q_to, duration)
        trace = []
        for k in range(n + n_after):
            self.drive.step(_mj((k + 1) / n))
            self.pb.stepSimulation(physicsClientId=self.cid)
            trace.append(self.ex._joint_positions(self.body))
        return np.array(trace)

    def fixed_body(self, shape, size, position, R=None):
        pb = self.pb
        R = np.eye(3) if R is None else R
        if shape == "box":
            c = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=list(size),
                                        physicsClientId=self.cid)  # fmt: skip
        else:
            c = pb.createCollisionShape(pb.GEOM_SPHERE, radius=float(size),
                                        physicsClientId=self.cid)  # fmt: skip
        b = pb.createMultiBody(0.0, c, -1, basePosition=list(map(float, position)),
                               baseOrientation=_quat(R), physicsClientId=self.cid)  # fmt: skip
        pb.changeDynamics(b, -1, lateralFriction=1.0, physicsClientId=self.cid)
        return b

    def contacts(self, other):
        return self.pb.getContactPoints(self.body, other, physicsClientId=self.cid)


def _contact_force(c):
    """(3,) world force on body A (the hand) of a pybullet contact point: normal + friction."""
    return (c[9] * np.asarray(c[7]) + c[10] * np.asarray(c[11])
            + c[12] * np.asarray(c[13]))  # fmt: skip


def _quat(R):
    from scipy.spatial.transform import Rotation

    return [float(v) for v in Rotation.from_matrix(R).as_quat()]


def _motion_direction(hand, q, joint, point):
    """Unit direction in which ``point`` (world = hand base frame) moves when ``joint``
    closes, and the joint's axis point and axis."""
    j = next(jj for jj in hand.joints if jj.name == joint)
    T = hand.fk(q)[j.child]
    axis = T[:3, :3] @ np.asarray(j.axis, float)
    v = np.cross(axis, point - T[:3, 3])
    return v / np.linalg.norm(v), T[:3, 3], axis


def test_the_barrett_is_detected_and_its_limits_follow_the_transmission(barrett):
    assert is_barrett(barrett) and not is_barrett(HANDS["parallel_jaw"]())
    tau = joint_torque_limits(barrett, 5.0)
    lim = barrett_motor_limits(barrett, 5.0)
    assert lim.distal == pytest.approx(5.0 * np.hypot(A3, D3), rel=1e-9)  # tip lever
    assert lim.finger == pytest.approx(lim.distal * 125.0 / 375.0, rel=1e-12)
    assert lim.clutch_hold == pytest.approx(3 * tau[barrett.joint_index("f1_proximal")])


def test_free_closing_keeps_the_distal_at_a_third_of_the_proximal(barrett):
    """Coupled closing in free space, from a posture off the coupled path (offset 0.1 rad):
    theta_d - theta_p / 3 stays at the offset. Tolerance 2e-3 rad: the gear constraint's
    solver residual measured 1e-4 rad; a finger driven by independent joints along a straight
    joint path to the planned posture (the former model) deviates by 0.1 rad here."""
    h = PinnedHand(barrett)
    ip, id_ = barrett.joint_index("f3_proximal"), barrett.joint_index("f3_distal")
    q0 = barrett.zero()
    q0[id_] = 0.1
    h.drive.ramp(q0, q0, 1e-3)  # put the hand at q0 through the motors
    for i, qi in enumerate(h.ex._qi):
        h.pb.resetJointState(h.body, int(qi), float(q0[i]), physicsClientId=h.cid)
    q1 = q0.copy()
    q1[ip] = 1.2  # planned posture on the coupled path: distal 0.4 + 0.1
    q1[id_] = 0.5
    tr = h.close(q0, q1)
    err = tr[:, id_] - tr[:, ip] / 3.0 - 0.1
    assert np.abs(err).max() < 2e-3, np.abs(err).max()
    assert tr[-1, ip] == pytest.approx(1.2, abs=5e-3)  # reached the target (no stall)
    assert h.drive.broken_away == (False, False, False)
    # closing to the proximal limit (140 deg): it stops there, breaks away, the distal link
    # goes on alone to its own 48 deg limit
    q2 = barrett.zero()
    q2[ip], q2[id_] = barrett.upper[ip], barrett.upper[id_]
    tr = h.close(tr[-1], q2 + 0.2 * (np.arange(8) == ip), duration=1.5)
    assert h.drive.broken_away[2]
    assert tr[-1, ip] == pytest.approx(barrett.upper[ip], abs=0.01)
    assert tr[-1, id_] == pytest.approx(barrett.upper[id_], abs=0.01)
    h.ex.close()


def test_a_blocked_proximal_link_breaks_away_and_the_distal_keeps_closing(barrett):
    h = PinnedHand(barrett)
    ip, id_ = barrett.joint_index("f3_proximal"), barrett.joint_index("f3_distal")
    # a fixed box in the path of the proximal link's middle, reached at theta_p = 0.6 rad
    q_hit = barrett.zero()
    q_hit[ip], q_hit[id_] = 0.6, 0.2
    T_p = barrett.fk(q_hit)["f3_proximal_link"]
    mid = T_p[:3, :3] @ [0.035, 0.0, 0.0] + T_p[:3, 3]
    v, _, axis = _motion_direction(barrett, q_hit, "f3_proximal", mid)
    R = np.column_stack([v, axis, np.cross(v, axis)])
    box = h.fixed_body("box", (0.005, 0.01, 0.01), mid + (D3 + 0.005) * v, R)
    q_goal = barrett.zero()
    q_goal[ip], q_goal[id_] = 0.6, 0.7  # the planner's clutch law: distal = motor / 3
    tr = h.close(barrett.zero(), q_goal)
    assert h.drive.broken_away[2]
    hit = int(np.argmax(tr[:, ip] > 0.595))  # the proximal link meets the box
    assert np.ptp(tr[hit:, ip]) < 0.02  # ... and stays there
    assert tr[hit, id_] < 0.25 and tr[-1, id_] == pytest.approx(0.7, abs=0.01)  # distal on
    assert tr[-1, id_] - tr[-1, ip] / 3 > 0.4  # far off the coupled path
    # the proximal link presses the box with its breakaway torque (the clutch's preload)
    lim = h.drive.lim
    f = sum(c[9] for c in h.contacts(box))
    lever = np.linalg.norm(mid - T_p[:3, 3])
    assert f * lever == pytest.approx(0.9 * lim.finger, rel=0.15)
    h.ex.close()


@pytest.mark.parametrize("tip_force", [5.0, 20.0])
def test_a_fingertip_presses_a_fixed_object_with_tip_force(barrett, tip_force):
    """After breakaway the distal motor stalls at ``tip_force x r_d``. Measured on the
    contacts (normal + friction forces from pybullet): their torque about the distal axis is
    the motor's own torque (1 %) and its limit (3 %: solver residual), and the force they
    exert perpendicular to the lever at the tip (contact within 1 mm of the tip frame, so
    lever = r_d) is ``tip_force`` (3 %). The normal force alone is not: the pad meets the
    sphere obliquely and friction carries part of the load (measured normal 5.75 N of 5 N,
    19.2 N of 20 N)."""
    h = PinnedHand(barrett, ExecutionParams(tip_force=tip_force))
    ip, id_ = barrett.joint_index("f3_proximal"), barrett.joint_index("f3_distal")
    q_hit = barrett.zero()
    q_hit[ip], q_hit[id_] = 0.9, 0.3
    tip = barrett.frame_pose(q_hit, "f3_tip")[:3, 3]
    v, o, axis = _motion_direction(barrett, q_hit, "f3_distal", tip)
    ball = h.fixed_body("sphere", 0.005, tip + 0.0055 * v)
    # the planned posture touches the sphere; the executor squeezes 0.2 rad beyond it
    h.close(barrett.zero(), h.ex._squeeze_target(q_hit), after=0.6)
    assert h.drive.broken_away[2]
    T_tip = barrett.frame_map["f3_tip"].T_link_frame
    forces, torques, motor = [], [], []
    for _ in range(60):  # average over 0.25 s of holding
        h.drive.step(1.0)
        h.pb.stepSimulation(physicsClientId=h.cid)
        cs = h.contacts(ball)
        T_d = h.ex._link_pose(h.body, "f3_distal_link")
        ax = T_d[:3, :3] @ [0.0, 0.0, 1.0]
        p_tip = (T_d @ T_tip)[:3, 3]
        assert all(np.linalg.norm(np.asarray(c[5]) - p_tip) < 1e-3 for c in cs)
        tau = abs(sum(np.cross(np.asarray(c[5]) - T_d[:3, 3], _contact_force(c)) @ ax
                      for c in cs))  # fmt: skip
        r = p_tip - T_d[:3, 3]
        torques.append(tau)
        forces.append(tau / np.linalg.norm(r - (r @ ax) * ax))
        motor.append(h.pb.getJointState(h.body, int(h.ex._qi[id_]), physicsClientId=h.cid)[3])
    assert np.mean(torques) == pytest.approx(abs(np.mean(motor)), rel=0.01)
    assert np.mean(torques) == pytest.approx(h.drive.lim.distal, rel=0.03)
    assert np.mean(forces) == pytest.approx(tip_force, rel=0.03)
    h.ex.close()
