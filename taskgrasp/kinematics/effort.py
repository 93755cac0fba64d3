"""Task motion effort of a grasp (dissertation 5.1): Q_e (eq. 5.3) and Q_se (eq. 5.4).

``Q_e = int tau(t)^T W tau(t) dt`` (W: joint weights, identity by default) and
``Q_se = int (tau(t) o qd(t))^T W (tau(t) o qd(t)) dt`` (``o`` = per-joint product, the squared
mechanical power of the joints), both by the trapezoidal rule on the trajectory's time grid,
units N^2 m^2 s and W^2 s. :func:`evaluate_motion_effort` runs path tracking on all 8 branches,
inverse dynamics on the feasible ones, and keeps the branch with the least effort. A grasp with
no feasible branch gets ``q_e = nan`` and a reason: failure is never a score.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from taskgrasp.models.arms.spec import ArmModel, Payload, build_arm

from ._validate import rigid_transforms, time_vector
from .dynamics import inverse_dynamics, wrench_to_flange
from .errors import KinematicsInputError
from .tracking import PathTrack, flange_trajectory, track_path

__all__ = [
    "CRITERIA",
    "EffortResult",
    "evaluate_motion_effort",
    "grasp_motion_effort",
    "motion_effort",
    "squared_power_effort",
]


def _weights(weights, n: int = 6) -> np.ndarray:
    if weights is None:
        return np.eye(n)
    W = np.asarray(weights, dtype=np.float64)
    if W.shape == (n,):
        W = np.diag(W)
    if W.shape != (n, n) or not np.all(np.isfinite(W)):
        raise KinematicsInputError(
            f"weights: expected {n} finite joint weights or a ({n}, {n}) matrix; found shape "
            f"{np.shape(weights)}."
        )
    if np.any(np.linalg.eigvalsh(0.5 * (W + W.T)) < -1e-12):
        raise KinematicsInputError(
            "weights: expected a positive semi-definite weighting (non-negative joint weights); "
            f"found {W.tolist()}."
        )
    return W


def _integrate(times, integrand: np.ndarray) -> np.ndarray:
    return np.trapezoid(integrand, times, axis=-1)


def motion_effort(times, tau, weights=None) -> np.ndarray | float:
    """Q_e (eq. 5.3): ``int tau^T W tau dt``.

    Parameters
    ----------
    times : (N,) array, s, strictly increasing
    tau : (N, 6) or (B, N, 6) array, N m
    weights : (6,) or (6, 6) array, optional

    Returns
    -------
    float or (B,) array, N^2 m^2 s
    """
    tau = np.asarray(tau, float)
    t = time_vector(times, "times", tau.shape[-2], min_length=2)
    W = _weights(weights, tau.shape[-1])
    return _integrate(t, np.einsum("...i,ij,...j->...", tau, W, tau))


def squared_power_effort(times, tau, qd, weights=None) -> np.ndarray | float:
    """Q_se (eq. 5.4): ``int (tau o qd)^T W (tau o qd) dt``, W^2 s."""
    power = np.asarray(tau, float) * np.asarray(qd, float)
    return motion_effort(times, power, weights)


#: Registry of effort criteria: name -> f(times, tau (B, N, 6), qd (B, N, 6), W) -> (B,).
CRITERIA = {
    "q_e": lambda t, tau, qd, W: motion_effort(t, tau, W),
    "q_se": lambda t, tau, qd, W: squared_power_effort(t, tau, qd, W),
}


@dataclass
class EffortResult:
    """Motion effort of one grasp on one arm.

    Attributes
    ----------
    feasible : bool
        At least one branch tracks the whole trajectory.
    q_e, q_se : float
        Of the best branch; NaN if infeasible.
    best_branch : int
        Index into the 8 branches (-1 if infeasible).
    label : str
        Its configuration label ("" if infeasible).
    reason : str
        ``"ok"``, or why no branch is feasible (every branch's reason and waypoint).
    branch_q_e, branch_q_se : (8,) arrays
        NaN on infeasible branches.
    tau : (8, N, 6) array
        Joint torques, N m (NaN on infeasible branches).
    track : PathTrack
    criterion : str
    """

    feasible: bool
    q_e: float
    q_se: float
    best_branch: int
    label: str
    reason: str
    branch_q_e: np.ndarray
    branch_q_se: np.ndarray
    tau: np.ndarray
    track: PathTrack
    criterion: str

    def branch_table(self) -> list[dict]:
        """One dict per branch: label, feasible, reason, fail waypoint, Q_e, Q_se."""
        tr = self.track
        return [
            {
                "branch": b,
                "label": tr.labels[b],
                "feasible": bool(tr.feasible[b]),
                "reason": tr.reason[b],
                "fail_waypoint": int(tr.fail_index[b]),
                "q_e": float(self.branch_q_e[b]),
                "q_se": float(self.branch_q_se[b]),
            }
            for b in range(len(tr.labels))
        ]


def evaluate_motion_effort(
    arm: ArmModel,
    times,
    T_base_flange,
    *,
    weights=None,
    wrench=None,
    criterion: str = "q_e",
    derivative: str = "central",
    velocity_limit=None,
    acceleration_limit=None,
    max_step: float = 0.5,
) -> EffortResult:
    """Track the flange trajectory on all branches, price each feasible one, keep the least.

    Parameters
    ----------
    arm : ArmModel
        With the mounted hand (+ tool) as its payload.
    times : (N,) array, s
    T_base_flange : (N, 4, 4) array
        See :func:`~taskgrasp.kinematics.tracking.flange_trajectory`.
    weights : (6,) or (6, 6) array, optional
        Joint weights W of eqs. 5.3/5.4.
    wrench : (N, 6) or (6,) array, optional
        Task wrench on the tool in the flange frame (see
        :func:`~taskgrasp.kinematics.dynamics.inverse_dynamics`).
    criterion : str
        ``"q_e"`` or ``"q_se"`` (a key of :data:`CRITERIA`): which one picks the best branch.
    derivative, velocity_limit, acceleration_limit, max_step
        Passed to :func:`~taskgrasp.kinematics.tracking.track_path`.

    Returns
    -------
    EffortResult
    """
    if criterion not in CRITERIA:
        raise KinematicsInputError(
            f"criterion: expected one of {sorted(CRITERIA)}; found {criterion!r}."
        )
    W = _weights(weights)
    track = track_path(
        arm.spec,
        times,
        T_base_flange,
        derivative=derivative,
        velocity_limit=velocity_limit,
        acceleration_limit=acceleration_limit,
        max_step=max_step,
    )
    n_branch, n = track.q.shape[:2]
    tau = np.full(track.q.shape, np.nan)
    q_e = np.full(n_branch, np.nan)
    q_se = np.full(n_branch, np.nan)
    good = np.flatnonzero(track.feasible)
    if good.size:
        flat = [x[good].reshape(-1, 6) for x in (track.q, track.qd, track.qdd)]
        w = None
        if wrench is not None:
            w = np.broadcast_to(np.asarray(wrench, float), (n, 6))
            w = np.broadcast_to(w, (good.size, n, 6)).reshape(-1, 6)
        tau_good = inverse_dynamics(arm, *flat, wrench=w).reshape(good.size, n, 6)
        tau[good] = tau_good
        q_e[good] = motion_effort(track.times, tau_good, W)
        q_se[good] = squared_power_effort(track.times, tau_good, track.qd[good], W)
    if not good.size:
        reason = "no feasible branch: " + "; ".join(track.describe(b) for b in range(n_branch))
        return EffortResult(False, np.nan, np.nan, -1, "", reason, q_e, q_se, tau, track, criterion)
    score = q_e if criterion == "q_e" else q_se
    best = int(good[np.argmin(score[good])])
    return EffortResult(
        True,
        float(q_e[best]),
        float(q_se[best]),
        best,
        track.labels[best],
        "ok",
        q_e,
        q_se,
        tau,
        track,
        criterion,
    )


def grasp_motion_effort(
    spec,
    times,
    T_task_object,
    T_object_wrist,
    *,
    T_base_task=None,
    T_flange_wrist=None,
    hand=None,
    tool_mass: float = 0.0,
    wrench_object=None,
    motor_inertia: bool = False,
    friction: bool = False,
    **options,
) -> EffortResult:
    """Motion effort of one grasp for one task motion on one arm (the whole chain of 5.1).

    Parameters
    ----------
    spec : ArmSpec
    times : (N,) array, s
    T_task_object : (N, 4, 4) array
        The TMS: tool poses in the task frame.
    T_object_wrist : (4, 4) array
        The grasp: the hand's wrist frame in the object frame.
    T_base_task : (4, 4) array, optional
        Task placement in the arm base frame.
    T_flange_wrist : (4, 4) array, optional
        How the hand is mounted on the flange.
    hand : Payload, optional
        The hand's mass/COM/inertia in the flange frame.
    tool_mass : float
        kg, a point mass at the object origin (rigidly held).
    wrench_object : (N, 6) array, optional
        Contact wrench on the tool in the object frame (see
        :class:`~taskgrasp.kinematics.builtin_motions.TaskMotion`); None = none.
    motor_inertia, friction : bool
        Passed to :func:`~taskgrasp.models.arms.spec.build_arm`.
    **options
        Passed to :func:`evaluate_motion_effort` (weights, criterion, derivative, limits).
    """
    grasp = rigid_transforms(T_object_wrist, "T_object_wrist")[0]
    mount = (
        np.eye(4)
        if T_flange_wrist is None
        else rigid_transforms(T_flange_wrist, "T_flange_wrist")[0]
    )
    T_flange_object = mount @ np.linalg.inv(grasp)
    payload = hand if hand is not None else Payload(0.0, name="none")
    if tool_mass > 0:
        payload = payload.combined(Payload(float(tool_mass), name="tool"), T_flange_object)
    arm = build_arm(spec, payload=payload, motor_inertia=motor_inertia, friction=friction)
    T_base_flange = flange_trajectory(T_task_object, grasp, T_base_task, mount)
    wrench = None
    if wrench_object is not None and np.any(np.asarray(wrench_object) != 0):
        wrench = wrench_to_flange(wrench_object, T_flange_object)
    return evaluate_motion_effort(arm, times, T_base_flange, wrench=wrench, **options)
