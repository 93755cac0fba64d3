"""Path tracking: from a task motion sequence and a grasp to joint trajectories on each branch.

Frames: ``T_base_task`` places the task (its world frame) in the arm base frame; the TMS gives
``T_task_object(t)``; a grasp gives ``T_object_wrist`` (the hand's wrist frame in the object
frame); the hand is mounted with ``T_flange_wrist``. Then

    T_base_flange(t) = T_base_task @ T_task_object(t) @ T_object_wrist @ inv(T_flange_wrist).

Per configuration branch (labelled by its configuration at the first waypoint), the joint
trajectory is kept continuous: wrist-flip pairs are re-paired across the wrist singularity by
nearest joint distance, angles are unwrapped over time, and the whole trajectory is shifted by
multiples of 2 pi into the joint limits when that fits. A branch is rejected, with the first
failing waypoint, for: ``out_of_reach``, ``discontinuity`` (a joint step larger than
``max_step``, e.g. through a shoulder or elbow singularity), ``joint_limits``,
``velocity_limit``, ``acceleration_limit``.

Derivatives (:data:`DERIVATIVES`): ``"central"`` = second-order central differences on the
(possibly non-uniform) time grid, one-sided second-order at the ends (``numpy.gradient``,
``edge_order=2``), applied twice for the acceleration; ``"spline"`` = the first and second
derivatives of the interpolating cubic spline (not-a-knot, ``scipy.interpolate.CubicSpline``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from taskgrasp.models.arms.spec import ArmSpec

from ._validate import rigid_transforms, time_vector
from .errors import KinematicsInputError
from .ik import BRANCH_LABELS, OUT_OF_REACH, solve_ik

__all__ = [
    "DERIVATIVES",
    "MIN_WAYPOINTS",
    "PathTrack",
    "flange_trajectory",
    "track_path",
]

#: Fewest waypoints for second derivatives of second order.
MIN_WAYPOINTS = 5


def _central(t: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    qd = np.gradient(q, t, axis=1, edge_order=2)
    return qd, np.gradient(qd, t, axis=1, edge_order=2)


def _spline(t: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    from scipy.interpolate import CubicSpline

    spline = CubicSpline(t, q, axis=1, bc_type="not-a-knot")
    return spline(t, 1), spline(t, 2)


#: Registry of derivative methods: name -> f(t (N,), q (B, N, 6)) -> (qd, qdd).
DERIVATIVES = {"central": _central, "spline": _spline}


@dataclass
class PathTrack:
    """Joint trajectories of the 8 configuration branches along one flange trajectory.

    Attributes
    ----------
    times : (N,) array, s
    q, qd, qdd : (8, N, 6) arrays
        rad, rad/s, rad/s^2; NaN on branches that are out of reach somewhere.
    feasible : (8,) bool
    reason : tuple of 8 str
        ``"ok"`` or why the branch was rejected.
    fail_index : (8,) int
        First waypoint where the branch fails (-1 if feasible).
    fail_joint : (8,) int
        Joint (0-based) that fails there (-1 if feasible or out of reach).
    labels : tuple of 8 str
        Configuration at the first waypoint.
    derivative : str
    """

    times: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    feasible: np.ndarray
    reason: tuple[str, ...]
    fail_index: np.ndarray
    fail_joint: np.ndarray
    labels: tuple[str, ...]
    derivative: str

    def describe(self, branch: int) -> str:
        """One line: the branch label and why it is (in)feasible."""
        if self.feasible[branch]:
            return f"{self.labels[branch]}: ok"
        joint = f", joint {self.fail_joint[branch] + 1}" if self.fail_joint[branch] >= 0 else ""
        return (
            f"{self.labels[branch]}: {self.reason[branch]} at waypoint "
            f"{self.fail_index[branch]} (t = {self.times[self.fail_index[branch]]:.3f} s{joint})"
        )


def flange_trajectory(
    T_task_object, T_object_wrist, T_base_task=None, T_flange_wrist=None
) -> np.ndarray:
    """Flange poses in the arm base frame from object poses and a grasp.

    Parameters
    ----------
    T_task_object : (N, 4, 4) array
        Object (tool) poses of the TMS in the task frame.
    T_object_wrist : (4, 4) array
        The grasp: the hand's wrist frame in the object frame.
    T_base_task : (4, 4) array, optional
        The task frame in the arm base frame (identity if None).
    T_flange_wrist : (4, 4) array, optional
        The hand's wrist frame in the flange frame (identity if None).

    Returns
    -------
    (N, 4, 4) array
        ``T_base_flange``.
    """
    objects = rigid_transforms(T_task_object, "T_task_object")
    grasp = rigid_transforms(T_object_wrist, "T_object_wrist")[0]
    base = np.eye(4) if T_base_task is None else rigid_transforms(T_base_task, "T_base_task")[0]
    mount = (
        np.eye(4)
        if T_flange_wrist is None
        else rigid_transforms(T_flange_wrist, "T_flange_wrist")[0]
    )
    return base @ objects @ grasp @ np.linalg.inv(mount)


def _wrap(x):
    return np.pi - np.mod(np.pi - x, 2 * np.pi)


def _first_true(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For (B, N, J) bool: first waypoint index (or -1) and the joint there, per branch."""
    any_joint = mask.any(axis=2)
    has = any_joint.any(axis=1)
    index = np.where(has, np.argmax(any_joint, axis=1), -1)
    joint = np.where(
        has, np.argmax(mask[np.arange(mask.shape[0]), np.maximum(index, 0)], axis=1), -1
    )
    return index, joint


def _fix_singular_wrist(spec: ArmSpec, T: np.ndarray, sol) -> None:
    """At wrist-singular waypoints keep joint 4 where it was (one IK call per singular run)."""
    rows = np.flatnonzero(sol.singular.any(axis=1))
    if not rows.size:
        return
    runs = np.split(rows, np.flatnonzero(np.diff(rows) > 1) + 1)
    for run in runs:
        before = run[0] - 1
        ref = np.nan_to_num(sol.q[before, :, 3]) if before >= 0 else np.zeros(8)
        again = solve_ik(
            spec, T[run], apply_limits=False, wrist_reference=np.tile(ref, (run.size, 1))
        )
        sol.q[run] = np.where(sol.singular[run][..., None], again.q, sol.q[run])


def track_path(
    spec: ArmSpec,
    times,
    T_base_flange,
    *,
    derivative: str = "central",
    velocity_limit=None,
    acceleration_limit=None,
    max_step: float = 0.5,
) -> PathTrack:
    """Joint trajectories (q, qd, qdd) of all 8 IK branches along a flange trajectory.

    Parameters
    ----------
    spec : ArmSpec
    times : (N,) array
        Strictly increasing time stamps, s, N >= :data:`MIN_WAYPOINTS`.
    T_base_flange : (N, 4, 4) array
        Flange poses in the arm base frame.
    derivative : str
        A key of :data:`DERIVATIVES`.
    velocity_limit, acceleration_limit : (6,) array, optional
        rad/s and rad/s^2; default the spec's (``inf`` = not checked).
    max_step : float
        Largest joint step between consecutive waypoints, rad, before the branch counts as
        discontinuous.

    Returns
    -------
    PathTrack
    """
    if derivative not in DERIVATIVES:
        raise KinematicsInputError(
            f"derivative: expected one of {sorted(DERIVATIVES)}; found {derivative!r}."
        )
    T = rigid_transforms(T_base_flange, "T_base_flange")
    t = time_vector(times, "times", T.shape[0], min_length=MIN_WAYPOINTS)
    vlim = np.asarray(spec.velocity_limit if velocity_limit is None else velocity_limit, float)
    alim = np.asarray(
        spec.acceleration_limit if acceleration_limit is None else acceleration_limit, float
    )
    lower, upper = np.asarray(spec.lower, float), np.asarray(spec.upper, float)
    n = t.shape[0]

    sol = solve_ik(spec, T, apply_limits=False)
    q = sol.q  # (N, 8, 6), wrapped, NaN where out of reach
    _fix_singular_wrist(spec, T, sol)
    reach = sol.status != OUT_OF_REACH  # (N, 8)

    # re-pair the two wrist solutions of each arm branch across the wrist singularity
    pairs = q.reshape(n, 4, 2, 6)
    wrist = pairs[..., 3:]
    same = np.abs(_wrap(wrist[1:] - wrist[:-1])).sum(axis=(2, 3))
    crossed = np.abs(_wrap(wrist[1:] - wrist[:-1, :, ::-1])).sum(axis=(2, 3))
    swap = np.nan_to_num(crossed, nan=np.inf) < np.nan_to_num(same, nan=np.inf)
    parity = np.concatenate([np.zeros((1, 4), int), np.cumsum(swap, axis=0) % 2])  # (N, 4)
    index = np.stack([parity, 1 - parity], axis=2)  # (N, 4, 2)
    pairs = np.take_along_axis(pairs, index[..., None], axis=2)
    reach_pairs = np.take_along_axis(reach.reshape(n, 4, 2), index, axis=2)
    q = np.moveaxis(pairs.reshape(n, 8, 6), 0, 1)  # (8, N, 6)
    reach = np.moveaxis(reach_pairs.reshape(n, 8), 0, 1)  # (8, N)

    feasible = np.ones(8, bool)
    reason = ["ok"] * 8
    fail_index = np.full(8, -1)
    fail_joint = np.full(8, -1)

    def reject(mask_bnj: np.ndarray, why: str) -> None:
        idx, joint = _first_true(mask_bnj)
        for b in np.flatnonzero((idx >= 0) & feasible):
            feasible[b] = False
            reason[b] = why
            fail_index[b] = idx[b]
            fail_joint[b] = joint[b] if why != "out_of_reach" else -1

    reject(~reach[:, :, None], "out_of_reach")
    q = np.where(reach[:, :, None], q, 0.0)
    q = np.unwrap(q, axis=1)
    steps = np.abs(np.diff(q, axis=1))
    reject(np.concatenate([np.zeros((8, 1, 6), bool), steps > max_step], axis=1), "discontinuity")

    # shift each joint's whole trajectory by 2 pi k into the limits where it fits
    shifts = 2 * np.pi * np.array([0, -1, 1, -2, 2])
    lo_q, hi_q = q.min(axis=1), q.max(axis=1)  # (8, 6)
    fits = (lo_q[..., None] + shifts >= lower[:, None] - 1e-9) & (
        hi_q[..., None] + shifts <= upper[:, None] + 1e-9
    )
    best = np.argmax(fits, axis=-1)
    q = q + np.where(fits.any(axis=-1), shifts[best], 0.0)[:, None, :]
    reject((q < lower - 1e-9) | (q > upper + 1e-9), "joint_limits")

    qd, qdd = DERIVATIVES[derivative](t, q)
    reject(np.abs(qd) > vlim, "velocity_limit")
    reject(np.abs(qdd) > alim, "acceleration_limit")

    unreachable = ~reach.all(axis=1)
    for array in (q, qd, qdd):
        array[unreachable] = np.nan
    labels = tuple(BRANCH_LABELS)
    return PathTrack(
        times=t,
        q=q,
        qd=qd,
        qdd=qdd,
        feasible=feasible,
        reason=tuple(reason),
        fail_index=fail_index,
        fail_joint=fail_joint,
        labels=labels,
        derivative=derivative,
    )
