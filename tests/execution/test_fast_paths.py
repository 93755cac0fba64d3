"""The executor's per-step fast paths give the values of the numpy/scipy calls they replace."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from taskgrasp.execution._pose import _T, _angle, _inv, _mj, _norm, _R_quat, clamp
from taskgrasp.execution.ratchet import _WristTurn
from taskgrasp.sim.demonstration import _quat_to_R


def test_clamp_is_numpy_clip_of_one_number():
    values = [-np.inf, -2.0, -0.0, 0.0, 1e-300, 0.3, 1.0, 1.0 + 1e-16, 7.5, np.inf]
    for x in values:
        assert clamp(x, 0.0, 1.0) == np.clip(x, 0.0, 1.0)
    assert np.isnan(clamp(np.nan, 0.0, 1.0))


def test_minimum_jerk_scalar_and_array_paths_agree():
    u = np.linspace(-0.5, 1.5, 41)
    assert np.array_equal(_mj(u), [_mj(float(x)) for x in u])
    assert _mj(0.5) == 0.5 and _mj(-1.0) == 0.0 and _mj(2.0) == 1.0


def test_rotation_angle_of_a_known_turn():
    R = Rotation.from_rotvec([0.0, 0.0, 0.7]).as_matrix()
    assert abs(_angle(R) - 0.7) < 1e-12


def test_wrist_turn_accumulates_beyond_half_a_turn():
    turn = _WristTurn()
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    for angle in np.linspace(0.0, 1.5 * np.pi, 541):  # 0.5 deg steps, 270 deg in all
        turn.update(Rotation.from_rotvec(axis * angle).as_matrix())
    assert abs(turn.max_angle - 1.5 * np.pi) < 1e-9
    assert np.allclose(turn.total / np.linalg.norm(turn.total), axis, atol=1e-12)


def test_wrist_turn_equals_one_scipy_call_per_step():
    """The deferred, vectorised rotation vectors give the per-step implementation's values
    bit for bit (that implementation, written out here)."""
    rng = np.random.default_rng(4)
    scales = rng.choice([1e-7, 1e-4, 1e-2, 0.3, 2.0], size=(400, 1))
    steps = Rotation.from_rotvec(rng.normal(size=(400, 3)) * scales).as_matrix()
    R = np.eye(3)
    turn, R_prev, total, max_angle = _WristTurn(), None, np.zeros(3), 0.0
    for S in steps:
        R = S @ R
        turn.update(R)
        if R_prev is not None:
            total += Rotation.from_matrix(R @ R_prev.T, assume_valid=True).as_rotvec()
            max_angle = max(max_angle, float(np.linalg.norm(total)))
        R_prev = np.array(R, float)
    assert turn.max_angle == max_angle
    assert np.array_equal(turn.total, total)
    assert _WristTurn().max_angle == 0.0 and np.array_equal(_WristTurn().total, np.zeros(3))


def _old_R_quat(R) -> list:
    """The numpy-scalar quaternion of commit e6f5755."""
    t = R[0, 0] + R[1, 1] + R[2, 2]
    if t > 0:
        s = 2.0 * np.sqrt(t + 1.0)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
        q = [0.0, 0.0, 0.0, (R[k, j] - R[j, k]) / s]
        q[i], q[j], q[k] = s / 4, (R[j, i] + R[i, j]) / s, (R[k, i] + R[i, k]) / s
    n = np.sqrt(sum(v * v for v in q))
    return [float(v / n) for v in q]


def test_pose_helpers_equal_their_numpy_forms():
    """``_T``, ``_inv`` and ``_R_quat`` give the values of the numpy code they replace
    (``eye`` + ``_quat_to_R``, ``eye`` + slices, numpy scalars) bit for bit."""
    rng = np.random.default_rng(11)
    quats = rng.normal(size=(3000, 4))
    quats /= np.linalg.norm(quats, axis=1)[:, None]
    # half-turns and axis-aligned turns: the branches of Shepperd's method
    quats[:8] = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1],
                 [0.5, 0.5, 0.5, 0.5], [0.7071067811865476, 0, 0, 0.7071067811865476],
                 [0, 0.7071067811865476, 0.7071067811865476, 0], [0, 0, 1, 1e-9]]  # fmt: skip
    for q, p in zip(quats, rng.normal(size=(len(quats), 3)), strict=True):
        q, p = tuple(float(v) for v in q), tuple(float(v) for v in p)
        T_old = np.eye(4)
        T_old[:3, :3] = _quat_to_R(q)
        T_old[:3, 3] = p
        inv_old = np.eye(4)
        inv_old[:3, :3] = T_old[:3, :3].T
        inv_old[:3, 3] = -T_old[:3, :3].T @ T_old[:3, 3]
        T = _T(p, q)
        assert np.array_equal(T, T_old) and np.array_equal(_inv(T), inv_old)
        assert _R_quat(T[:3, :3]) == _old_R_quat(T_old[:3, :3])


def test_norm_is_numpy_norm_bit_for_bit():
    rng = np.random.default_rng(2)
    for v in rng.normal(size=(5000, 3)) * rng.choice([1e-9, 1e-3, 1.0, 1e3], size=(5000, 1)):
        assert _norm(v) == float(np.linalg.norm(v))
    assert _norm(np.zeros(3)) == 0.0
