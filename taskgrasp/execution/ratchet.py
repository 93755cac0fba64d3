"""The ratchet of multi-turn tasks: the recorded motion cut into strokes within the wrist's
range, and the regrasp between strokes (fixture, open, turn back, re-close); see
:mod:`taskgrasp.execution.executor`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from ._pose import _mj, _pb, _pq
from .types import ExecutionParams, TaskDisturbance


# ---------------------------------------------------------------------------- ratchet
@dataclass(frozen=True)
class RotationStrokes:
    """A recorded motion's rotation about its turning axis, cut into wrist strokes.

    Attributes
    ----------
    axis : (3,) unit turning axis in the tool frame (the direction of the net rotation)
    phi : (N,) rad, the unwrapped turning angle about ``axis`` at each sample (``phi[0] = 0``)
    ends : tuple of int
        Sample indices at which a stroke ends and the hand regrasps (the last stroke ends with
        the motion and is not listed).
    angles : tuple of float
        The tool's turning angle (rad) over each stroke that ends in ``ends``: the wrist
        returns by it during the regrasp.
    """

    axis: np.ndarray
    phi: np.ndarray
    ends: tuple
    angles: tuple


def rotation_strokes(T_task_tool, wrist_range: float | None) -> RotationStrokes:
    """Cut a recorded tool motion into strokes of at most ``wrist_range`` rad of turning.

    The per-sample rotation vectors ``log(R_{i-1}^T R_i)`` (tool frame) give the turning axis
    (their normalised sum) and the turning angle ``phi`` (their running sum projected on it).
    A stroke ends at the last sample before ``|phi - phi_stroke_start|`` exceeds
    ``wrist_range``; ``None`` (or a motion that never turns that far) gives one stroke.

    Parameters
    ----------
    T_task_tool : (N, 4, 4) recorded tool poses
    wrist_range : float or None
        rad.
    """
    T = np.asarray(T_task_tool, float)
    R = T[:, :3, :3]
    inc = Rotation.from_matrix(np.einsum("nji,njk->nik", R[:-1], R[1:])).as_rotvec()
    net = inc.sum(axis=0) if len(inc) else np.zeros(3)
    if np.linalg.norm(net) < 1e-9:
        return RotationStrokes(np.array([0.0, 0.0, 1.0]), np.zeros(len(T)), (), ())
    axis = net / np.linalg.norm(net)
    phi = np.concatenate([[0.0], np.cumsum(inc @ axis)])
    ends, angles, start = [], [], 0
    if wrist_range is not None:
        for i in range(1, len(phi)):
            if abs(phi[i] - phi[start]) > wrist_range and i - 1 > start:
                ends.append(i - 1)  # the last sample within the range
                angles.append(float(phi[i - 1] - phi[start]))
                start = i - 1
    return RotationStrokes(axis, phi, tuple(ends), tuple(angles))


#: Stages of a regrasp, in order (the phase name is ``regrasp``).
_REGRASP_STAGES = ("open", "return", "close", "settle")


@dataclass(frozen=True)
class _TaskSchedule:
    """Per physics step of the task phase: the recorded sample, the stage, its progress."""

    sample: np.ndarray  # (n,) recorded sample index in use
    stage: tuple  # (n,) "move" or a regrasp stage
    u: np.ndarray  # (n,) progress in the stage, (j + 1) / n_stage
    regrasp: np.ndarray  # (n,) index of the regrasp in progress (or done), -1 before any
    first: np.ndarray  # (n,) bool, the first step of a regrasp stage
    strokes: RotationStrokes | None


def _task_schedule(disturbance: TaskDisturbance, p: ExecutionParams) -> _TaskSchedule:
    """The task phase's steps: the recorded motion at ``dt``, with a regrasp inserted at every
    stroke end (:func:`rotation_strokes` with ``wrist_range_deg``).

    With regrasps, each stroke replays its recorded span of time through a time warp
    (:func:`_stroke_times`) that starts and ends at rest (a robot stops to regrasp; resuming
    the recorded motion at full speed from rest would jerk the tool in the hand), with the
    recorded rate in between; the motion's path and the wrench at each point of it are kept.
    """
    t = disturbance.times
    strokes = None
    ends: tuple = ()
    if disturbance.T_task_tool is not None:
        rng = None if p.wrist_range_deg is None else np.deg2rad(p.wrist_range_deg)
        strokes = rotation_strokes(disturbance.T_task_tool, rng)
        ends = strokes.ends
    n_stage = dict(zip(_REGRASP_STAGES, (
        round(p.regrasp_open_time / p.dt), round(p.regrasp_return_time / p.dt),
        round(p.close_time / p.dt), round(p.settle_time / p.dt),
    ), strict=True))  # fmt: skip
    bounds = [0.0, *(float(t[e]) for e in ends), disturbance.duration]
    rows = []  # (sample, stage, u, regrasp, first)
    for r, (t_a, t_b) in enumerate(zip(bounds[:-1], bounds[1:], strict=True)):
        if ends:
            tau = _stroke_times(t_a, t_b, p.stroke_ramp_time, p.dt)
        else:
            tau = (np.arange(max(1, round(t_b / p.dt))) + 1) * p.dt
        idx = np.minimum(np.searchsorted(t, tau - 1e-12), len(t) - 1)
        rows += [(int(i), "move", 1.0, r - 1, False) for i in idx]
        if r < len(ends):
            for name in _REGRASP_STAGES:
                n_s = max(1, n_stage[name])
                rows += [(int(ends[r]), name, (k + 1) / n_s, r, k == 0) for k in range(n_s)]
    sample, stage, u, regrasp, first = zip(*rows, strict=True)
    return _TaskSchedule(np.asarray(sample, int), stage, np.asarray(u),
                         np.asarray(regrasp, int), np.asarray(first, bool),
                         strokes)  # fmt: skip


def _stroke_times(t_a, t_b, ramp, dt) -> np.ndarray:
    """Recorded times (s) at the physics steps of a stroke replaying ``[t_a, t_b]``: the
    replay rate rises from 0 to 1 over ``ramp`` s (min-jerk), stays at 1 and falls back to 0
    over the last ``ramp`` s; the stroke lasts ``t_b - t_a + ramp`` s (a ramp covers half
    its time). Shorter strokes use ``ramp = (t_b - t_a) / 2``."""
    span = t_b - t_a
    ramp = min(ramp, span / 2.0)
    n = max(1, round((span + ramp) / dt))
    sigma = (np.arange(n) + 0.5) * dt
    rate = np.minimum(_mj(sigma / max(ramp, 1e-12)), _mj((n * dt - sigma) / max(ramp, 1e-12)))
    tau = np.cumsum(rate)
    return t_a + span * tau / tau[-1]


class _WristTurn:
    """The wrist's accumulated (unwrapped) rotation from its first pose: the norm of the sum
    of its per-step rotation vectors (world frame), so turns beyond 180 deg count.

    :meth:`update` keeps each step's rotation ``R_k R_{k-1}^T``; their rotation vectors are
    taken in one vectorised scipy call when :attr:`total` or :attr:`max_angle` is read (the
    same values as one call per step, summed in the same order by ``cumsum``).
    """

    def __init__(self):
        self.R_prev = None
        self._steps: list = []  # (3, 3) per-step rotations, world frame

    def update(self, R) -> None:
        if self.R_prev is not None:
            self._steps.append(R @ self._R_prev_T)  # pybullet's R: valid rotations
        self.R_prev = np.array(R, float)
        self._R_prev_T = self.R_prev.T

    def _totals(self) -> np.ndarray:
        """(n_steps, 3) the running sums of the per-step rotation vectors."""
        if not self._steps:
            return np.zeros((0, 3))
        inc = Rotation.from_matrix(np.array(self._steps), assume_valid=True).as_rotvec()
        return np.cumsum(inc, axis=0)

    @property
    def total(self) -> np.ndarray:
        """(3,) the summed rotation vector (rad, world frame)."""
        t = self._totals()
        return t[-1] if len(t) else np.zeros(3)

    @property
    def max_angle(self) -> float:
        """The largest norm of the summed rotation vector over the steps (rad)."""
        out = 0.0
        for t in self._totals():
            out = max(out, float(np.linalg.norm(t)))
        return out


def _rotate_about(T, centre, axis, angle) -> np.ndarray:
    """``T`` (4, 4, world) turned by ``angle`` rad about the world line (centre, axis)."""
    R = Rotation.from_rotvec(np.asarray(axis, float) * angle).as_matrix()
    out = T.copy()
    out[:3, :3] = R @ T[:3, :3]
    out[:3, 3] = centre + R @ (T[:3, 3] - centre)
    return out


class _Regrasp:
    """One ratchet regrasp: the environment holds the tool (a fixture at its current pose, as
    the socket holds the bulb), the hand opens to its pre-grasp, the wrist turns back by the
    stroke's angle about the tool's turning axis, the hand re-closes (the same grasp relative
    to the tool, turned back about its axis: valid for tools symmetric about that axis) and
    the fixture releases while the tool settles into the grasp."""

    def __init__(self, ex, obj_body, drive, q_open, q_squeeze):
        self.ex, self.obj, self.drive = ex, obj_body, drive
        self.q_open, self.q_squeeze = q_open, q_squeeze
        self.fixture = None
        self.T0 = None
        self.centre = self.axis_w = None
        self._T_back = None  # the turned-back wrist pose of this regrasp (close, settle)

    def step(self, stage, u, first, T_cmd, angle, axis_tool):
        """(wrist command (4, 4), drive fraction) of one step of ``stage`` (progress ``u``,
        ``first`` step), turning back by ``angle`` rad about ``axis_tool`` (tool frame)."""
        pb, cid, p = _pb(), self.ex.cid, self.ex.params
        if stage == "open":
            if first:
                T_o = self.ex._obj_pose(self.obj)
                pos, quat = _pq(T_o)
                self.fixture = pb.createConstraint(
                    self.obj, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], pos,
                    childFrameOrientation=quat, physicsClientId=cid,
                )  # fmt: skip
                pb.changeConstraint(self.fixture, pos, quat, maxForce=1e4, physicsClientId=cid)
                self.drive.open(self.q_open, p.regrasp_open_time)
                self.T0 = T_cmd.copy()
                self.centre, self.axis_w = T_o[:3, 3], T_o[:3, :3] @ axis_tool
                self._T_back = None
            return self.T0, _mj(u)
        if stage == "return":
            return _rotate_about(self.T0, self.centre, self.axis_w, -angle * _mj(u)), 1.0
        if self._T_back is None:  # the same pose on every close and settle step
            self._T_back = _rotate_about(self.T0, self.centre, self.axis_w, -angle)
        T_back = self._T_back
        if stage == "close":
            if first:
                q_now = self.ex._joint_positions(self.drive.body)
                self.drive.ramp(q_now, self.q_squeeze, p.close_time)
            return T_back, _mj(u)
        if first and self.fixture is not None:  # settle: the environment lets go
            pb.removeConstraint(self.fixture, physicsClientId=cid)
            self.fixture = None
        return T_back, 1.0
