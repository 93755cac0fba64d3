"""Inverse dynamics along a trajectory (eq. 5.2) with pinocchio's RNEA.

``tau = M(q) qdd + C(q, qd) qd + F(qd) + G(q) - J(q)^T w``: pinocchio's recursive Newton-Euler
algorithm gives the first, second and gravity terms (with the payload in link 6 and, if the model
was built with ``motor_inertia=True``, the reflected rotor inertia as armature); ``F`` is the
model's friction (:meth:`~taskgrasp.models.arms.spec.ArmModel.friction_torque`); ``w`` is the
wrench the environment applies to the tool, so the motors must supply ``-J^T w``.
"""

from __future__ import annotations

import numpy as np

from taskgrasp.models.arms.spec import ArmModel

from .errors import KinematicsInputError

__all__ = ["external_torque", "gravity_torque", "inverse_dynamics", "wrench_to_flange"]


def _joint_array(x, name: str, n: int | None = None) -> np.ndarray:
    a = np.asarray(x, dtype=np.float64)
    if a.ndim == 1:
        a = a[None]
    if a.ndim != 2 or a.shape[1] != 6 or (n is not None and a.shape[0] != n):
        want = f"({n}, 6)" if n is not None else "(N, 6)"
        raise KinematicsInputError(
            f"{name}: expected shape {want} (one row of 6 joint values per waypoint); found "
            f"{np.shape(x)}."
        )
    if not np.all(np.isfinite(a)):
        index = int(np.argwhere(~np.isfinite(a))[0][0])
        raise KinematicsInputError(
            f"{name}: expected finite values; found NaN/inf at waypoint {index}. Infeasible "
            "branches carry NaN joint trajectories: pass only feasible ones."
        )
    return a


def _pool(arm: ArmModel):
    import pinocchio as pin

    pool = getattr(arm, "_pin_pool", None)
    if pool is None:
        pool = pin.ModelPool(arm.model, 1)
        arm._pin_pool = pool
    return pool


def inverse_dynamics(arm: ArmModel, q, qd, qdd, *, wrench=None) -> np.ndarray:
    """Joint torques along a trajectory, N m.

    Parameters
    ----------
    arm : ArmModel
    q, qd, qdd : (N, 6) arrays
        rad, rad/s, rad/s^2 (robot joint convention).
    wrench : (6,) or (N, 6) array, optional
        ``[fx, fy, fz, tx, ty, tz]`` the environment applies to the tool, in the flange frame,
        torque about the flange origin (N, N m).

    Returns
    -------
    (N, 6) array
    """
    import pinocchio as pin

    q = _joint_array(q, "q")
    n = q.shape[0]
    qd = _joint_array(qd, "qd", n)
    qdd = _joint_array(qdd, "qdd", n)
    tau = pin.rneaInParallel(
        1, _pool(arm), np.asfortranarray(q.T), np.asfortranarray(qd.T), np.asfortranarray(qdd.T)
    ).T
    tau = tau + arm.friction_torque(qd)
    if wrench is not None:
        tau = tau + external_torque(arm, q, wrench)
    return tau


def external_torque(arm: ArmModel, q, wrench) -> np.ndarray:
    """``-J(q)^T w``: motor torques that balance a wrench ``w`` on the tool, (N, 6) N m.

    ``J`` is the flange Jacobian in the flange (LOCAL) frame; ``wrench`` as in
    :func:`inverse_dynamics`.
    """
    import pinocchio as pin

    q = _joint_array(q, "q")
    w = np.asarray(wrench, dtype=np.float64)
    w = np.broadcast_to(w if w.ndim == 2 else w[None], (q.shape[0], 6)) if w.size else w
    w = _joint_array(w, "wrench", q.shape[0])
    out = np.empty_like(q)
    model, data, fid = arm.model, arm.data, arm.flange_frame_id
    for k in range(q.shape[0]):
        J = pin.computeFrameJacobian(model, data, q[k], fid, pin.ReferenceFrame.LOCAL)
        out[k] = -J.T @ w[k]
    return out


def gravity_torque(arm: ArmModel, q) -> np.ndarray:
    """Static gravity torques ``G(q)``, (N, 6) N m (payload included)."""
    import pinocchio as pin

    q = _joint_array(q, "q")
    return np.stack([pin.computeGeneralizedGravity(arm.model, arm.data, qk) for qk in q])


def wrench_to_flange(wrench_object, T_flange_object) -> np.ndarray:
    """Re-express object-frame wrenches (torque about the object origin) in the flange frame.

    Parameters
    ----------
    wrench_object : (N, 6) array
        ``[f, tau]`` in the object frame, torque about the object origin.
    T_flange_object : (4, 4) or (N, 4, 4) array
        The object's pose in the flange frame (fixed by the grasp).

    Returns
    -------
    (N, 6) array
        ``[R f, R tau + p x R f]``: the same wrench in flange axes, torque about the flange origin.
    """
    w = np.asarray(wrench_object, float)
    T = np.asarray(T_flange_object, float)
    R, p = T[..., :3, :3], T[..., :3, 3]
    f = np.einsum("...ij,...j->...i", R, w[..., :3])
    tau = np.einsum("...ij,...j->...i", R, w[..., 3:]) + np.cross(p, f)
    return np.concatenate([f, tau], axis=-1)
