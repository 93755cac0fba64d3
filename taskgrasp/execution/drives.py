"""Joint drives of the executed hand: torque limits from a fingertip force budget, the
closing directions, and the Barrett BH8-280 motor model (coupled flexion, TorqueSwitch
breakaway, clutch hold); see :mod:`taskgrasp.execution.executor` for the conventions."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from taskgrasp.sim.autograsp import hand_chains

from ._pose import _pb, clamp
from .types import GRAVITY, ExecutionInputError


# ---------------------------------------------------------------------------- hand limits
def joint_torque_limits(hand, tip_force: float | None = None) -> np.ndarray:
    """(n_joints,) motor torque (N m) or force (N) limits of ``hand`` (module docstring).

    ``tip_force`` (N) is the largest force each fingertip may exert (a force budget); default
    the hand's ``f_max`` (Barrett 20 N). Hands without ``f_max`` use their URDF efforts, scaled
    by ``tip_force / 20 N`` when a budget is given.
    """
    f_hand = hand.extra.get("f_max") if hand.extra else None
    eff = np.array([j.effort for j in hand.movable_joints], float)
    if tip_force is not None and not (np.isfinite(tip_force) and tip_force > 0):
        raise ExecutionInputError(f"tip_force must be a positive force in N; found {tip_force!r}.")
    if f_hand is None:
        return eff if tip_force is None else eff * (float(tip_force) / 20.0)
    f_max = float(f_hand if tip_force is None else tip_force)
    q0 = hand.zero()
    poses = hand.fk(q0)
    out = eff.copy()
    by_child = {j.child: j for j in hand.joints}
    for tip in hand.fingertip_frames:
        p_tip = hand.frame_pose(q0, tip)[:3, 3]
        cur = hand.frame_map[tip].link
        while cur != hand.base_link:  # every revolute joint above the tip
            j = by_child[cur]
            if j.kind == "revolute":
                T_j = poses[j.child]  # a link frame is its parent joint's frame
                axis = T_j[:3, :3] @ np.asarray(j.axis, float)
                r = p_tip - T_j[:3, 3]
                lever = float(np.linalg.norm(r - (r @ axis) * axis))
                out[hand.joint_index(j.name)] = float(f_max) * lever
            cur = j.parent
    return out


def closing_directions(hand) -> np.ndarray:
    """(n_joints,) +1 / -1 where a joint closes in the hand's closing rule
    (:data:`~taskgrasp.sim.autograsp.CLOSERS`: the direction of its path from ``s = 0`` to
    ``s = 1`` from the open hand), 0 for joints that do not close (spread, wrist)."""

    q0 = hand.upper.copy() if hand.name == "parallel_jaw" else hand.zero()
    out = np.zeros(hand.n_joints)
    for ch in hand_chains(hand):
        d = np.asarray(ch.path(1.0, q0), float) - np.asarray(ch.path(0.0, q0), float)
        out[list(ch.joints)] = np.sign(np.where(np.abs(d) > 1e-9, d, 0.0))
    return out


# ---------------------------------------------------------------------------- Barrett motors
def is_barrett(hand) -> bool:
    """True for a hand with the Barrett BH8-280 transmission (4 motors, clutch coupling)."""
    extra = hand.extra or {}
    return tuple(hand.motor_names) == ("spread", "f1", "f2", "f3") and "coupling" in extra


@dataclass(frozen=True)
class BarrettMotorLimits:
    """Torque limits of the Barrett BH8-280 motors, referred to the joints (N m).

    Attributes
    ----------
    finger : float
        Flexion motor limit referred to the proximal joint (the motor's torque times its
        125:1 reduction): the generalized force on the coupled coordinate ``m = theta_p``
        while the clutch is engaged, shared as ``tau_p + tau_d / 3 = finger`` (virtual work of
        the 125:375 transmission).
    distal : float
        The distal joint's limit after breakaway, ``finger x 375 / 125``: the whole motor
        drives the distal link alone.
    clutch_hold : float
        Holding torque of the proximal joint after breakaway (the non-back-drivable worm gear
        and clutch); beyond it the proximal link back-drives. Also the proximal limit while
        the hand opens.
    spread : float
        Spread motor limit on the coupled spread coordinate (both spreading fingers).
    """

    finger: float
    distal: float
    clutch_hold: float
    spread: float


def barrett_motor_limits(hand, tip_force: float | None = None) -> BarrettMotorLimits:
    """The Barrett motor limits of a fingertip force budget ``tip_force`` (N, default 20 N).

    With ``r_d`` the distal joint's lever to its tip frame and ``r_p`` the proximal joint's
    (at the zero posture, :func:`joint_torque_limits`): ``distal = tip_force x r_d`` (after
    breakaway a stalled distal link presses ``tip_force`` at its tip),
    ``finger = distal x 125 / 375`` (the same motor torque through the 375:1 distal
    reduction). While the clutch is engaged the motor stalls when ``tau_p + tau_d / 3 =
    finger``; a tip force ``F`` loads both joints (``tau_p = F r_p``, ``tau_d = F r_d``), so
    a coupled finger stalls at a small tip force (``F (r_p + r_d / 3) = finger``: 2.5 N of a
    20 N budget) or at a proximal-link force ``finger / lever`` (about 10 N at 35 mm), breaks
    away, and from then on its distal link presses ``tip_force`` at the tip while the
    proximal joint holds the reaction. ``clutch_hold =
    n_fingers x tip_force x r_p`` (the worm gear is not back-drivable by anything the hand
    itself can squeeze: the reaction of all fingertips at the proximal joint's longest lever;
    one finger's own push would be too little, a thumb opposes two fingers), ``spread`` = the
    sum of the two spread joints' ``tip_force x lever``.
    """
    tau = joint_torque_limits(hand, tip_force)
    c = float(hand.extra["coupling"])
    distal = float(tau[hand.joint_index("f1_distal")])
    spread = float(tau[hand.joint_index("f1_spread")] + tau[hand.joint_index("f2_spread")])
    return BarrettMotorLimits(
        finger=distal * c,
        distal=distal,
        clutch_hold=len(hand.fingertip_frames) * float(tau[hand.joint_index("f1_proximal")]),
        spread=spread,
    )


# ---------------------------------------------------------------------------- hand drives
class _JointDrive:
    """Independent position motors, one per joint, at their torque limits (non-Barrett hands).

    ``ramp(q_from, q_to, duration)`` starts a move; ``step(s)`` commands the fraction ``s``
    (0..1, min-jerk) of it and is called once per physics step.

    A step's position commands (:meth:`_position`) are collected and sent in one
    ``setJointMotorControlArray`` (:meth:`_send`): the same targets, forces and gains per
    joint as one ``setJointMotorControl2`` each. That call has no ``maxVelocity``, and
    pybullet keeps a motor's velocity clamp until it is set again, so a joint is sent alone
    through ``setJointMotorControl2`` (with its ``maxVelocity``) whenever its clamp
    ``vel_max`` is not the one last sent to it, as after a ramp.
    """

    #: pybullet position gain (fraction of the position error corrected per step)
    position_gain = 0.3

    def __init__(self, ex, body):
        self.ex, self.body = ex, body
        self.hand = ex.hand
        self.pb, self.cid = _pb(), ex.cid
        self.q_from = self.q_to = None
        self.vel_max = np.array([float(j.velocity) for j in self.hand.movable_joints])
        self._links = [int(i) for i in ex._qi]  # pybullet joint index of each joint
        self._tau = [float(t) for t in ex.tau_max]
        self._clamp_sent: dict = {}  # joint -> maxVelocity last sent to its motor
        self._cmd: dict = {}  # joint -> (target, force) of this step

    def ramp(self, q_from, q_to, duration) -> None:
        self.q_from, self.q_to = np.asarray(q_from, float), np.asarray(q_to, float)
        # the commands q_from + s (q_to - q_from) in Python floats: numpy's elementwise
        # products and sums are the same IEEE operations
        self._qf, self._dq = self.q_from.tolist(), (self.q_to - self.q_from).tolist()
        # fast enough to follow the ramp (min-jerk peak rate = 1.875 x mean)
        span = np.abs(self.q_to - self.q_from)
        self.vel_max = np.maximum([float(j.velocity) for j in self.hand.movable_joints],
                                  2.5 * span / max(duration, 1e-9))  # fmt: skip
        self.opening = False

    def open(self, q_open, duration) -> None:
        """Ramp from the current posture to ``q_open`` (independent joints)."""
        self.ramp(self.ex._joint_positions(self.body), q_open, duration)
        self.opening = True

    def step(self, s) -> None:
        qf, dq = self._qf, self._dq
        for i in range(self.hand.n_joints):
            self._position(i, qf[i] + s * dq[i], self._tau[i])
        self._send()

    def _position(self, i, target, force) -> None:
        """Queue a position command of joint ``i`` for this step (sent by :meth:`_send`; a
        later command of the same joint replaces it, as a later pybullet call would)."""
        self._cmd[i] = (float(target), float(force))

    def _send(self) -> None:
        """Send this step's position commands (class docstring)."""
        pb, cid, batch = self.pb, self.cid, []
        vel = self.vel_max.tolist()
        for i, (target, force) in self._cmd.items():
            v = vel[i]
            if self._clamp_sent.get(i) == v:
                batch.append((i, target, force))
                continue
            pb.setJointMotorControl2(
                self.body, self._links[i], pb.POSITION_CONTROL, targetPosition=target,
                force=force, positionGain=self.position_gain, velocityGain=1.0,
                maxVelocity=v, physicsClientId=cid,
            )  # fmt: skip
            self._clamp_sent[i] = v
        self._cmd = {}
        if batch:
            n = len(batch)
            pb.setJointMotorControlArray(
                self.body, [self._links[i] for i, _, _ in batch], pb.POSITION_CONTROL,
                targetPositions=[t for _, t, _ in batch], targetVelocities=[0.0] * n,
                forces=[f for _, _, f in batch], positionGains=[self.position_gain] * n,
                velocityGains=[1.0] * n, physicsClientId=cid,
            )  # fmt: skip

    def _free(self, i) -> None:
        """No motor on joint ``i`` (it is driven through a gear constraint)."""
        pb = self.pb
        pb.setJointMotorControl2(self.body, self._links[i], pb.VELOCITY_CONTROL,
                                 targetVelocity=0.0, force=0.0,
                                 physicsClientId=self.cid)  # fmt: skip
        self._clamp_sent.pop(i, None)  # its next position command sets the clamp again


@dataclass
class _Finger:
    """The clutch state of one Barrett finger during a close."""

    proximal: int  # joint indices into q
    distal: int
    offset: float = 0.0  # theta_d - theta_p / 3 at the start of the close (rad)
    m_from: float = 0.0  # motor (proximal-equivalent) ramp, rad
    m_to: float = 0.0
    gear: int | None = None  # pybullet JOINT_GEAR constraint while the clutch is engaged
    hold: float | None = None  # proximal angle held after breakaway
    strain: int = 0  # consecutive steps at the breakaway torque


#: A finger whose proximal joint turns slower than this (rad/s) while its motor presses at the
#: breakaway torque is stopped (an impact that saturates the motor for a step is not a stop).
_STALL_SPEED = 0.05
#: After breakaway the proximal link may follow a receding contact this far (rad) under its
#: preload, and is back-driven this far (rad) before the worm gear's holding torque acts.
_PRELOAD_TRAVEL = 0.05
_BACKDRIVE_TOL = 0.01


class _BarrettDrive(_JointDrive):
    """The Barrett BH8-280 transmission: 4 motors, the 125:375 coupling, TorqueSwitch clutch.

    While a finger's clutch is engaged, a pybullet ``JOINT_GEAR`` constraint keeps
    ``theta_d = theta_p / 3 + offset`` (the offset of the posture the close starts from) and
    one position motor on the proximal joint, limited to :attr:`BarrettMotorLimits.finger`,
    drives the coupled pair (the distal joint has no motor of its own). Breakaway: when that
    motor has pressed at ``breakaway_fraction`` of its limit for ``breakaway_time`` with the
    proximal joint still (:data:`_STALL_SPEED`: the proximal link stopped by a contact or
    its joint limit, or the whole finger stalled), the gear is removed, the proximal joint
    holds (:meth:`_hold_proximal`: it keeps its breakaway torque as a preload and back-drives
    only beyond ``clutch_hold``) and the distal joint continues to ``m / 3 + offset`` (the
    motor's ramp, the planner's clutch law) at ``distal = 3 x finger``. The spread motor:
    both spread joints follow its one target, each with half of its limit ``spread`` (a gear
    between them was measured to drift by 0.05 rad under grasp loads in pybullet, so each
    joint gets its share of the motor instead). The fingers' own weight is compensated (an
    external ``-m g`` at each finger link's COM every step, as a hand controller compensates
    gravity), so the motor limits are the contact force budget at any ``tip_force``.
    """

    #: Measured on a fingertip stalled against a fixed sphere: at gain 0.3 the contact
    #: chatters and the distal motor's mean torque is 71 % of its limit (std 29 %); at 0.05 it
    #: presses at the limit (std 0), so the tip force is the budget.
    position_gain = 0.05

    def __init__(self, ex, body):
        super().__init__(ex, body)
        pb, cid, hand = _pb(), ex.cid, self.hand
        self.lim = barrett_motor_limits(hand, ex.params.tip_force)
        self.fingers = [
            _Finger(hand.joint_index(f"f{k}_proximal"), hand.joint_index(f"f{k}_distal"))
            for k in (1, 2, 3)
        ]
        self.spread = (hand.joint_index("f1_spread"), hand.joint_index("f2_spread"))
        self.coupling = float(hand.extra["coupling"])
        self.n_break = max(1, round(ex.params.breakaway_time / ex.params.dt))
        self._weights = []  # (link index, weight force (3,)) of the finger links
        for li in range(pb.getNumJoints(body, physicsClientId=cid)):
            m = pb.getDynamicsInfo(body, li, physicsClientId=cid)[0]
            if m > 0:
                self._weights.append((li, [float(-m * g) for g in GRAVITY]))
        self._weight_links = [li for li, _ in self._weights]
        self._proximal_links = [self._links[f.proximal] for f in self.fingers]
        self._lower, self._upper = hand.lower.tolist(), hand.upper.tolist()
        self._stall_torque = ex.params.breakaway_fraction * self.lim.finger  # also the preload

    def _gear(self, i_a, i_b, ratio, offset) -> int:
        """A gear constraint ``theta_b = ratio theta_a + offset`` between joints a and b."""
        pb, cid = _pb(), self.ex.cid
        la, lb = int(self.ex._qi[i_a]), int(self.ex._qi[i_b])
        c = pb.createConstraint(self.body, la, self.body, lb, pb.JOINT_GEAR, [0, 0, 1],
                                [0, 0, 0], [0, 0, 0], physicsClientId=cid)  # fmt: skip
        # bullet: theta_a + r theta_b = target  <=>  theta_b = theta_a / (-r) - target / r
        r = -1.0 / ratio
        pb.changeConstraint(c, gearRatio=r, relativePositionTarget=r * offset,
                            maxForce=self.ex.params.gear_max_torque, erp=0.2,
                            physicsClientId=cid)  # fmt: skip
        return c

    def _release(self, f: _Finger) -> None:
        if f.gear is not None:
            _pb().removeConstraint(f.gear, physicsClientId=self.ex.cid)
            f.gear = None

    def ramp(self, q_from, q_to, duration) -> None:
        """A close from ``q_from`` towards the squeeze target ``q_to`` (joint space)."""
        super().ramp(q_from, q_to, duration)
        for f in self.fingers:
            self._release(f)
            p0, d0 = self.q_from[f.proximal], self.q_from[f.distal]
            f.offset = float(d0 - self.coupling * p0)
            f.m_from = float(p0)
            f.m_to = float(max(self.q_to[f.proximal],
                               (self.q_to[f.distal] - f.offset) / self.coupling))  # fmt: skip
            f.hold, f.strain = None, 0
            f.gear = self._gear(f.proximal, f.distal, self.coupling, f.offset)
            self._free(f.distal)
            m_span = abs(f.m_to - f.m_from)
            self.vel_max[f.proximal] = max(self.vel_max[f.proximal], 2.5 * m_span / duration)
            self.vel_max[f.distal] = max(self.vel_max[f.distal],
                                         2.5 * self.coupling * m_span / duration)  # fmt: skip

    def open(self, q_open, duration) -> None:
        """Open to ``q_open`` joint by joint (no gear: the clutch resets on opening)."""
        for f in self.fingers:
            self._release(f)
        _JointDrive.ramp(self, self.ex._joint_positions(self.body), q_open, duration)
        self.opening = True

    def step(self, s) -> None:
        pb, cid, body = self.pb, self.cid, self.body
        # the finger links' weights at their COMs (read first: forces do not move links)
        states = pb.getLinkStates(body, self._weight_links, physicsClientId=cid)
        apply, world = pb.applyExternalForce, pb.WORLD_FRAME
        for (li, w), st in zip(self._weights, states, strict=True):
            apply(body, li, w, st[0], world, cid)  # (positional: its keywords cost ~40 %)
        qf, dq = self._qf, self._dq
        for i in self.spread:  # one target, each finger its half of the spread motor
            self._position(i, qf[i] + s * dq[i], 0.5 * self.lim.spread)
        if self.opening:
            for f in self.fingers:
                p, d = f.proximal, f.distal
                self._position(p, qf[p] + s * dq[p], self.lim.clutch_hold)
                self._position(d, qf[d] + s * dq[d], self.lim.distal)
        else:
            rows = pb.getJointStates(body, self._proximal_links, physicsClientId=cid)
            for f, row in zip(self.fingers, rows, strict=True):
                self._finger(f, f.m_from + s * (f.m_to - f.m_from), row)
        self._send()

    def _finger(self, f: _Finger, m, state) -> None:
        """Command one finger at motor position ``m`` and update its clutch (``state``: its
        proximal joint's pybullet joint state at this step)."""
        q_p, v_p, _, tau = state
        if f.hold is None:
            self._position(f.proximal, min(m, self._upper[f.proximal]), self.lim.finger)
            stalled = abs(tau) >= self._stall_torque and abs(v_p) < _STALL_SPEED
            f.strain = f.strain + 1 if stalled else 0
            if f.strain < self.n_break:
                return
            self._release(f)  # TorqueSwitch breakaway
            f.hold = float(q_p)
        self._hold_proximal(f, q_p)
        d_target = clamp(self.coupling * m + f.offset, self._lower[f.distal],
                         self._upper[f.distal])  # fmt: skip
        self._position(f.distal, d_target, self.lim.distal)

    def _hold_proximal(self, f: _Finger, q_p) -> None:
        """The clutch after breakaway: the proximal link keeps pressing closed with the
        torque it broke away at (``breakaway_fraction x finger``, the preload of the stopped
        gear train, at most ``_PRELOAD_TRAVEL`` beyond the breakaway angle); back-driven open
        by more than ``_BACKDRIVE_TOL`` it resists with up to ``clutch_hold`` (worm gear)."""
        if q_p < f.hold - _BACKDRIVE_TOL:
            self._position(f.proximal, f.hold, self.lim.clutch_hold)
        else:
            target = min(f.hold + _PRELOAD_TRAVEL, self._upper[f.proximal])
            self._position(f.proximal, target, self._stall_torque)

    @property
    def broken_away(self) -> tuple:
        """Per finger, whether its clutch has broken away."""
        return tuple(f.hold is not None for f in self.fingers)
