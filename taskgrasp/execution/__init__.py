"""Dynamic execution of planned grasps: close, lift, perform a task (SIMULATED, pybullet).

The layer above :mod:`taskgrasp.planning`: it consumes planned grasps and recorded task
motions and wrenches, and runs them in pybullet dynamics with gravity.

- :mod:`~taskgrasp.execution.executor`: the :class:`Executor` (its own DIRECT client);
- :mod:`~taskgrasp.execution.types`: parameters, perturbations, task disturbances, results;
- :mod:`~taskgrasp.execution.drives`: joint torque limits from a fingertip force budget and the
  Barrett BH8-280 motor model (coupled flexion, TorqueSwitch breakaway, clutch hold);
- :mod:`~taskgrasp.execution.ratchet`: multi-turn tasks cut into strokes within the wrist
  range, with a regrasp between strokes;
- :mod:`~taskgrasp.execution.runs`: trials of planned grasps (the units of Tables 1 and 5);
- :mod:`~taskgrasp.execution.render`: success bars, slip traces, frame strips.

Importing this package does not import pybullet; an :class:`Executor` does when built.
"""

from __future__ import annotations

from .executor import (
    EXECUTION_FAILURES,
    BarrettMotorLimits,
    ExecutionInputError,
    ExecutionParams,
    ExecutionResult,
    Executor,
    Perturbation,
    PerturbationDraw,
    RotationStrokes,
    TaskDisturbance,
    barrett_motor_limits,
    execute_grasp,
    joint_torque_limits,
    performed_task,
    rotation_strokes,
    task_disturbance,
)

__all__ = [
    "EXECUTION_FAILURES",
    "BarrettMotorLimits",
    "ExecutionInputError",
    "ExecutionParams",
    "ExecutionResult",
    "Executor",
    "Perturbation",
    "PerturbationDraw",
    "RotationStrokes",
    "TaskDisturbance",
    "barrett_motor_limits",
    "execute_grasp",
    "joint_torque_limits",
    "performed_task",
    "rotation_strokes",
    "task_disturbance",
]
