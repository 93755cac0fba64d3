"""The executor's per-step fast paths give the values of the numpy/scipy calls they replace."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from taskgrasp.execution._pose import _angle, _mj, clamp
from taskgrasp.execution.ratchet import _WristTurn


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
