"""Rotational tasks with a finite wrist range: the ratchet (pybullet dynamics, SIMULATED)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskgrasp.execution.executor import (
    ExecutionInputError,
    ExecutionParams,
    Executor,
    TaskDisturbance,
    rotation_strokes,
)
from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object
from taskgrasp.sim import approach, evaluate_candidate, sample_palm_poses, wrist_from_palm


def _turning(axis, turns, duration, hz=100, start=None):
    """(N, 4, 4) a tool turning ``turns`` about ``axis`` (tool frame), min-jerk in time."""
    start = np.eye(3) if start is None else start
    n = round(duration * hz)
    u = (np.arange(n) + 1) / n
    phi = 2 * np.pi * turns * u**3 * (10 - 15 * u + 6 * u**2)
    T = np.tile(np.eye(4), (n, 1, 1))
    T[:, :3, :3] = start @ Rotation.from_rotvec(np.outer(phi, axis)).as_matrix()
    return (np.arange(n) + 1) / hz, T


def test_rotation_strokes_cut_the_turning_at_the_wrist_range():
    axis = np.array([1.0, 2.0, -2.0]) / 3.0
    start = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_matrix()
    _, T = _turning(axis, -2.3, 3.0, start=start)  # 2.3 turns, negative sense
    st = rotation_strokes(T, np.pi)
    np.testing.assert_allclose(st.axis, -axis, atol=1e-9)  # the net rotation's direction
    u0 = 1.0 / 300  # the first sample is at u = 1 / n
    phi_0 = 2 * np.pi * 2.3 * u0**3 * (10 - 15 * u0 + 6 * u0**2)
    assert st.phi[-1] == pytest.approx(2 * np.pi * 2.3 - phi_0, rel=1e-9)  # about -axis: > 0
    assert len(st.ends) == 4  # 4.6 half turns: 4 full strokes end, the 5th ends the motion
    # each stroke stays within the range and fills it to within one sample's turning
    step = np.abs(np.diff(st.phi)).max()
    for a in st.angles:
        assert np.pi - step <= a <= np.pi
    np.testing.assert_allclose(np.diff(st.phi[[0, *st.ends]]), st.angles, atol=1e-12)
    assert rotation_strokes(T, None).ends == ()
    assert rotation_strokes(np.tile(np.eye(4), (5, 1, 1)), np.pi).ends == ()  # no turning
    with pytest.raises(ExecutionInputError, match="wrist_range_deg"):
        ExecutionParams(wrist_range_deg=0.0)


def test_a_stroke_starts_and_ends_at_rest_with_the_recorded_rate_between():
    from taskgrasp.execution.ratchet import _stroke_times

    dt = 1 / 240
    tau = _stroke_times(1.0, 2.0, 0.2, dt)
    rate = np.diff(np.concatenate([[1.0], tau])) / dt  # recorded s per simulated s
    assert len(tau) == round(1.2 / dt) and tau[-1] == pytest.approx(2.0, abs=1e-12)
    assert np.all(rate >= 0) and rate[0] < 0.01 and rate[-1] < 0.01
    np.testing.assert_allclose(rate[len(rate) // 2], 1.0, rtol=1e-3)  # recorded speed


@pytest.fixture(scope="module")
def bulb_grasp():
    """The first sampled grasp of the light bulb that holds in the hand (hold check)."""
    hand, bulb = HANDS["barrett"](), get_object("light_bulb")
    rng = np.random.default_rng(0)
    q0 = hand.zero()
    with Executor(hand) as ex:
        for T_palm in sample_palm_poses(bulb, rng, 16):
            T = approach(hand, bulb, wrist_from_palm(hand, T_palm, q0), q0)
            if T is None:
                continue
            g, _ = evaluate_candidate(hand, bulb, T, q0)
            if g.success and ex.holds(bulb, g, T_world_object=_start_pose()).success:
                return hand, bulb, g
    pytest.fail("no sampled bulb grasp holds")


def _start_pose():
    T = np.eye(4)
    T[2, 3] = 0.3
    return T


def test_a_multi_turn_motion_is_performed_as_a_ratchet_within_the_wrist_range(bulb_grasp):
    """1.9 turns about the bulb's axis (tool x) in 2 s (peak 11.2 rad/s, as the recorded bulb
    replay's 10.6 rad/s), no wrench, no pose error. With the 180 deg ratchet: 3 regrasps
    (strokes of 180, 180, 180, 144 deg), success, and the wrist never turns more than 180 deg
    from its start (+5 deg: its tracking lag and the grasp's compliance; the strokes
    themselves stay within 180 deg). Without: the hand turns with the tool (684 deg)."""
    hand, bulb, g = bulb_grasp
    times, T = _turning([1.0, 0.0, 0.0], 1.9, 2.0)
    T[:, :3, 3] = [0.0, 0.0, 0.3]
    task = TaskDisturbance("two turns", times, np.zeros((len(times), 6)), T, "synthetic")
    with Executor(hand, ExecutionParams(hold_time=0.3)) as ex:
        assert ex.holds(bulb, g, like=task).success  # held in the task's start orientation
        r = ex.execute(bulb, g, disturbance=task, support="none")
    assert r.success, r.message
    assert r.regrasps == 3
    assert np.rad2deg(r.max_wrist_rotation) <= 185.0
    assert "regrasp" not in set(r.phase_trace) and r.phase_trace[-1] == "task"
    with Executor(hand, ExecutionParams(hold_time=0.3, wrist_range_deg=None)) as ex:
        free = ex.execute(bulb, g, disturbance=task, support="none")
    assert free.regrasps == 0
    assert np.rad2deg(free.max_wrist_rotation) > (650.0 if free.success else 185.0)
