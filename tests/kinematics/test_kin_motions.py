"""Built-in synthetic task motions: rigid poses, monotone time, the documented profiles."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.kinematics._validate import rigid_transforms, time_vector
from taskgrasp.kinematics.builtin_motions import BUILTIN_MOTIONS, light_bulb_screw


@pytest.mark.parametrize("name", sorted(BUILTIN_MOTIONS))
def test_builtin_motion_is_a_valid_synthetic_tms(name):
    motion = BUILTIN_MOTIONS[name](n=120)
    assert motion.source == "synthetic" and motion.tool_mass > 0
    time_vector(motion.times, "times", 120, min_length=5)
    rigid_transforms(motion.T_task_object, "T_task_object")
    assert motion.wrench.shape == (120, 6) and np.all(np.isfinite(motion.wrench))
    np.testing.assert_allclose(motion.T_task_object[0], np.eye(4), atol=1e-12)  # starts at rest


def test_light_bulb_turns_by_the_requested_angle_and_advances_by_the_pitch():
    motion = light_bulb_screw(n=200, turn_deg=270.0, pitch=0.0036)
    R = motion.T_task_object[-1, :3, :3]
    assert np.arctan2(R[1, 0], R[0, 0]) == pytest.approx(np.deg2rad(90.0))  # -270 = +90 deg
    assert motion.T_task_object[-1, 2, 3] == pytest.approx(-0.0036 * 0.75)
    np.testing.assert_allclose(motion.T_task_object[:, :3, 2], [[0, 0, 1]] * 200, atol=1e-12)


def test_hammer_pivot_stays_fixed_and_cup_rim_stays_fixed_while_tilting():
    hammer = BUILTIN_MOTIONS["hammer"](n=200, pivot_distance=0.3)
    pivot = np.array([-0.3, 0.0, 0.0, 1.0])
    np.testing.assert_allclose(hammer.T_task_object @ pivot, [pivot] * 200, atol=1e-12)
    assert hammer.wrench[:, 2].max() > 0  # the impacts
    cup = BUILTIN_MOTIONS["cup"](n=200)
    tilting = cup.times >= 1.0  # after the lift
    rim = np.array([0.0, 0.04, 0.05, 1.0])
    moved = cup.T_task_object[tilting] @ rim
    np.testing.assert_allclose(moved[:, :2], [[0.0, 0.04]] * tilting.sum(), atol=1e-12)
    assert (cup.T_task_object[tilting][:, 2, 2] < 1.0).any()  # it tilts
