"""Arm kinematics, dynamics and the task motion effort criterion (dissertation chapter 5).

- :mod:`~taskgrasp.kinematics.ik`: analytic 8-branch IK of 6R spherical-wrist arms, vectorised.
- :mod:`~taskgrasp.kinematics.tracking`: TMS + grasp -> flange trajectory -> continuous joint
  trajectories per branch with limits, and their derivatives.
- :mod:`~taskgrasp.kinematics.dynamics`: pinocchio RNEA along a trajectory (+ J^T wrench).
- :mod:`~taskgrasp.kinematics.effort`: Q_e (eq. 5.3), Q_se (eq. 5.4), best branch per grasp.
- :mod:`~taskgrasp.kinematics.combine`: weighted sum, serial selection, Pareto front (5.2).
- :mod:`~taskgrasp.kinematics.builtin_motions`: built-in SYNTHETIC task motions.

pinocchio is imported only where dynamics are computed.
"""

from __future__ import annotations

from .builtin_motions import BUILTIN_MOTIONS, TaskMotion
from .combine import Selection, pareto_front, serial_selection, weighted_sum
from .dynamics import external_torque, gravity_torque, inverse_dynamics, wrench_to_flange
from .effort import (
    CRITERIA,
    EffortResult,
    evaluate_motion_effort,
    grasp_motion_effort,
    motion_effort,
    squared_power_effort,
)
from .errors import KinematicsError, KinematicsInputError, UnsupportedArmError
from .ik import BRANCH_LABELS, IKSolutions, solve_ik
from .tracking import DERIVATIVES, PathTrack, flange_trajectory, track_path

__all__ = [
    "BRANCH_LABELS",
    "BUILTIN_MOTIONS",
    "CRITERIA",
    "DERIVATIVES",
    "EffortResult",
    "IKSolutions",
    "KinematicsError",
    "KinematicsInputError",
    "PathTrack",
    "Selection",
    "TaskMotion",
    "UnsupportedArmError",
    "evaluate_motion_effort",
    "external_torque",
    "flange_trajectory",
    "grasp_motion_effort",
    "gravity_torque",
    "inverse_dynamics",
    "motion_effort",
    "pareto_front",
    "serial_selection",
    "solve_ik",
    "squared_power_effort",
    "track_path",
    "weighted_sum",
    "wrench_to_flange",
]
