"""Dynamic execution of a planned grasp: close, lift, then the task (SIMULATED, pybullet).

A planned grasp (wrist pose ``T_object_wrist``, pre-grasp ``q_start``, closed ``q``) is executed
in pybullet **dynamics with gravity** in an :class:`Executor`'s own DIRECT client (the shared
kinematic client of :func:`~taskgrasp.sim.client.get_client` is never touched).

Bodies
------
- **Hand**: the URDF of :func:`~taskgrasp.models.hands.hand_urdf` (its link masses and
  inertias), loaded with a *free* base held by a fixed constraint whose child frame is moved
  every step: a stiff, force-limited position-controlled wrist (the arm). The Barrett is driven
  by its motor model (4 motors, coupling, clutch: below); other hands by one
  ``POSITION_CONTROL`` motor per joint at the hand's limits (:func:`joint_torque_limits`).
- **Object**: a dynamic body with its library mass and principal inertia (the object frame is
  the principal frame, COM at the origin), collision shape = a compound of its convex parts.
- **Support**: ``"table"`` (lift trials) puts a table top under the object at its upright design
  pose (``T_design_object`` rotation, lowest point on the table); ``"none"`` is free space.

Phases (times in :class:`ExecutionParams`)
------------------------------------------
1. *reach*: the object is placed at its nominal pose times a seeded error
   (:class:`Perturbation`); the wrist goes to the planned pose with the pre-grasp posture. If
   the hand then overlaps the object, the wrist backs off along its approach axis (a guarded
   move, at most ``backoff``), then on until it touches without overlapping (at most
   ``reach_tol`` more: a tolerated overlap would make the wrist press the fixtured object with
   tens of N that push it out at the release). Pre-grasps are tried in turn: the planned one,
   the open hand, then pre-shapes part-way to the closed grasp (``preshapes``); when none
   clears both the object and the table the trial is ``unreachable``.
2. *close*: the object is held by a fixture (a fixed constraint, as a part held in a known
   pose); the joint (Barrett: motor) targets move from ``q_start`` to the planned ``q`` plus
   ``squeeze`` rad (m for prismatic fingers) along the closing direction, so the motors end up
   pressing at their torque limits.
   The fixture is then released and the object settles into the grasp for ``settle_time``
   with the wrist still (only a displacement beyond ``settle_tol`` fails here); its pose in the
   wrist frame at the end is the **grasp reference**.
3. *lift*: the wrist rises ``lift_height`` (min-jerk) and holds ``hold_time``.
4. *task* (optional :class:`TaskDisturbance`): the wrist follows the recorded task motion (TMS)
   while the recorded contact wrench (TWC) is applied at the object's COM, in their order and
   timing (*replay*, free space). With ``TaskDisturbance.environment`` the task is *performed*
   instead: the tool starts at its first recorded pose in the task's environment
   (:mod:`~taskgrasp.sim.environments`: table, strip, socket thread), no lift, and the wrist
   follows the TMS with a compliant force limit (``task_wrist_force``). A motion that turns
   the tool beyond ``wrist_range_deg`` is performed as a ratchet (below).

Turning tasks: the ratchet (``wrist_range_deg``, default 180 deg)
------------------------------------------------------------------
A recorded motion that turns the tool beyond the wrist's range (bulb screwing: 4.6 turns) is
cut into strokes (:func:`rotation_strokes`: the turning axis and angle from the recorded
rotations). After each stroke the environment holds the tool (a fixture at its current pose,
as the socket holds the bulb), the hand opens to its pre-grasp, the wrist turns back by the
stroke's angle about the tool's turning axis (through its COM), the hand re-closes (the same
grasp relative to the tool, turned back about its axis: valid for tools symmetric about that
axis) and the fixture lets go while the tool settles; the slip is then re-referenced, the
tool relocalised in the hand, and the motion and the wrench replay continue from the stroke's
end. Each stroke replays its recorded time through a warp that starts and ends at rest
(``stroke_ramp_time``). No slip is checked during a regrasp (phase ``regrasp``, not in the
trace); a blocked wrist still fails. ``ExecutionResult.max_wrist_rotation`` (the wrist's
unwrapped rotation from the task start) and ``regrasps`` report it.

Hold check
----------
:meth:`Executor.holds` lifts and holds a grasp with no pose error and no task: a grasp that
fails it does not hold under the motor model, to be reported apart from task failures.

Success and failure
-------------------
Slip = the object's pose in the wrist frame relative to the grasp reference: position change
of the COM (m) and rotation angle (rad), traced from the lift start (time 0) to the end. A
trial fails at the first step where the slip exceeds ``pos_tol`` (default 2 cm) or
``angle_tol_deg`` (15 deg): ``drop`` if the object has no contact with the hand
``drop_window`` s later, else ``slip``.
``collision``: the wrist lags its reference by more than ``block_tol`` for ``block_time`` (the
arm is blocked by a
contact), or the hand presses an environment body with more than ``collision_force`` N during
the task. ``unreachable``: see phase 1. Failures are labels, never scores.

Gravity and the replayed TWC
----------------------------
The TWC ``wrench`` column (see :mod:`taskgrasp.sim.demonstration`) is ``w_c + w_n``: contacts
plus gravity and d'Alembert inertial terms. Gravity is simulated here, so replaying ``wrench``
would count it twice. With ``follow_motion=True`` (default) the wrist follows the TMS, so the
inertial terms arise from the motion itself and only the **contact wrench** ``w_c`` is
applied. With ``follow_motion=False`` (wrist held still) the applied wrench is ``w_c`` plus the
inertial part of ``w_n`` (``w_n`` minus the recorded pose's gravity ``R^T m g``): gravity still
comes only from the simulation.

Joint torque limits (the hand's capability)
-------------------------------------------
:func:`joint_torque_limits`: each joint's limit is ``tip_force x r`` (``tip_force`` =
``ExecutionParams.tip_force``, default the Barrett ``F_MAX = 20 N`` of the dissertation), with
``r`` the distance from the joint axis to its finger's tip frame at the zero posture (the DH
skeleton with Phi3 = 42 deg): 2.17 N m proximal, 1.02 N m distal, 3.02 N m spread at 20 N.
Other hands: the URDF ``effort`` of each joint (N m, or N for prismatic pads), scaled by
``tip_force / 20 N``; they are driven as independent position motors at those limits, their
targets moved to the planned ``q`` plus ``squeeze`` so a finger blocked by the object presses
at its limit.

Barrett BH8-280 motor model (:class:`_BarrettDrive`, :func:`barrett_motor_limits`)
------------------------------------------------------------------------------------
Four motors as in MODELS.md: spread + one flexion motor per finger (motor-to-proximal 125:1,
motor-to-distal 375:1). Per finger, referred to the joints:

- ``finger = tip_force x r_d / 3`` (0.34 N m at 20 N): the flexion motor's limit on the
  coupled coordinate ``m = theta_p`` while the TorqueSwitch is engaged; a gear constraint keeps
  ``theta_d = theta_p / 3 + offset`` and the torque is shared as ``tau_p + tau_d / 3 = finger``;
- breakaway when that motor stalls at ``breakaway_fraction`` of its limit for
  ``breakaway_time`` (the proximal link stopped by contact or its limit, or the finger stalled);
- then ``distal = 3 x finger = tip_force x r_d`` drives the distal joint alone (so the tip
  presses ``tip_force``), and the proximal joint holds its angle: it keeps the breakaway torque
  as a preload and back-drives only beyond ``clutch_hold = n_fingers x tip_force x r_p``;
- the spread motor drives both spread joints to one target (``spread`` = both levers' sum);
- the finger links' weight is compensated, so ``tip_force`` is the contact force budget.

The planned ``q`` gives the motor target: ``m_to = max(q_p + squeeze, (q_d + squeeze -
offset) x 3)``, the planner's clutch law ``theta_d = m / 3`` (:func:`barrett_clutch`).

pybullet is imported only inside :mod:`taskgrasp.sim` and this package (ARCHITECTURE.md).

Inputs and outputs (parameters, uncertainty, recorded tasks, results) live in
:mod:`~taskgrasp.execution.types` and are re-exported here.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from taskgrasp.models.hands import hand_urdf
from taskgrasp.sim.autograsp import palm_direction
from taskgrasp.sim.demonstration import _quat_to_R
from taskgrasp.sim.environments import build_environment

from ._pose import _T, _angle, _inv, _mj, _norm, _pb, _pq
from .drives import (
    BarrettMotorLimits,
    _BarrettDrive,
    _JointDrive,
    barrett_motor_limits,
    closing_directions,
    is_barrett,
    joint_torque_limits,
)
from .ratchet import RotationStrokes, _Regrasp, _task_schedule, _WristTurn, rotation_strokes
from .types import (
    EXECUTION_FAILURES,
    GRAVITY,
    ExecutionInputError,
    ExecutionParams,
    ExecutionResult,
    Perturbation,
    PerturbationDraw,
    TaskDisturbance,
    performed_task,
    task_disturbance,
)

__all__ = [
    "EXECUTION_FAILURES",
    "GRAVITY",
    "ExecutionInputError",
    "ExecutionParams",
    "ExecutionResult",
    "Executor",
    "Perturbation",
    "PerturbationDraw",
    "TaskDisturbance",
    "BarrettMotorLimits",
    "RotationStrokes",
    "barrett_motor_limits",
    "closing_directions",
    "execute_grasp",
    "is_barrett",
    "joint_torque_limits",
    "performed_task",
    "rotation_strokes",
    "task_disturbance",
]


def _nominal_pose(obj, disturbance=None) -> np.ndarray:
    """(4, 4) default nominal object pose: the disturbance's first recorded orientation (or
    the upright design pose), lowest point 0.3 m above the world origin."""
    T = np.eye(4)
    if disturbance is not None and disturbance.T_task_tool is not None:
        T[:3, :3] = disturbance.T_task_tool[0, :3, :3]
    else:
        T[:3, :3] = np.asarray(obj.T_design_object)[:3, :3]
    v = np.asarray(obj.mesh.vertices) @ T[:3, :3].T
    T[:3, 3] = [0.0, 0.0, 0.3 - v[:, 2].min()]
    return T


def _grasp_fields(grasp):
    """``(T_object_wrist, q_start, q)`` of a PlannedGrasp / GraspResult / mapping."""
    get = grasp.get if isinstance(grasp, dict) else lambda k: getattr(grasp, k, None)
    T, q0, q = get("T_object_wrist"), get("q_start"), get("q")
    if T is None or q is None:
        raise ExecutionInputError(
            "execute: expected a grasp with T_object_wrist (4, 4), q_start and q (n_joints,) "
            f"(a PlannedGrasp or GraspResult); found {type(grasp).__name__}."
        )
    T = np.asarray(T, float)
    if T.shape != (4, 4) or not np.isfinite(T).all():
        raise ExecutionInputError(f"execute: T_object_wrist must be a finite (4, 4); {T.shape}.")
    return T, q0, np.asarray(q, float)


# ---------------------------------------------------------------------------- executor
class Executor:
    """A pybullet DIRECT dynamics client that executes grasps of one hand (reused per trial).

    Parameters
    ----------
    hand : HandModel
    params : ExecutionParams
    render : (width, height) or None
        Size of the frames :meth:`execute` can capture (``frames=``), TinyRenderer.
    """

    def __init__(self, hand, params: ExecutionParams | None = None, render=None):
        pb = _pb()
        self.hand = hand
        self.params = params or ExecutionParams()
        self.render = render
        self.cid = pb.connect(pb.DIRECT)
        self.pid = os.getpid()
        self._tmp = tempfile.TemporaryDirectory(prefix="taskgrasp-exec-")
        self.cache = Path(self._tmp.name)
        text = hand_urdf(hand, visual=render is not None)
        digest = hashlib.sha1(text.encode()).hexdigest()[:12]
        self.urdf = self.cache / f"{hand.name}-{digest}.urdf"
        self.urdf.write_text(text, encoding="utf-8")
        self.tau_max = joint_torque_limits(hand, self.params.tip_force)
        self._obj_files: dict = {}
        self._pb = pb
        self._base: dict = {}  # body -> (position, quaternion) since the last step or reset

    # -------------------------------------------------------------- lifecycle
    def close(self) -> None:
        """Disconnect the client and remove its files."""
        pb = _pb()
        if pb.isConnected(self.cid):
            pb.disconnect(self.cid)
        self._tmp.cleanup()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -------------------------------------------------------------- world
    def _reset_world(self, obj, T_world_object, mass_scale, friction, support_z, environment=None):
        pb, cid, p = _pb(), self.cid, self.params
        pb.resetSimulation(physicsClientId=cid)
        pb.setGravity(*GRAVITY, physicsClientId=cid)
        pb.setPhysicsEngineParameter(
            fixedTimeStep=p.dt, numSolverIterations=p.solver_iterations, numSubSteps=0,
            physicsClientId=cid,
        )  # fmt: skip
        env = []
        if support_z is not None:
            shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.6, 0.6, 0.02],
                                            physicsClientId=cid)  # fmt: skip
            vis = -1
            if self.render is not None:
                vis = pb.createVisualShape(
                    pb.GEOM_BOX,
                    halfExtents=[0.6, 0.6, 0.02],
                    rgbaColor=[0.55, 0.45, 0.35, 1],
                    physicsClientId=cid,
                )
            table = pb.createMultiBody(0.0, shape, vis, basePosition=[0, 0, support_z - 0.02],
                                       physicsClientId=cid)  # fmt: skip
            pb.changeDynamics(table, -1, lateralFriction=p.table_friction, physicsClientId=cid)
            env.append(table)
        self._environment = None
        if environment is not None:
            self._environment = build_environment(environment[0], pb, cid, **environment[1])
            env.extend(self._environment.bodies)
        key = obj.name + str(id(obj))
        path = self._obj_files.get(key)
        if path is None:
            path = obj.export_parts_obj(self.cache / f"{obj.name}-{len(self._obj_files)}.obj")
            self._obj_files[key] = path
        shape = pb.createCollisionShape(pb.GEOM_MESH, fileName=str(path), physicsClientId=cid)
        if shape < 0:
            raise RuntimeError(f"object {obj.name!r}: pybullet could not load its parts {path}")
        vis = -1
        if self.render is not None:
            mesh_path = self.cache / f"{obj.name}-visual.obj"
            if not mesh_path.exists():
                obj.export_obj(mesh_path)
            vis = pb.createVisualShape(
                pb.GEOM_MESH,
                fileName=str(mesh_path),
                rgbaColor=[0.85, 0.6, 0.2, 1],
                physicsClientId=cid,
            )
        pos, quat = _pq(T_world_object)
        body = pb.createMultiBody(
            baseMass=float(obj.mass * mass_scale), baseCollisionShapeIndex=shape,
            baseVisualShapeIndex=vis, basePosition=pos, baseOrientation=quat,
            physicsClientId=cid,
        )  # fmt: skip
        inertia = np.diag(np.asarray(obj.inertia, float)) * mass_scale
        pb.changeDynamics(
            body, -1, localInertiaDiagonal=list(inertia), lateralFriction=1.0,
            spinningFriction=0.0, rollingFriction=0.0, linearDamping=0.0, angularDamping=0.0,
            collisionMargin=0.0005, activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING,
            physicsClientId=cid,
        )  # fmt: skip
        hand = pb.loadURDF(
            str(self.urdf), basePosition=[0, 0, 5], useFixedBase=False,
            flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=cid,
        )  # fmt: skip
        joint_idx, link_names = {}, {-1: self.hand.base_link}
        for i in range(pb.getNumJoints(hand, physicsClientId=cid)):
            info = pb.getJointInfo(hand, i, physicsClientId=cid)
            link_names[i] = info[12].decode()
            if info[2] != pb.JOINT_FIXED:
                joint_idx[info[1].decode()] = i
        self._qi = np.array([joint_idx[n] for n in self.hand.joint_names], int)
        self._link_index = {name: i for i, name in link_names.items()}
        for link in link_names:
            pb.changeDynamics(
                hand,
                link,
                lateralFriction=friction,
                spinningFriction=p.spinning_friction,
                physicsClientId=cid,
            )
        pos_i, orn_i = pb.getDynamicsInfo(hand, -1, physicsClientId=cid)[3:5]
        self._T_base_inertial = _T(pos_i, orn_i)
        self._T_inertial_base = _inv(self._T_base_inertial)
        self._base = {}
        return body, hand, env

    def _set_wrist_reset(self, hand_body, T_world_wrist):
        pos, quat = _pq(T_world_wrist @ self._T_base_inertial)
        self._pb.resetBasePositionAndOrientation(hand_body, pos, quat, physicsClientId=self.cid)
        self._base = {}

    def _base_state(self, body) -> tuple:
        """``getBasePositionAndOrientation`` of ``body``, read once per physics step (the
        cache is emptied by every step and reset: nothing else moves a body)."""
        st = self._base.get(body)
        if st is None:
            st = self._base[body] = self._pb.getBasePositionAndOrientation(
                body, physicsClientId=self.cid
            )
        return st

    def _step(self) -> None:
        """One physics step."""
        self._pb.stepSimulation(physicsClientId=self.cid)
        self._base = {}

    def _wrist(self, hand_body) -> np.ndarray:
        pos, quat = self._base_state(hand_body)
        return _T(pos, quat) @ self._T_inertial_base

    def _touch(self, hand_body, obj_body, T_ww, approach, backoff):
        """Back the wrist off (at most ``reach_tol``, 0.25 mm steps) until the hand touches
        the object without overlapping it: a tolerated overlap left by the reach would make
        the wrist press the fixtured object with whatever the contact solver builds up (tens
        of N), which pushes the object out of the grasp at the release."""
        extra, step = 0.0, 2.5e-4
        while self._min_gap(hand_body, obj_body) < 0.0 and extra < self.params.reach_tol:
            extra += step
            T_ww = T_ww.copy()
            T_ww[:3, 3] -= step * approach
            self._set_wrist_reset(hand_body, T_ww)
        return T_ww, backoff + extra

    def _apply_task_wrench(self, obj_body, w) -> None:
        """Apply the replayed wrench ``w`` (6,) (tool frame, about the COM) to the object for
        one step, and the environment's virtual force law (the socket thread) if any."""
        pb, cid = self._pb, self.cid
        pos_o, quat_o = self._base_state(obj_body)
        R_o = _quat_to_R(quat_o)
        pb.applyExternalForce(obj_body, -1, (R_o @ w[:3]).tolist(), list(pos_o),
                              pb.WORLD_FRAME, physicsClientId=cid)  # fmt: skip
        pb.applyExternalTorque(obj_body, -1, (R_o @ w[3:]).tolist(), pb.WORLD_FRAME,
                               physicsClientId=cid)  # fmt: skip
        if self._environment is not None and self._environment.virtual is not None:
            v_o, w_o = pb.getBaseVelocity(obj_body, physicsClientId=cid)
            f_v, tau_v, _ = self._environment.virtual(
                np.asarray(pos_o), R_o, np.asarray(v_o), np.asarray(w_o)
            )
            pb.applyExternalForce(obj_body, -1, list(f_v), list(pos_o), pb.WORLD_FRAME,
                                  physicsClientId=cid)  # fmt: skip
            pb.applyExternalTorque(obj_body, -1, list(tau_v), pb.WORLD_FRAME,
                                   physicsClientId=cid)  # fmt: skip

    def _link_pose(self, hand_body, link: str) -> np.ndarray:
        """(4, 4) world pose of a hand link's URDF frame (its parent joint's frame)."""
        i = self._link_index[link]
        if i < 0:
            return self._wrist(hand_body)
        st = _pb().getLinkState(hand_body, i, computeForwardKinematics=True,
                                physicsClientId=self.cid)  # fmt: skip
        return _T(st[4], st[5])

    def _joint_positions(self, hand_body) -> np.ndarray:
        """(n_joints,) current joint positions of the simulated hand."""
        rows = _pb().getJointStates(hand_body, [int(i) for i in self._qi], physicsClientId=self.cid)
        return np.array([r[0] for r in rows])

    def _drive(self, hand_body) -> _JointDrive:
        """The hand's motor model for this trial's body (Barrett transmission or joints)."""
        return (_BarrettDrive if is_barrett(self.hand) else _JointDrive)(self, hand_body)

    def _squeeze_target(self, q_goal) -> np.ndarray:
        """(n_joints,) the planned ``q`` plus ``squeeze`` along each joint's closing direction
        (also a joint the planner pre-set at its contact, e.g. a thumb placed on the object),
        so a finger blocked by the object presses at its motor limit."""
        hand, p = self.hand, self.params
        direction = closing_directions(hand)
        prismatic = np.array([j.kind == "prismatic" for j in hand.movable_joints])
        extra = np.where(prismatic, p.squeeze_prismatic, p.squeeze)
        return np.clip(q_goal + direction * extra, hand.lower, hand.upper)

    def _min_gap(self, a, b, dist=0.01) -> float:
        rows = _pb().getClosestPoints(a, b, dist, physicsClientId=self.cid)
        return min((r[8] for r in rows), default=dist)

    # -------------------------------------------------------------- run
    def execute(
        self,
        obj,
        grasp,
        *,
        draw: PerturbationDraw | None = None,
        disturbance: TaskDisturbance | None = None,
        support: str = "table",
        T_world_object: np.ndarray | None = None,
        frames: int = 0,
        camera: dict | None = None,
        dry_run: bool = False,
    ) -> ExecutionResult:
        """Execute ``grasp`` on ``obj`` (see the module docstring).

        Parameters
        ----------
        obj : ObjectModel
        grasp : PlannedGrasp, GraspResult or dict
            With ``T_object_wrist`` (4, 4), ``q_start`` (pre-grasp, default the open hand) and
            ``q`` (n_joints,) the planned closed posture.
        draw : PerturbationDraw, optional
            The trial's error (default none).
        disturbance : TaskDisturbance, optional
            The task after the lift (default: lift and hold only).
        support : {"table", "none"}
            A table under the object (lift trials) or free space.
        T_world_object : (4, 4), optional
            Nominal object pose; default: upright design pose on the table (``support="table"``)
            or the disturbance's first tool pose (free space).
        frames : int
            Number of frames to render over the trial (needs ``render`` set on the executor).
        camera : dict, optional
            ``target`` (3,), ``distance``, ``yaw``, ``pitch`` (deg) of the frames' camera.
        dry_run : bool
            Stop after the reach: a successful result with an empty trace if reachable.
        """
        pb, cid, p = _pb(), self.cid, self.params
        t_wall = time.perf_counter()
        if support not in ("table", "none"):
            raise ExecutionInputError(f"support must be 'table' or 'none'; found {support!r}.")
        T_ow, q_start, q_goal = _grasp_fields(grasp)
        hand = self.hand
        q_goal = hand.clip(q_goal)
        q_start = hand.zero() if q_start is None else hand.clip(np.asarray(q_start, float))
        draw = draw or Perturbation.none()

        # nominal object pose in the world
        support_z = None
        if T_world_object is None:
            T_world_object = _nominal_pose(obj, disturbance)
        in_env = disturbance is not None and disturbance.environment is not None
        if in_env:  # the task frame is the world: the tool starts at its first recorded pose
            T_world_object = np.asarray(disturbance.T_task_tool[0], float)
            support = "none"
        T_world_object = np.asarray(T_world_object, float)
        if support == "table":
            v = np.asarray(obj.mesh.vertices) @ T_world_object[:3, :3].T + T_world_object[:3, 3]
            support_z = float(v[:, 2].min())
        # the actual object: nominal x error (on a table: kept on the table)
        T_act = T_world_object.copy()
        T_act[:3, :3] = draw.T_error[:3, :3] @ T_world_object[:3, :3]
        T_act[:3, 3] = T_world_object[:3, 3] + draw.T_error[:3, 3]
        keep_z = support_z
        if in_env:  # the error never pushes the tool below its recorded lowest point
            v = np.asarray(obj.mesh.vertices) @ T_world_object[:3, :3].T + T_world_object[:3, 3]
            keep_z = float(v[:, 2].min())
        if keep_z is not None:
            v = np.asarray(obj.mesh.vertices) @ T_act[:3, :3].T + T_act[:3, 3]
            T_act[2, 3] += max(0.0, keep_z - v[:, 2].min()) if in_env else keep_z - v[:, 2].min()
        obj_body, hand_body, env = self._reset_world(
            obj, T_act, draw.mass_scale, p.friction * draw.friction_scale, support_z,
            (disturbance.environment, dict(disturbance.env_params)) if in_env else None,
        )  # fmt: skip
        T_ww = T_world_object @ T_ow  # planned wrist pose (the robot knows the nominal pose)

        def fail_early(label, message, backoff=0.0):
            z = np.zeros(0)
            return ExecutionResult(
                False, label, "reach", 0.0, message, z, np.zeros(0, dtype="<U5"), z, z,
                np.zeros(0, int), backoff, draw, 0.0, time.perf_counter() - t_wall,
            )  # fmt: skip

        # ---------------------------------------------------------- reach (guarded)
        T_plan = T_ww
        # pre-grasps tried in turn: the planned one, the open hand (a robot opens wider when it
        # would hit the object), then pre-shapes part-way to the closed grasp (when the open
        # fingers would go through the table)
        tries = [q_start, hand.zero()] + [q_start + s * (q_goal - q_start) for s in p.preshapes]
        why = ""
        for q_pre in tries:
            for i, qi in enumerate(self._qi):
                pb.resetJointState(hand_body, int(qi), float(q_pre[i]), physicsClientId=cid)
            approach = T_plan[:3, :3] @ palm_direction(hand, q_pre)
            backoff, step, T_ww = 0.0, 0.001, T_plan
            self._set_wrist_reset(hand_body, T_ww)
            while self._min_gap(hand_body, obj_body) < -p.reach_tol and backoff <= p.backoff:
                backoff += step
                T_ww = T_ww.copy()
                T_ww[:3, 3] -= step * approach
                self._set_wrist_reset(hand_body, T_ww)
            if backoff > p.backoff:
                why = why or (
                    f"the pre-grasp overlaps {obj.name} even after backing off "
                    f"{p.backoff * 1e3:.0f} mm along the approach axis"
                )
                continue
            if any(self._min_gap(hand_body, e) < -p.reach_tol for e in env):
                why = "every pre-grasp (planned, open, pre-shaped) overlaps the table"
                continue
            T_ww, backoff = self._touch(hand_body, obj_body, T_ww, approach, backoff)
            q_start, why = q_pre, ""
            break
        if why:
            return fail_early("unreachable", why, backoff)
        if dry_run:
            r = fail_early(None, "", backoff)
            r.success, r.phase = True, None
            return r
        pos, quat = _pq(T_ww @ self._T_base_inertial)
        wrist_c = pb.createConstraint(hand_body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0],
                                      [0, 0, 0], pos, childFrameOrientation=quat,
                                      physicsClientId=cid)  # fmt: skip
        pb.changeConstraint(wrist_c, pos, quat, maxForce=p.wrist_max_force, physicsClientId=cid)
        opos, oquat = _pq(T_act)
        fixture = pb.createConstraint(obj_body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0],
                                      [0, 0, 0], opos, childFrameOrientation=oquat,
                                      physicsClientId=cid)  # fmt: skip
        pb.changeConstraint(fixture, opos, oquat, maxForce=1e4, physicsClientId=cid)

        # ---------------------------------------------------------- motor targets
        drive = self._drive(hand_body)
        drive.ramp(q_start, self._squeeze_target(q_goal), p.close_time)
        ratchet = _Regrasp(self, obj_body, drive, q_start, self._squeeze_target(q_goal))

        # ---------------------------------------------------------- timeline
        n_close = max(1, round(p.close_time / p.dt))
        n_settle = round(p.settle_time / p.dt)
        n_lift = 0 if in_env else round(p.lift_time / p.dt)
        n_hold = 0 if in_env else round(p.hold_time / p.dt)
        n_task, sched = 0, None
        if disturbance is not None:
            sched = _task_schedule(disturbance, p)
            n_task = len(sched.sample)
        n_pre = n_close + n_settle
        n_total = n_pre + n_lift + n_hold + n_task
        rec_every = max(1, round(1.0 / (p.record_hz * p.dt)))
        frame_steps = set()
        if frames and self.render is not None:
            frame_steps = {int(k) for k in np.linspace(0, n_total - 1, frames).round()}
        out_frames: list = []
        self._cam_target = None

        times, phases, slip_p, slip_a, ncon, f_n = [], [], [], [], [], []
        T_ref_rel = None  # object pose in the wrist frame after the squeeze
        T_lift_end = None
        T_tool0_wrist = None
        failure = phase_fail = None
        fail_time = float("nan")
        message = ""
        end_step = n_total
        window = round(p.drop_window / p.dt)
        ang_tol = np.deg2rad(p.angle_tol_deg)
        n_lag, n_block = 0, max(1, round(p.block_time / p.dt))
        wrist_turn, n_regrasps = _WristTurn(), 0
        # the last wrist command sent, the lift's and the task's (by sample and
        # relocalisation), reused while unchanged
        T_sent = T_lift = T_task = None
        u_lift, task_key, n_loc = None, None, 0
        ref_of = ref_t = ref_Rt = None

        for k in range(n_total):
            # --- phase and references
            s_drive = _mj((k + 1) / n_close) if k < n_close else 1.0  # (_mj(u >= 1) = 1)
            if k < n_close:
                phase = "close"
                T_cmd = T_ww
            elif k < n_pre:
                phase = "settle"
                T_cmd = T_ww
            elif k < n_pre + n_lift + n_hold:
                phase = "lift"
                u = _mj((k - n_pre + 1) / max(n_lift, 1))
                if u != u_lift:  # (the hold repeats u = 1)
                    T_lift, u_lift = T_ww.copy(), u
                    T_lift[2, 3] += p.lift_height * u
                T_cmd = T_lift
            elif sched.stage[j := k - n_pre - n_lift - n_hold] != "move":
                phase = "regrasp"
                st = sched.strokes
                T_cmd, s_drive = ratchet.step(sched.stage[j], sched.u[j], sched.first[j], T_cmd,
                                              st.angles[sched.regrasp[j]], st.axis)  # fmt: skip
            else:
                phase = "task"
                if T_lift_end is None:
                    T_lift_end = T_cmd.copy()
                i = int(sched.sample[j])
                if disturbance.T_task_tool is not None:
                    if T_tool0_wrist is None:  # relocalise the tool in the hand
                        T_o = self._obj_pose(obj_body)
                        T_tool0_wrist = _inv(T_o) @ self._wrist(hand_body)
                        T_world_task = (np.eye(4) if in_env else
                                        T_o @ _inv(disturbance.T_task_tool[0]))  # fmt: skip
                        n_loc += 1
                    if task_key != (i, n_loc):  # (consecutive steps replay one sample)
                        T_task = T_world_task @ disturbance.T_task_tool[i] @ T_tool0_wrist
                        task_key = (i, n_loc)
                    T_cmd = T_task
                self._apply_task_wrench(obj_body, disturbance.wrench[i])
            if k == n_close:  # release the fixture: the object settles into the grasp
                T_ref_rel = _inv(self._wrist(hand_body)) @ self._obj_pose(obj_body)
                pb.removeConstraint(fixture, physicsClientId=cid)
            if k == n_pre:  # the grasp reference: the object pose in the wrist after settling
                T_ref_rel = _inv(self._wrist(hand_body)) @ self._obj_pose(obj_body)
            if k >= n_pre or k == 0:
                if T_cmd is not T_sent:  # the same command as the last step: its pose
                    pos, quat = _pq(T_cmd @ self._T_base_inertial)
                    T_sent = T_cmd
                f_w = p.task_wrist_force if in_env and phase == "task" else p.wrist_max_force
                pb.changeConstraint(wrist_c, pos, quat, maxForce=f_w,
                                    physicsClientId=cid)  # fmt: skip
            drive.step(s_drive)
            self._step()
            if k in frame_steps:
                out_frames.append(((k - n_pre) * p.dt, phase, self._frame(obj_body, camera)))
            if k < n_close:
                continue
            # --- monitor (while settling: against the pose at the release)
            T_w, T_o = self._wrist(hand_body), self._obj_pose(obj_body)
            if phase in ("task", "regrasp"):
                wrist_turn.update(T_w[:3, :3])
            if phase == "regrasp" and sched.stage[j] == "settle" and sched.u[j] >= 1.0:
                # the regrasped tool: new slip reference, relocalised in the hand
                T_ref_rel = _inv(T_w) @ T_o
                T_tool0_wrist = _inv(T_o) @ T_w
                if not in_env:
                    T_world_task = T_o @ _inv(disturbance.T_task_tool[int(sched.sample[j])])
                n_loc += 1
                n_regrasps += 1
            rel = _inv(T_w) @ T_o
            if T_ref_rel is not ref_of:  # the reference's views, taken once per reference
                ref_of, ref_t, ref_Rt = T_ref_rel, T_ref_rel[:3, 3], T_ref_rel[:3, :3].T
            dp = _norm(rel[:3, 3] - ref_t)
            da = _angle(ref_Rt @ rel[:3, :3])
            t_rel = (k - n_pre + 1) * p.dt
            record = k >= n_pre and (k - n_pre) % rec_every == 0 and phase != "regrasp"
            if failure is None:
                lagging = _norm(T_w[:3, 3] - T_cmd[:3, 3]) > p.block_tol
                n_lag = n_lag + 1 if lagging else 0
                blocked = n_lag >= n_block
                pressed = (
                    phase == "task"
                    and bool(env)
                    and any(
                        sum(c[9] for c in pb.getContactPoints(hand_body, e, physicsClientId=cid))
                        > p.collision_force
                        for e in env
                    )
                )
                if blocked or pressed:
                    failure, phase_fail, fail_time = "collision", phase, t_rel
                    message = (
                        "the wrist could not follow its reference (blocked)"
                        if blocked
                        else "the hand pressed the environment"
                    )
                    end_step = k + 1
                    record = True
                elif phase == "regrasp":  # the environment holds the tool, the hand opens
                    pass
                elif (dp > p.pos_tol or da > ang_tol) if k >= n_pre else dp > p.settle_tol:
                    phase_fail, fail_time = phase, t_rel
                    failure = "pending"
                    end_step = min(n_total, k + 1 + window)
                    message = (
                        f"slip {dp * 1e3:.1f} mm / {np.rad2deg(da):.1f} deg exceeded the "
                        f"tolerance {p.pos_tol * 1e3:.0f} mm / {p.angle_tol_deg:.0f} deg"
                        if k >= n_pre
                        else f"the object moved {dp * 1e3:.0f} mm while settling into the "
                        f"grasp (more than {p.settle_tol * 1e3:.0f} mm)"
                    )
                    record = True
            n_c = -1
            if record or k + 1 >= end_step:
                cps = pb.getContactPoints(hand_body, obj_body, physicsClientId=cid)
                n_c = len(cps)
                f_n.append(float(sum(c[9] for c in cps)))
                times.append(t_rel)
                phases.append(phase)
                slip_p.append(dp)
                slip_a.append(da)
                ncon.append(n_c)
            if k + 1 >= end_step:
                if failure == "pending":
                    failure = "drop" if n_c == 0 else "slip"
                break
        if failure == "pending":  # the trial ended inside the drop window
            failure = "drop" if ncon and ncon[-1] == 0 else "slip"
        sim_s = (min(end_step, n_total) - n_pre) * p.dt
        return ExecutionResult(
            success=failure is None,
            failure=failure,
            phase=phase_fail,
            fail_time=fail_time,
            message=message,
            times=np.asarray(times),
            phase_trace=np.asarray(phases),
            slip_position=np.asarray(slip_p),
            slip_angle=np.asarray(slip_a),
            n_contacts=np.asarray(ncon, int),
            normal_force=np.asarray(f_n),
            max_wrist_rotation=wrist_turn.max_angle,
            regrasps=n_regrasps,
            backoff=backoff,
            draw=draw,
            sim_seconds=sim_s,
            wall_seconds=time.perf_counter() - t_wall,
            frames=out_frames,
        )

    def holds(
        self, obj, grasp, *, support: str = "none", T_world_object=None, like=None
    ) -> ExecutionResult:
        """The hold check: close, release, lift and hold ``grasp`` with no pose error
        (:meth:`Perturbation.none`) and no task.

        A grasp whose result is not a success *does not hold under the motor model*: report
        it apart from task failures (its task trials measure the hand, not the task).
        ``like`` (a :class:`TaskDisturbance`): hold the object in the nominal pose that task's
        replay starts from (its first recorded orientation), since gravity's direction in the
        grasp decides; else ``T_world_object`` or the design pose, as :meth:`execute`.
        """
        if T_world_object is None and like is not None and like.environment is None:
            T_world_object = _nominal_pose(obj, like)
        return self.execute(obj, grasp, draw=Perturbation.none(), disturbance=None,
                            support=support, T_world_object=T_world_object)  # fmt: skip

    def reach_failure(self, obj, grasp, **kwargs) -> str | None:
        """The reach failure message of ``grasp`` (None = reachable), see :meth:`execute`."""
        r = self.execute(obj, grasp, dry_run=True, **kwargs)
        return None if r.success else r.message

    def _obj_pose(self, body) -> np.ndarray:
        pos, quat = self._base_state(body)
        return _T(pos, quat)

    def _frame(self, obj_body, camera) -> np.ndarray:
        pb = _pb()
        cam = dict(distance=0.45, yaw=45.0, pitch=-25.0)
        cam.update(camera or {})
        target = cam.get("target")
        if target is None:  # the object's first rendered position, so the motion shows
            if self._cam_target is None:
                self._cam_target = self._obj_pose(obj_body)[:3, 3] + [0.0, 0.0, 0.05]
            target = self._cam_target
        w, h = self.render
        view = pb.computeViewMatrixFromYawPitchRoll(
            list(map(float, target)), cam["distance"], cam["yaw"], cam["pitch"], 0.0, 2
        )
        proj = pb.computeProjectionMatrixFOV(50.0, w / h, 0.01, 5.0)
        img = pb.getCameraImage(w, h, view, proj, renderer=pb.ER_TINY_RENDERER,
                                physicsClientId=self.cid)  # fmt: skip
        rgba = np.reshape(np.asarray(img[2], dtype=np.uint8), (h, w, 4))
        return rgba[:, :, :3].copy()


def execute_grasp(hand, obj, grasp, *, params: ExecutionParams | None = None, **kwargs):
    """One :meth:`Executor.execute` in a fresh executor (closed afterwards)."""
    with Executor(hand, params) as ex:
        return ex.execute(obj, grasp, **kwargs)
