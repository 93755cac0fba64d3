"""Path tracking, inverse dynamics and Q_e / Q_se against analytic cases and an independent
Newton-Euler recursion written from the DH equations."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from taskgrasp.kinematics.dynamics import external_torque, gravity_torque, inverse_dynamics
from taskgrasp.kinematics.effort import (
    evaluate_motion_effort,
    motion_effort,
    squared_power_effort,
)
from taskgrasp.kinematics.errors import KinematicsInputError
from taskgrasp.kinematics.tracking import flange_trajectory, track_path
from taskgrasp.models.arms import Payload, build_arm, fanuc_lrmate200ic, fk_dh, puma560

G0 = 9.81


def newton_euler(spec, q, qd, qdd, gravity=G0):
    """Plain recursive Newton-Euler from the standard DH equations (no pinocchio)."""
    d, a, alpha = (np.asarray(getattr(spec, k), float) for k in ("d", "a", "alpha"))
    sign, offset = np.asarray(spec.sign, float), np.asarray(spec.offset, float)
    theta, dth, ddth = sign * q + offset, sign * qd, sign * qdd
    w, dw, acc = np.zeros(3), np.zeros(3), np.array([0.0, 0.0, gravity])
    Rs, ps, zs, Fs, Ns = [], [], [], [], []
    for i in range(6):
        ct, st, ca, sa = np.cos(theta[i]), np.sin(theta[i]), np.cos(alpha[i]), np.sin(alpha[i])
        R = np.array([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0, sa, ca]])
        p = np.array([a[i], d[i] * sa, d[i] * ca])
        z = np.array([0.0, sa, ca])  # joint axis z_{i-1} in frame i
        w_prev = R.T @ w
        w = w_prev + z * dth[i]
        dw = R.T @ dw + z * ddth[i] + np.cross(w_prev, z * dth[i])
        acc = R.T @ acc + np.cross(dw, p) + np.cross(w, np.cross(w, p))
        link = spec.links[i]
        c, m, inertia = np.asarray(link.com), link.mass, np.asarray(link.inertia)
        acc_c = acc + np.cross(dw, c) + np.cross(w, np.cross(w, c))
        Rs.append(R), ps.append(p), zs.append(z)
        Fs.append(m * acc_c), Ns.append(inertia @ dw + np.cross(w, inertia @ w))
        Rs[-1], ps[-1] = R, p
        link_c = c
        Fs[-1] = (Fs[-1], link_c)
    f, n = np.zeros(3), np.zeros(3)
    tau = np.zeros(6)
    for i in reversed(range(6)):
        R_next = Rs[i + 1] if i < 5 else np.eye(3)
        F, c = Fs[i]
        f_next, n_next = R_next @ f, R_next @ n
        n = n_next + np.cross(ps[i], f_next) + np.cross(ps[i] + c, F) + Ns[i]
        f = f_next + F
        tau[i] = n @ zs[i]
    return sign * tau


@pytest.mark.parametrize("make", [puma560, fanuc_lrmate200ic], ids=["puma560", "fanuc"])
def test_pinocchio_rnea_equals_independent_newton_euler(make):
    spec = make()
    arm = build_arm(spec)
    rng = np.random.default_rng(0)
    q, qd, qdd = (rng.uniform(-2, 2, (20, 6)) for _ in range(3))
    ours = inverse_dynamics(arm, q, qd, qdd)
    ref = np.stack([newton_euler(spec, *s) for s in zip(q, qd, qdd, strict=True)])
    np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-9)


def test_external_wrench_through_jacobian_transpose_equals_rnea_with_fext():
    arm = build_arm(fanuc_lrmate200ic())
    rng = np.random.default_rng(1)
    q, qd, qdd = (rng.uniform(-1, 1, (5, 6)) for _ in range(3))
    w = rng.normal(size=(5, 6))
    ours = inverse_dynamics(arm, q, qd, qdd, wrench=w)
    flange = arm.model.frames[arm.flange_frame_id].placement
    for k in range(5):
        fext = [pin.Force.Zero() for _ in range(arm.model.njoints)]
        fext[6] = flange.act(pin.Force(w[k]))  # the wrench on link 6, in joint-6 frame
        ref = pin.rnea(arm.model, arm.data, q[k], qd[k], qdd[k], fext)
        np.testing.assert_allclose(ours[k], ref, atol=1e-10)
    # a pure force along gravity at the flange cancels a payload of the same weight
    point = Payload(2.0)
    loaded = build_arm(fanuc_lrmate200ic(), payload=point)
    lift = np.zeros((5, 6))
    R = np.stack([arm.fk(qk)[:3, :3] for qk in q])
    lift[:, :3] = np.einsum("nji,j->ni", R, [0.0, 0.0, 2.0 * G0])  # world +z in flange axes
    np.testing.assert_allclose(
        gravity_torque(loaded, q) + external_torque(loaded, q, lift),
        gravity_torque(arm, q),
        atol=1e-10,
    )


def _held_still(spec, q0, n=50, duration=2.0):
    t = np.linspace(0.0, duration, n)
    T = np.repeat(fk_dh(spec, q0)[None], n, axis=0)
    return t, T


def test_arm_held_still_effort_is_integral_of_gravity_torque_squared():
    spec = puma560()
    arm = build_arm(spec, payload=Payload(1.5, (0.0, 0.0, 0.06)))
    q0 = np.array([0.2, 0.6, -2.8, 0.3, 0.9, 0.1])
    t, T = _held_still(spec, q0)
    result = evaluate_motion_effort(arm, t, T)
    assert result.feasible
    for b in np.flatnonzero(result.track.feasible):
        g = gravity_torque(arm, result.track.q[b][:1])[0]
        assert result.branch_q_e[b] == pytest.approx(float(g @ g) * 2.0, rel=1e-9)
        assert result.branch_q_se[b] == pytest.approx(0.0, abs=1e-12)
    g = gravity_torque(arm, q0[None])[0]
    assert result.q_e <= float(g @ g) * 2.0 + 1e-9  # q0's own branch is among the candidates
    # weights: W = diag(w) gives sum_i w_i g_i^2 T
    weights = np.array([0, 1, 0, 0, 0, 2.0])
    weighted = evaluate_motion_effort(arm, t, T, weights=weights)
    b = weighted.best_branch
    gb = gravity_torque(arm, weighted.track.q[b][:1])[0]
    assert weighted.q_e == pytest.approx(float(weights @ gb**2) * 2.0, rel=1e-9)


def test_effort_integrals_on_an_analytic_case():
    t = np.linspace(0.0, 1.0, 2001)
    tau = np.zeros((t.size, 6))
    tau[:, 1] = np.sin(2 * np.pi * t)  # int sin^2 over a period = 1/2
    qd = np.zeros_like(tau)
    qd[:, 1] = 2.0
    assert motion_effort(t, tau) == pytest.approx(0.5, rel=1e-6)
    assert squared_power_effort(t, tau, qd) == pytest.approx(2.0, rel=1e-6)
    assert motion_effort(t, tau, weights=[1, 3, 1, 1, 1, 1]) == pytest.approx(1.5, rel=1e-6)
    with pytest.raises(KinematicsInputError, match="non-negative joint weights"):
        motion_effort(t, tau, weights=[1, -1, 1, 1, 1, 1])


@pytest.mark.parametrize("method", ["central", "spline"])
def test_derivatives_of_a_known_joint_motion(method):
    spec = fanuc_lrmate200ic()
    t = np.linspace(0.0, 1.0, 401)
    q_true = np.zeros((t.size, 6))
    q_true[:, 0] = 0.3 * np.sin(2 * t)
    q_true[:, 5] = 0.5 * t**2
    q_true[:, 2] = -0.3
    result = track_path(spec, t, fk_dh(spec, q_true), derivative=method)
    b = int(
        np.argmin(
            [np.abs(result.q[k] - q_true).max() if result.feasible[k] else np.inf for k in range(8)]
        )
    )
    np.testing.assert_allclose(result.q[b], q_true, atol=1e-9)
    np.testing.assert_allclose(result.qd[b][:, 0], 0.6 * np.cos(2 * t), atol=1e-4)
    np.testing.assert_allclose(result.qdd[b][:, 5], 1.0, atol=1e-4)
    inner = slice(2, -2)  # one-sided differences at the ends are less accurate
    np.testing.assert_allclose(result.qdd[b][inner, 0], -1.2 * np.sin(2 * t[inner]), atol=1e-4)
    np.testing.assert_allclose(result.qdd[b][:, 0], -1.2 * np.sin(2 * t), atol=1e-2)


def test_tracking_stays_continuous_through_the_wrist_singularity():
    wide = (-2 * np.pi,) * 6, (2 * np.pi,) * 6  # no joint limits in the way: all 8 branches
    spec = puma560().with_dh(lower=wide[0], upper=wide[1])
    t = np.linspace(0.0, 1.0, 201)
    q = np.tile([0.2, 0.6, -2.8, 0.3, 0.0, 0.1], (t.size, 1))
    q[:, 4] = 0.5 - t  # joint 5 passes through 0 at t = 0.5 (waypoint 100)
    result = track_path(spec, t, fk_dh(spec, q))
    assert result.feasible.all()
    for b in np.flatnonzero(result.feasible):
        assert np.abs(np.diff(result.q[b], axis=0)).max() < 0.05
    best = min(np.flatnonzero(result.feasible), key=lambda b: np.abs(result.q[b] - q).max())
    np.testing.assert_allclose(result.q[best], q, atol=1e-8)


def test_trajectory_through_an_unreachable_pose_reports_the_waypoint():
    spec = puma560()
    arm = build_arm(spec)
    t = np.linspace(0.0, 1.0, 30)
    T = np.repeat(fk_dh(spec, np.array([0.2, 0.6, -2.8, 0.3, 0.9, 0.1]))[None], 30, axis=0)
    T[17, :3, 3] += [1.5, 0.0, 0.0]  # one waypoint 1.5 m away
    result = evaluate_motion_effort(arm, t, T)
    assert not result.feasible and np.isnan(result.q_e) and result.best_branch == -1
    assert (np.asarray(result.track.reason) == "out_of_reach").all()
    assert (result.track.fail_index == 17).all()
    assert "out_of_reach at waypoint 17" in result.reason


def test_velocity_and_acceleration_limits_reject_branches():
    spec = fanuc_lrmate200ic()
    t = np.linspace(0.0, 0.5, 101)
    q = np.tile([0.0, 0.2, -0.2, 0.0, -0.8, 0.0], (t.size, 1))
    q[:, 5] = 4.0 * np.sin(2 * np.pi * t)  # peak 25 rad/s on joint 6 > 12.6 rad/s
    fast = track_path(spec, t, fk_dh(spec, q))
    assert not fast.feasible.any()
    reasons = set(fast.reason)
    assert "velocity_limit" in reasons
    slow = track_path(spec, t, fk_dh(spec, q), velocity_limit=np.full(6, 100.0))
    assert slow.feasible.any()
    capped = track_path(
        spec,
        t,
        fk_dh(spec, q),
        velocity_limit=np.full(6, 100.0),
        acceleration_limit=np.full(6, 10.0),
    )
    assert not capped.feasible.any() and "acceleration_limit" in set(capped.reason)
    b = int(np.flatnonzero(np.asarray(capped.reason) == "acceleration_limit")[0])
    assert "acceleration_limit at waypoint" in capped.describe(b)


def test_flange_trajectory_composes_task_grasp_and_mount():
    rng = np.random.default_rng(3)
    from scipy.spatial.transform import Rotation

    def pose():
        T = np.eye(4)
        T[:3, :3] = Rotation.random(random_state=int(rng.integers(1000))).as_matrix()
        T[:3, 3] = rng.normal(size=3)
        return T

    objects = np.stack([pose() for _ in range(4)])
    grasp, base, mount = pose(), pose(), pose()
    out = flange_trajectory(objects, grasp, base, mount)
    np.testing.assert_allclose(out[2], base @ objects[2] @ grasp @ np.linalg.inv(mount))


def test_bad_inputs_are_clear_errors():
    spec = puma560()
    t = np.linspace(0.0, 1.0, 10)
    T = np.repeat(fk_dh(spec, np.array([0.2, 0.6, -2.8, 0.3, 0.9, 0.1]))[None], 10, axis=0)
    skewed = T.copy()
    skewed[4, 0, 1] += 0.2
    with pytest.raises(KinematicsInputError, match=r"rigid transforms.*waypoint 4"):
        track_path(spec, t, skewed)
    nan_t = t.copy()
    nan_t[3] = np.nan
    with pytest.raises(KinematicsInputError, match="finite times.*waypoint 3"):
        track_path(spec, nan_t, T)
    back = t.copy()
    back[6] = back[5]
    with pytest.raises(KinematicsInputError, match=r"strictly increasing.*t\[6\]"):
        track_path(spec, back, T)
    nan_T = T.copy()
    nan_T[2, 0, 3] = np.nan
    with pytest.raises(KinematicsInputError, match="NaN/inf at waypoint 2"):
        track_path(spec, t, nan_T)
    with pytest.raises(KinematicsInputError, match="at least 5 waypoints"):
        track_path(spec, t[:3], T[:3])
    with pytest.raises(KinematicsInputError, match="expected 9 time stamps"):
        track_path(spec, t, T[:9])
    with pytest.raises(KinematicsInputError, match="derivative"):
        track_path(spec, t, T, derivative="magic")
    with pytest.raises(KinematicsInputError, match="NaN/inf at waypoint 0"):
        inverse_dynamics(
            build_arm(spec), np.full((2, 6), np.nan), np.zeros((2, 6)), np.zeros((2, 6))
        )


def test_criterion_q_se_picks_the_branch_with_least_squared_power():
    spec = fanuc_lrmate200ic()
    arm = build_arm(spec, payload=Payload(1.2, (0.0, 0.0, 0.04)))
    t = np.linspace(0.0, 1.0, 101)
    q = np.tile([0.1, 0.2, -0.2, 0.3, -0.8, 0.1], (t.size, 1))
    q[:, 0] += 0.4 * np.sin(np.pi * t)
    q[:, 3] += 0.6 * t
    T = fk_dh(spec, q)
    by_e = evaluate_motion_effort(arm, t, T, criterion="q_e")
    by_se = evaluate_motion_effort(arm, t, T, criterion="q_se")
    feasible = np.flatnonzero(by_e.track.feasible)
    assert feasible.size >= 2
    assert by_e.q_e == pytest.approx(np.nanmin(by_e.branch_q_e[feasible]))
    assert by_se.q_se == pytest.approx(np.nanmin(by_se.branch_q_se[feasible]))
    assert by_se.q_se > 0 and by_e.q_e > 0
    with pytest.raises(KinematicsInputError, match="criterion"):
        evaluate_motion_effort(arm, t, T, criterion="energy")


def test_wrench_to_flange_moves_the_torque_origin():
    from taskgrasp.kinematics.dynamics import wrench_to_flange

    T = np.eye(4)
    T[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]  # object axes rotated 90 deg about z
    T[:3, 3] = [0.0, 0.0, 0.2]  # object origin 0.2 m out of the flange
    w = np.array([[1.0, 0.0, 0.0, 0.0, 0.0, 0.5]])
    # force along object x = flange y; torque about the flange: p x f = (0,0,.2) x (0,1,0)
    np.testing.assert_allclose(wrench_to_flange(w, T), [[0, 1, 0, -0.2, 0, 0.5]], atol=1e-15)


def test_grasp_motion_effort_equals_the_hand_built_chain():
    from taskgrasp.kinematics.effort import grasp_motion_effort

    spec = fanuc_lrmate200ic()
    t = np.linspace(0.0, 1.0, 60)
    objects = np.repeat(np.eye(4)[None], 60, axis=0)
    objects[:, 0, 3] = 0.05 * np.sin(np.pi * t)
    grasp = np.eye(4)
    grasp[:3, :3] = np.diag([1.0, -1.0, -1.0])  # wrist z pointing down at the object
    grasp[2, 3] = 0.12
    base = np.eye(4)
    base[:3, 3] = [0.40, 0.10, 0.30]
    hand = Payload(1.2, (0.0, -0.0045, 0.037))
    result = grasp_motion_effort(
        spec, t, objects, grasp, T_base_task=base, hand=hand, tool_mass=0.5
    )
    tool_in_flange = np.linalg.inv(grasp)
    payload = hand.combined(Payload(0.5), tool_in_flange)
    arm = build_arm(spec, payload=payload)
    manual = evaluate_motion_effort(arm, t, flange_trajectory(objects, grasp, base))
    assert result.feasible and result.q_e == pytest.approx(manual.q_e, rel=1e-12)
    assert payload.mass == pytest.approx(1.7)
    np.testing.assert_allclose(payload.com[2], (1.2 * 0.037 + 0.5 * 0.12) / 1.7)


def test_motion_along_the_wrist_singularity_keeps_joint_4_and_moves_joint_6():
    spec = puma560()
    t = np.linspace(0.0, 1.0, 101)
    q = np.tile([0.2, 0.6, -2.8, 0.0, 0.0, 0.1], (t.size, 1))
    q[:, 5] = 0.1 + 2.0 * t  # joint 5 stays at 0 the whole time
    result = track_path(spec, t, fk_dh(spec, q))
    assert result.feasible[0]  # right-up-noflip: the generating configuration
    np.testing.assert_allclose(result.q[0], q, atol=1e-9)
    for b in np.flatnonzero(result.feasible):
        np.testing.assert_allclose(fk_dh(spec, result.q[b]), fk_dh(spec, q), atol=1e-9)
        assert np.abs(np.diff(result.q[b], axis=0)).max() < 0.05
