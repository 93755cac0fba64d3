"""Inputs and outputs of :mod:`taskgrasp.execution.executor`: parameters, uncertainty, recorded
tasks, results (see that module for the physics and the conventions)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from taskgrasp.models.objects import get_object
from taskgrasp.tasks.spec import load_task
from taskgrasp.tasks.tms import tms_poses, trial_rows
from taskgrasp.tasks.trajectories import tool_points
from taskgrasp.tasks.twc import twc_arrays

__all__ = [
    "EXECUTION_FAILURES",
    "ExecutionInputError",
    "ExecutionParams",
    "ExecutionResult",
    "Perturbation",
    "PerturbationDraw",
    "TaskDisturbance",
    "performed_task",
    "task_disturbance",
]

#: Failure labels of an execution.
EXECUTION_FAILURES = ("unreachable", "collision", "slip", "drop")

GRAVITY = np.array([0.0, 0.0, -9.81])


class ExecutionInputError(ValueError):
    """A grasp, disturbance or parameter given to the executor is malformed."""


# ---------------------------------------------------------------------------- parameters
@dataclass(frozen=True)
class ExecutionParams:
    """Parameters of one execution (SI units).

    Attributes
    ----------
    dt : float
        Physics step, s.
    solver_iterations : int
        Bullet constraint-solver iterations per step.
    friction : float
        Hand-object Coulomb coefficient (pybullet multiplies the bodies' coefficients; the
        object gets 1.0, the hand links this value). Below the planner's 0.9 on purpose: the
        planner's friction is optimistic for plastic/metal objects on Barrett pads.
    spinning_friction : float
        Bullet torsional friction coefficient of the hand links (m); 0 = hard point contacts.
    table_friction : float
        Object-table coefficient (object 1.0 x this).
    close_time, settle_time, lift_time, hold_time : float
        Phase durations, s.
    squeeze : float
        Extra closing beyond the planned ``q`` (rad or m), so the motors press at their limits.
    squeeze_prismatic : float
        Same for prismatic joints, m.
    lift_height : float
        m.
    pos_tol, angle_tol_deg : float
        Slip tolerances: object position (m) and rotation (deg) relative to the grasp reference.
    drop_window : float
        s simulated after a tolerance is exceeded to tell a drop (no hand contact) from a slip.
    settle_tol : float
        While the object settles into the grasp after the release, only a displacement larger
        than this (m) fails (the object falling out); the slip reference is the pose after it.
    backoff : float
        Longest guarded back-off of the wrist from an overlapping pre-grasp, m.
    preshapes : tuple of float
        Fractions ``s`` of the pre-shapes ``q_start + s (q - q_start)`` tried when neither the
        planned pre-grasp nor the open hand clears the object and the table.
    reach_tol : float
        Overlap (m) of the pre-grasp with the object or table tolerated as touching.
    block_tol, block_time : float
        Wrist tracking error (m) that counts as the arm being blocked (``collision``) when it
        lasts ``block_time`` s (a step in the reference, e.g. when the task starts from a
        tool that settled in the hand, is caught up, not a block).
    collision_force : float
        Hand-environment normal force (N) that counts as a collision during the task.
    wrist_max_force : float
        Force limit of the wrist constraint, N.
    tip_force : float or None
        Force budget: the largest force each fingertip's motors can exert, N (joint torque
        limits = this force times the joint's lever to its fingertip). ``None`` = the hand's
        own limit (Barrett ``f_max`` = 20 N). Setting it to ``k / n_fingers`` makes the
        fingers' total force match the scale ``k`` at which task coverage ``Q(G, k)`` is
        computed.
    breakaway_fraction, breakaway_time : float
        Barrett TorqueSwitch: a finger's clutch breaks away when its flexion motor has pressed
        at ``breakaway_fraction`` of its torque limit for ``breakaway_time`` s (the proximal
        link stopped by a contact or its joint limit, or the finger stalled); then the
        proximal joint holds and the distal joint keeps closing (executor docstring).
    gear_max_torque : float
        Largest torque (N m) the Barrett transmission's gear constraints (distal = proximal /
        3 while coupled; the two spreads equal) may transmit: a rigid gear train.
    wrist_range_deg : float or None
        Range of the wrist's turning (deg): a recorded motion that turns the tool further is
        performed as a ratchet (strokes of at most this turning, each followed by a regrasp:
        the environment holds the tool, the hand opens, the wrist turns back, the hand
        re-closes; see the executor). 180 deg: a stroke any of the project's arms can make
        from anywhere in its last joint's range (PUMA 560 J6 +-266 deg, FANUC J6 +-360 deg,
        MODELS.md) and a hand-sized twist. ``None``: unlimited (the hand turns with the tool).
    regrasp_open_time, regrasp_return_time : float
        Durations (s) of a regrasp's opening and of the wrist's return; it then re-closes in
        ``close_time`` and settles for ``settle_time``.
    stroke_ramp_time : float
        A ratchet stroke starts and ends at rest: its replay rate ramps up over this time (s)
        to the recorded rate and down again at its end (adds this time per stroke).
    task_wrist_force : float
        Its limit while performing a task in an environment, N (the demonstrator's hand-force
        limit of :class:`~taskgrasp.sim.demonstration.ControllerGains`): a compliant arm.
    record_hz : float
        Rate of the slip trace, Hz.
    task_clearance : float
        Height (m) above the task's first pose at which the grasp closes before the task.
    """

    dt: float = 1.0 / 240.0
    solver_iterations: int = 150
    friction: float = 0.6
    spinning_friction: float = 0.0
    table_friction: float = 0.5
    close_time: float = 1.0
    settle_time: float = 0.3
    squeeze: float = 0.2
    squeeze_prismatic: float = 0.01
    lift_height: float = 0.10
    lift_time: float = 0.8
    hold_time: float = 1.5
    pos_tol: float = 0.02
    angle_tol_deg: float = 15.0
    drop_window: float = 0.25
    settle_tol: float = 0.05
    backoff: float = 0.02
    preshapes: tuple = (0.3, 0.6, 0.85)
    reach_tol: float = 0.002
    block_tol: float = 0.02
    block_time: float = 0.1
    collision_force: float = 5.0
    wrist_max_force: float = 500.0
    tip_force: float | None = None
    breakaway_fraction: float = 0.9
    breakaway_time: float = 0.02
    gear_max_torque: float = 50.0
    wrist_range_deg: float | None = 180.0
    regrasp_open_time: float = 0.5
    regrasp_return_time: float = 1.0
    stroke_ramp_time: float = 0.2
    task_wrist_force: float = 40.0
    record_hz: float = 50.0
    task_clearance: float = 0.0

    def __post_init__(self):
        for name in ("dt", "close_time", "record_hz", "pos_tol", "angle_tol_deg", "friction"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ExecutionInputError(
                    f"ExecutionParams.{name} must be a positive finite number; found {v!r}."
                )
        for name in ("settle_time", "lift_time", "hold_time", "lift_height", "squeeze",
                     "drop_window", "backoff", "spinning_friction"):  # fmt: skip
            v = getattr(self, name)
            if not (np.isfinite(v) and v >= 0):
                raise ExecutionInputError(
                    f"ExecutionParams.{name} must be a finite number >= 0; found {v!r}."
                )
        w = self.wrist_range_deg
        if w is not None and not (np.isfinite(w) and w > 0):
            raise ExecutionInputError(
                f"ExecutionParams.wrist_range_deg must be a positive angle in deg or None "
                f"(unlimited); found {w!r}."
            )


@dataclass(frozen=True)
class PerturbationDraw:
    """One trial's error: the object pose error and the friction / mass scales.

    ``T_error`` (4, 4): the actual object pose is ``T_world_object_nominal`` with its COM moved
    by ``T_error[:3, 3]`` (world, m) and rotated by ``T_error[:3, :3]`` about the COM.
    """

    T_error: np.ndarray
    friction_scale: float = 1.0
    mass_scale: float = 1.0

    @property
    def position_error(self) -> float:
        """|translation| of the error, m."""
        return float(np.linalg.norm(self.T_error[:3, 3]))

    @property
    def angle_error_deg(self) -> float:
        """Rotation angle of the error, deg."""
        return float(np.rad2deg(Rotation.from_matrix(self.T_error[:3, :3]).magnitude()))


@dataclass(frozen=True)
class Perturbation:
    """Seeded uncertainty of a trial (dissertation 6.4.3: position error about 1 cm on average).

    Attributes
    ----------
    position : float
        Mean position error, m: a uniform direction with magnitude uniform in
        ``[0, 2 position]``.
    angle_deg : float
        Mean rotation error, deg: a uniform axis with angle uniform in ``[0, 2 angle_deg]``.
    friction_scale, mass_scale : (low, high)
        Uniform ranges of the scales of the hand-object friction and of the object mass.
    """

    position: float = 0.01
    angle_deg: float = 3.0
    friction_scale: tuple = (1.0, 1.0)
    mass_scale: tuple = (1.0, 1.0)

    def __post_init__(self):
        if self.position < 0 or self.angle_deg < 0:
            raise ExecutionInputError(
                f"Perturbation: position and angle_deg must be >= 0; found {self.position!r}, "
                f"{self.angle_deg!r}."
            )
        for name in ("friction_scale", "mass_scale"):
            lo, hi = getattr(self, name)
            if not 0 < lo <= hi:
                raise ExecutionInputError(
                    f"Perturbation.{name} must be a range (low, high) with 0 < low <= high; "
                    f"found {getattr(self, name)!r}."
                )

    def sample(self, rng: np.random.Generator) -> PerturbationDraw:
        """Draw one trial's error from ``rng`` (always 8 draws, so trials stay aligned)."""
        d = rng.normal(size=3)
        d /= max(np.linalg.norm(d), 1e-12)
        r = self.position * rng.uniform(0.0, 2.0)
        a = rng.normal(size=3)
        a /= max(np.linalg.norm(a), 1e-12)
        ang = np.deg2rad(self.angle_deg) * rng.uniform(0.0, 2.0)
        fs = rng.uniform(*self.friction_scale)
        ms = rng.uniform(*self.mass_scale)
        T = np.eye(4)
        T[:3, :3] = Rotation.from_rotvec(a * ang).as_matrix()
        T[:3, 3] = d * r
        return PerturbationDraw(T, float(fs), float(ms))

    @staticmethod
    def none() -> PerturbationDraw:
        """No error."""
        return PerturbationDraw(np.eye(4))


@dataclass(frozen=True)
class TaskDisturbance:
    """A recorded task: the motion the wrist follows and the wrench replayed on the object.

    Attributes
    ----------
    name : str
    times : (N,) s, sample times (the wrench of sample ``i`` acts from ``times[i-1]`` to
        ``times[i]``)
    wrench : (N, 6) wrench applied **to the object**, tool frame, torque about the COM (N, N m);
        gravity excluded (module docstring)
    T_task_tool : (N, 4, 4) or None
        Recorded tool poses (TMS) the wrist follows (relative to the first one); ``None``: the
        wrist holds still.
    source : str
        ``simulated`` for the project's demonstrations.
    environment : str or None
        With an environment (a key of :data:`taskgrasp.sim.environments.ENVIRONMENTS`) the task
        is *performed*, not replayed: the environment is built with its task frame at the
        world origin, the grasp closes on the tool at its first recorded pose (no lift), the
        wrist follows the TMS in the task frame with the force limit ``task_wrist_force`` and
        the tool meets the environment's bodies (and its virtual force law: the socket
        thread); ``wrench`` is then still applied (give zeros).
    env_params : dict
        Keyword arguments of the environment builder.
    """

    name: str
    times: np.ndarray
    wrench: np.ndarray
    T_task_tool: np.ndarray | None = None
    source: str = "simulated"
    environment: str | None = None
    env_params: dict = field(default_factory=dict)

    def __post_init__(self):
        t, w = np.asarray(self.times, float), np.asarray(self.wrench, float)
        if t.ndim != 1 or w.shape != (len(t), 6) or len(t) < 1:
            raise ExecutionInputError(
                f"TaskDisturbance {self.name!r}: expected times (N,) and wrench (N, 6); found "
                f"{t.shape} and {w.shape}."
            )
        if not (np.isfinite(t).all() and np.isfinite(w).all()) or np.any(np.diff(t) <= 0):
            raise ExecutionInputError(
                f"TaskDisturbance {self.name!r}: times must be finite and increasing and the "
                "wrench finite."
            )
        if self.environment is not None and self.T_task_tool is None:
            raise ExecutionInputError(
                f"TaskDisturbance {self.name!r}: an environment needs the task motion "
                "T_task_tool (the wrist follows it in the task frame)."
            )
        if self.T_task_tool is not None and np.shape(self.T_task_tool) != (len(t), 4, 4):
            raise ExecutionInputError(
                f"TaskDisturbance {self.name!r}: T_task_tool must have shape ({len(t)}, 4, 4); "
                f"found {np.shape(self.T_task_tool)}."
            )

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    @classmethod
    def zero(cls, duration: float, hz: float = 100.0) -> TaskDisturbance:
        """A zero wrench for ``duration`` s with the wrist held still."""
        n = max(1, round(duration * hz))
        return cls("zero", (np.arange(n) + 1) / hz, np.zeros((n, 6)), None, "synthetic")


def task_disturbance(
    twc, tms, task: str, demonstrator: str, trial: int, *, follow_motion: bool = True
) -> TaskDisturbance:
    """The :class:`TaskDisturbance` of one recorded trial of the ``twc`` / ``tms`` datasets.

    With ``follow_motion`` the wrist follows the TMS poses and the **contact** wrench is
    replayed; without, the wrist holds still and the contact wrench plus the inertial part of
    the non-contact wrench is replayed (gravity is never replayed: it is simulated).
    """

    def rows(t):
        return trial_rows(t, task, demonstrator, trial)

    w_rows, m_rows = rows(twc), rows(tms)
    if w_rows.num_rows != m_rows.num_rows:
        raise ValueError(
            f"{task}/{demonstrator}/{trial}: twc has {w_rows.num_rows} rows and tms "
            f"{m_rows.num_rows}; expected the same trial (build both with the same seed)."
        )
    times = w_rows["time_s"].to_numpy()
    wc = twc_arrays(w_rows, column="contact_wrench")
    T = tms_poses(m_rows)
    if follow_motion:
        return TaskDisturbance(f"{task}/{demonstrator}/{trial}", times, wc, T, "simulated")
    tool = get_object(w_rows["tool"][0].as_py())
    wn = twc_arrays(w_rows, column="noncontact_wrench")
    g_tool = np.einsum("nji,j->ni", T[:, :3, :3], tool.mass * GRAVITY)  # R^T m g
    w = wc + wn - np.concatenate([g_tool, np.zeros_like(g_tool)], axis=1)
    return TaskDisturbance(f"{task}/{demonstrator}/{trial}", times, w, None, "simulated")


def performed_task(tms, task: str, demonstrator: str, trial: int) -> TaskDisturbance:
    """One recorded trial *performed* in its environment (``conf/task/<task>.yaml``): the
    wrist follows the TMS poses in the task frame, no wrench is replayed (zeros)."""

    spec = load_task(task)
    rows = trial_rows(tms, task, demonstrator, trial)
    env_params = dict(spec.env_params)
    if spec.environment == "socket":  # as taskgrasp.tasks.demos.run_trial sets the thread
        end = spec.params.get("end", "x-")
        tip = tool_points(get_object(spec.tool))["tip_x-" if end == "x-" else "tip_x+"]
        env_params.setdefault("base_offset", float(abs(tip[0])))
        env_params.setdefault("axis_sign", 1.0 if end == "x-" else -1.0)
        env_params.setdefault("pitch", float(spec.params.get("pitch", 0.0036)))
        env_params.setdefault("depth", float(spec.params.get("depth", 0.020)))
    times = rows["time_s"].to_numpy()
    return TaskDisturbance(f"{task}/{demonstrator}/{trial}", times, np.zeros((len(times), 6)),
                           tms_poses(rows), "simulated", spec.environment,
                           env_params)  # fmt: skip


# ---------------------------------------------------------------------------- result
@dataclass
class ExecutionResult:
    """The outcome of one execution.

    Attributes
    ----------
    success : bool
    failure : str or None
        A label of :data:`EXECUTION_FAILURES`.
    phase : str or None
        Phase in which it failed (``reach``, ``close``, ``lift``, ``task``).
    fail_time : float
        Time of the failure (s from the release), NaN on success.
    message : str
    times : (n,) s from the release;  phase_trace : (n,) phase names
    slip_position : (n,) m;  slip_angle : (n,) rad;  n_contacts : (n,) hand-object contacts
    normal_force : (n,) N, sum of the hand-object contact normal forces (the squeeze)
    max_wrist_rotation : float
        Largest accumulated (unwrapped) rotation of the wrist from its pose at the task
        start, rad (0 without a task).
    regrasps : int
        Ratchet regrasps performed (``ExecutionParams.wrist_range_deg``).
    final_position, final_angle : float
        Slip at the end of the trace (m, rad).
    max_position, max_angle : float
        Largest slip (m, rad).
    backoff : float
        Guarded back-off used at the reach, m.
    draw : PerturbationDraw
    sim_seconds, wall_seconds : float
    frames : list of (t, phase, (h, w, 3) uint8) renders (if requested)
    """

    success: bool
    failure: str | None
    phase: str | None
    fail_time: float
    message: str
    times: np.ndarray
    phase_trace: np.ndarray
    slip_position: np.ndarray
    slip_angle: np.ndarray
    n_contacts: np.ndarray
    backoff: float
    draw: PerturbationDraw
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    normal_force: np.ndarray = field(default_factory=lambda: np.zeros(0))
    max_wrist_rotation: float = 0.0
    regrasps: int = 0
    frames: list = field(default_factory=list, repr=False)

    @property
    def final_position(self) -> float:
        return float(self.slip_position[-1]) if len(self.slip_position) else float("nan")

    @property
    def final_angle(self) -> float:
        return float(self.slip_angle[-1]) if len(self.slip_angle) else float("nan")

    @property
    def max_position(self) -> float:
        return float(self.slip_position.max()) if len(self.slip_position) else float("nan")

    @property
    def max_angle(self) -> float:
        return float(self.slip_angle.max()) if len(self.slip_angle) else float("nan")

    @property
    def squeeze(self) -> float:
        """Median total normal force (N) over the lift and hold records (NaN without them):
        the grasp's squeeze before any task."""
        held = self.normal_force[self.phase_trace == "lift"] if len(self.normal_force) else []
        return float(np.median(held)) if len(held) else float("nan")

    def summary(self) -> dict:
        """Scalar columns for a table row."""
        return {
            "success": self.success,
            "failure": self.failure or "",
            "phase": self.phase or "",
            "fail_time_s": self.fail_time,
            "final_slip_mm": 1e3 * self.final_position,
            "final_slip_deg": np.rad2deg(self.final_angle),
            "max_slip_mm": 1e3 * self.max_position,
            "max_slip_deg": np.rad2deg(self.max_angle),
            "position_error_mm": 1e3 * self.draw.position_error,
            "angle_error_deg": self.draw.angle_error_deg,
            "friction_scale": self.draw.friction_scale,
            "mass_scale": self.draw.mass_scale,
            "backoff_mm": 1e3 * self.backoff,
            "max_wrist_rotation_deg": np.rad2deg(self.max_wrist_rotation),
            "regrasps": self.regrasps,
            "squeeze_N": self.squeeze,
            "sim_s": self.sim_seconds,
            "wall_s": self.wall_seconds,
        }
