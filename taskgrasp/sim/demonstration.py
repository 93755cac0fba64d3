"""Simulated tool-use demonstrations in pybullet DIRECT dynamics (SIMULATED data).

A demonstrator drives a rigid tool (an :class:`~taskgrasp.models.objects.ObjectModel` with its
real mass and principal inertia) along a reference trajectory with a **compliant 6-D
controller**: a spring-damper wrench toward the reference pose applied at the COM (the hand's
wrench), plus gravity compensation, the reference acceleration feed-forward and an optional
feed-forward force or wrench (the demonstrator's "pressure"; a wrench when the demonstrator
presses at a point away from the COM, as a finger on a knife's spine), clipped to a maximum
hand force/torque.
The tool meets an environment (:mod:`taskgrasp.sim.environments`); contact forces arise from
Bullet's contact solver.

Wrench convention (eq. 3.5 of the dissertation)
------------------------------------------------
Every wrench is ``[fx, fy, fz, tx, ty, tz]`` in the **tool (object) frame**, torque about the
tool's **centre of mass**, N and N m, and is a wrench **applied to the tool** by everything but
the hand:

- contact wrench ``w_c``: the sum over contact points of the normal plus both lateral friction
  forces the environment applies to the tool, with torque ``r x f`` (``r`` from the COM to the
  contact point), plus the force law of a virtual environment (the socket thread);
- non-contact wrench ``w_n = [R^T (m g - m a), -(I alpha + omega x I omega)]``: gravity in the
  tool frame and the d'Alembert inertial terms of the motion (``a``: COM acceleration in the
  world, ``omega``/``alpha``: body-frame angular velocity/acceleration).

``w = w_c + w_n`` is the disturbance the grasp has to resist (the hand applies ``-w``). A tool
held still in free space has ``w = R^T m g``: its weight in the tool frame.

Sampling: the physics runs at ``dt`` (default 1 ms); each record (default 100 Hz) holds the
**mean over its substeps** of the wrenches (so Newton's law holds per record: ``w = -hand
wrench`` up to the controller's clipping), the pose at the end of the window, and the window's
mean accelerations. Per-contact data (points, forces and normals in the tool frame) of each
record's last substep are kept for inspection and tests.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .environments import Environment, build_environment

__all__ = ["ControllerGains", "Demonstration", "NoContactError", "demonstrate"]

GRAVITY = np.array([0.0, 0.0, -9.81])


class NoContactError(RuntimeError):
    """A demonstration in which the tool never touched its environment."""


@dataclass(frozen=True)
class ControllerGains:
    """The demonstrator's compliance.

    Parameters
    ----------
    stiffness : float
        Translational stiffness, N/m (capped per tool at ``m (0.4 / dt)^2`` for stability).
    rot_stiffness : float
        Rotational stiffness, N m/rad (capped per principal axis at ``I_i (0.4 / dt)^2``).
    damping_ratio : float
        Damping as a fraction of critical, per axis.
    max_force, max_torque : float
        Limits of the hand's wrench (N, N m).
    """

    stiffness: float = 300.0
    rot_stiffness: float = 2.0
    damping_ratio: float = 1.0
    max_force: float = 40.0
    max_torque: float = 2.0


@dataclass
class Demonstration:
    """One recorded demonstration.

    Attributes
    ----------
    times : (N,) s, record times (end of each window)
    T_world_tool : (N, 4, 4) tool poses in the task (= world) frame, m
    velocity, omega : (N, 3) COM velocity (m/s) and angular velocity (rad/s), task frame
    acceleration, alpha : (N, 3) window-mean COM and angular accelerations, task frame
    contact_wrench, noncontact_wrench, wrench : (N, 6) tool frame, about the COM (module doc)
    hand_wrench : (N, 6) window-mean wrench the controller applied, tool frame, about the COM
    n_contacts : (N,) int, contact points at the record's last substep (+1 if a virtual
        environment is engaged)
    contacts : list of N dicts with ``points``, ``forces``, ``normals`` (k, 3) tool frame
    mass : float kg;  inertia : (3,) principal moments kg m^2;  friction : float
    """

    times: np.ndarray
    T_world_tool: np.ndarray
    velocity: np.ndarray
    omega: np.ndarray
    acceleration: np.ndarray
    alpha: np.ndarray
    contact_wrench: np.ndarray
    noncontact_wrench: np.ndarray
    wrench: np.ndarray
    hand_wrench: np.ndarray
    n_contacts: np.ndarray
    contacts: list = field(repr=False, default_factory=list)
    mass: float = 0.0
    inertia: np.ndarray = field(default_factory=lambda: np.zeros(3))
    friction: float = 0.0


def _pb():
    import pybullet

    return pybullet


def _quat_to_R(q) -> np.ndarray:
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def _rotvec(R: np.ndarray) -> np.ndarray:
    """Rotation vector of a rotation matrix (angle < pi)."""
    # scalar math: this runs twice per physics step, where numpy's call overhead dominates
    c = min(1.0, max(-1.0, (R[0, 0] + R[1, 1] + R[2, 2] - 1.0) / 2.0))
    angle = math.acos(c)
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s = math.sin(angle)
    if s < 1e-9:
        return 0.5 * v
    return v * (angle / (2 * s))


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a x b`` of (3,) or (k, 3) arrays (np.cross's axis handling costs ~30 us per call)."""
    if a.ndim == 1 and b.ndim == 1:
        x0, x1, x2 = a.tolist()
        y0, y1, y2 = b.tolist()
        return np.array([x1 * y2 - x2 * y1, x2 * y0 - x0 * y2, x0 * y1 - x1 * y0])
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _reference_rates(T_ref: np.ndarray, dt: float):
    """Velocity, acceleration and angular velocity (world) of sampled poses by differences."""
    p = T_ref[:, :3, 3]
    v = np.gradient(p, dt, axis=0)
    a = np.gradient(v, dt, axis=0)
    R = T_ref[:, :3, :3]
    w = np.zeros_like(p)
    for k in range(len(R) - 1):
        w[k] = _rotvec(R[k + 1] @ R[k].T) / dt
    if len(R) > 1:
        w[-1] = w[-2]
    return v, a, w


def _tool_body(pb, cid, tool, T0, cache: Path) -> int:
    path = tool.export_parts_obj(cache / f"{tool.name}.obj")
    shape = pb.createCollisionShape(pb.GEOM_MESH, fileName=str(path), physicsClientId=cid)
    if shape < 0:
        raise RuntimeError(f"tool {tool.name!r}: pybullet could not load its parts from {path}")
    q = _R_to_quat(T0[:3, :3])
    body = pb.createMultiBody(
        baseMass=float(tool.mass),
        baseCollisionShapeIndex=shape,
        basePosition=list(T0[:3, 3]),
        baseOrientation=list(q),
        physicsClientId=cid,
    )
    pb.changeDynamics(
        body,
        -1,
        localInertiaDiagonal=list(np.diag(tool.inertia)),
        lateralFriction=1.0,
        spinningFriction=0.0,
        rollingFriction=0.0,
        linearDamping=0.0,
        angularDamping=0.0,
        collisionMargin=0.0005,
        activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING,
        physicsClientId=cid,
    )
    return body


def _R_to_quat(R) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(R).as_quat()


def demonstrate(
    tool,
    T_ref: np.ndarray,
    *,
    environment: str = "table",
    env_params: dict | None = None,
    force_ff: np.ndarray | None = None,
    dt: float = 1e-3,
    record_hz: float = 100.0,
    gains: ControllerGains = ControllerGains(),
    require_contact: bool = True,
    settle: float = 0.0,
) -> Demonstration:
    """Drive ``tool`` along ``T_ref`` against ``environment`` and record the TWC and TMS.

    Parameters
    ----------
    tool : ObjectModel
        Mesh/parts in its principal frame (COM at the origin), ``mass`` kg, ``inertia`` kg m^2.
    T_ref : (M, 4, 4) array
        Reference tool poses in the task (= world) frame, one per physics step ``dt``.
    environment : str
        Key of :data:`taskgrasp.sim.environments.ENVIRONMENTS`.
    env_params : dict, optional
        Keyword arguments of the environment builder.
    force_ff : (M, 3) or (M, 6) array, optional
        Feed-forward hand force (world, N): the demonstrator's pressure; with six columns, a
        feed-forward hand wrench ``[f, tau]`` (world, N and N m, torque about the COM), e.g.
        a pressure applied at a point ``r`` away from the COM is ``[f, r x f]``.
    dt : float
        Physics step, s. ``1 / (record_hz * dt)`` must be an integer.
    record_hz : float
        Recording rate (100 Hz in the dissertation).
    gains : ControllerGains
    require_contact : bool
        Raise :class:`NoContactError` if no record has a contact.
    settle : float
        Seconds simulated at the first reference pose before recording starts.

    Returns
    -------
    Demonstration
    """
    pb = _pb()
    T_ref = np.asarray(T_ref, float)
    if T_ref.ndim != 3 or T_ref.shape[1:] != (4, 4) or len(T_ref) < 2:
        raise ValueError(f"T_ref: expected (M, 4, 4) poses with M >= 2, found {T_ref.shape}")
    sub = round(1.0 / (record_hz * dt))
    if sub < 1 or abs(sub * record_hz * dt - 1.0) > 1e-9:
        raise ValueError(f"record_hz={record_hz} and dt={dt}: expected 1/(record_hz dt) integer")
    M = len(T_ref)
    ff = np.zeros((M, 6)) if force_ff is None else np.asarray(force_ff, float)
    if ff.ndim != 2 or ff.shape[0] != M or ff.shape[1] not in (3, 6):
        raise ValueError(
            f"force_ff: expected (M, 3) forces or (M, 6) wrenches with M = {M} reference poses, "
            f"found {ff.shape}"
        )
    if ff.shape[1] == 3:
        ff = np.column_stack([ff, np.zeros((M, 3))])
    n_settle = round(settle / dt)
    if n_settle:
        T_ref = np.concatenate([np.repeat(T_ref[:1], n_settle, 0), T_ref])
        ff = np.concatenate([np.repeat(ff[:1], n_settle, 0), ff])
    v_ref, a_ref, w_ref = _reference_rates(T_ref, dt)
    if n_settle:
        v_ref[:n_settle] = a_ref[:n_settle] = w_ref[:n_settle] = 0.0

    m = float(tool.mass)
    Ib = np.diag(np.asarray(tool.inertia, float)).copy()
    cap = (0.4 / dt) ** 2
    K = min(gains.stiffness, m * cap)
    D = 2 * gains.damping_ratio * np.sqrt(K * m)
    Kr = np.minimum(gains.rot_stiffness, Ib * cap)
    Dr = 2 * gains.damping_ratio * np.sqrt(Kr * Ib)

    cid = pb.connect(pb.DIRECT)
    try:
        pb.setGravity(*GRAVITY, physicsClientId=cid)
        pb.setPhysicsEngineParameter(
            fixedTimeStep=dt, numSolverIterations=50, numSubSteps=0, physicsClientId=cid
        )
        env: Environment = build_environment(environment, pb, cid, **(env_params or {}))
        with tempfile.TemporaryDirectory(prefix="taskgrasp-demo-") as tmp:
            body = _tool_body(pb, cid, tool, T_ref[0], Path(tmp))
        pb.resetBaseVelocity(body, list(v_ref[0]), list(w_ref[0]), physicsClientId=cid)
        env_bodies = set(env.bodies)

        n_rec = (len(T_ref) - n_settle) // sub
        out = {
            k: np.zeros((n_rec, 6)) for k in ("contact_wrench", "noncontact_wrench", "hand_wrench")
        }
        poses = np.zeros((n_rec, 4, 4))
        vel, omg, acc, alp = (np.zeros((n_rec, 3)) for _ in range(4))
        n_contacts = np.zeros(n_rec, dtype=int)
        contacts: list = []
        acc_c, acc_n, acc_h = np.zeros(6), np.zeros(6), np.zeros(6)
        p, q = pb.getBasePositionAndOrientation(body, physicsClientId=cid)
        v, w = pb.getBaseVelocity(body, physicsClientId=cid)
        p, v, w = np.array(p), np.array(v), np.array(w)
        R = _quat_to_R(q)
        v_win0, w_win0 = v.copy(), w.copy()
        rec = 0
        for k in range(len(T_ref)):
            Rr, pr = T_ref[k, :3, :3], T_ref[k, :3, 3]
            # the hand: spring-damper toward the reference + feed-forwards, clipped
            F = K * (pr - p) + D * (v_ref[k] - v) + m * a_ref[k] - m * GRAVITY + ff[k, :3]
            nF = np.linalg.norm(F)
            if nF > gains.max_force:
                F *= gains.max_force / nF
            e_b = _rotvec(R.T @ Rr)
            wb = R.T @ w
            tau_b = Kr * e_b + Dr * (R.T @ w_ref[k] - wb)
            tau_b += _cross(wb, Ib * wb)  # cancel the gyroscopic term of the reference motion
            tau_b += R.T @ ff[k, 3:]
            nT = np.linalg.norm(tau_b)
            if nT > gains.max_torque:
                tau_b *= gains.max_torque / nT
            tau = R @ tau_b
            # a virtual environment (socket thread): a force law on the tool
            f_v, tau_v, engaged = (
                env.virtual(p, R, v, w) if env.virtual else (np.zeros(3), np.zeros(3), False)
            )
            pb.applyExternalForce(body, -1, list(F + f_v), list(p), pb.WORLD_FRAME,
                                  physicsClientId=cid)  # fmt: skip
            pb.applyExternalTorque(body, -1, list(tau + tau_v), pb.WORLD_FRAME,
                                   physicsClientId=cid)  # fmt: skip
            pb.stepSimulation(physicsClientId=cid)
            v_prev, w_prev, R_prev = v, w, R
            p, q = pb.getBasePositionAndOrientation(body, physicsClientId=cid)
            v, w = pb.getBaseVelocity(body, physicsClientId=cid)
            p, v, w = np.array(p), np.array(v), np.array(w)
            R = _quat_to_R(q)
            # contact wrench of this substep (world -> tool frame about the COM)
            pts, fns, fts, ns = [], [], [], []
            for c in pb.getContactPoints(bodyA=body, physicsClientId=cid):
                if c[2] not in env_bodies:
                    continue
                pts.append(c[5])
                ns.append(c[7])
                fns.append(c[9] * np.array(c[7]))
                fts.append(c[10] * np.array(c[11]) + c[12] * np.array(c[13]))
            fc_w, tc_w = f_v.copy(), tau_v.copy()  # virtual force acts at the COM (+ its torque)
            fs = []
            if pts:
                P, Fn, Ft = np.asarray(pts) - p, np.asarray(fns), np.asarray(fts)
                # pybullet reports the lateral friction directions of the contact manifold's
                # own body order (which depends on the shape types: a compound tool and a
                # single hull come out swapped) and flips only the normal for bodyA = tool.
                # Resolve the friction sign from the tool's momentum balance this substep.
                target = m * (v - v_prev) / dt - F - m * GRAVITY - f_v
                sgn = 1.0
                if np.linalg.norm(Fn.sum(0) - Ft.sum(0) - target) < np.linalg.norm(
                    Fn.sum(0) + Ft.sum(0) - target
                ):
                    sgn = -1.0
                Fw = Fn + sgn * Ft
                fs = list(Fw)
                fc_w += Fw.sum(0)
                tc_w += _cross(P, Fw).sum(0)
            acc_c += np.concatenate([R_prev.T @ fc_w, R_prev.T @ tc_w])
            # non-contact: gravity in the tool frame + d'Alembert terms
            a_w = (v - v_prev) / dt
            wb_prev = R_prev.T @ w_prev
            al_b = R_prev.T @ (w - w_prev) / dt
            acc_n += np.concatenate(
                [R_prev.T @ (m * GRAVITY - m * a_w), -(Ib * al_b + _cross(wb_prev, Ib * wb_prev))]
            )
            acc_h += np.concatenate([R_prev.T @ F, tau_b])
            if (k + 1 - n_settle) % sub == 0 and k + 1 > n_settle and rec < n_rec:
                out["contact_wrench"][rec] = acc_c / sub
                out["noncontact_wrench"][rec] = acc_n / sub
                out["hand_wrench"][rec] = acc_h / sub
                poses[rec, :3, :3], poses[rec, :3, 3], poses[rec, 3, 3] = R, p, 1.0
                vel[rec], omg[rec] = v, w
                acc[rec] = (v - v_win0) / (sub * dt)
                alp[rec] = (w - w_win0) / (sub * dt)
                n_contacts[rec] = len(pts) + int(engaged)
                Rt = R.T
                contacts.append(
                    {
                        "points": (np.asarray(pts).reshape(-1, 3) - p) @ Rt.T,
                        "forces": np.asarray(fs).reshape(-1, 3) @ Rt.T,
                        "normals": np.asarray(ns).reshape(-1, 3) @ Rt.T,
                    }
                )
                rec += 1
            if k + 1 == n_settle or (k + 1 > n_settle and (k + 1 - n_settle) % sub == 0):
                acc_c, acc_n, acc_h = np.zeros(6), np.zeros(6), np.zeros(6)
                v_win0, w_win0 = v.copy(), w.copy()
    finally:
        pb.disconnect(cid)
    n_rec = rec
    demo = Demonstration(
        times=(np.arange(n_rec) + 1) * sub * dt,
        T_world_tool=poses[:n_rec],
        velocity=vel[:n_rec],
        omega=omg[:n_rec],
        acceleration=acc[:n_rec],
        alpha=alp[:n_rec],
        contact_wrench=out["contact_wrench"][:n_rec],
        noncontact_wrench=out["noncontact_wrench"][:n_rec],
        wrench=out["contact_wrench"][:n_rec] + out["noncontact_wrench"][:n_rec],
        hand_wrench=out["hand_wrench"][:n_rec],
        n_contacts=n_contacts[:n_rec],
        contacts=contacts,
        mass=m,
        inertia=Ib,
        friction=env.friction,
    )
    if require_contact and not demo.n_contacts.any():
        raise NoContactError(
            f"tool {tool.name!r} never touched environment {environment!r} in {n_rec} records "
            f"({n_rec / record_hz:.2f} s); expected contact in at least one record. The "
            "trajectory stays clear of the environment: move it onto the surface (check the "
            "task's start height/offsets) or pass require_contact=False for free-space motion."
        )
    return demo
