"""The hand-model description shared by every hand: a fixed kinematic tree + a mutable state.

A :class:`HandModel` is a fixed, immutable description written by the project: links (with
inertials), joints (revolute / prismatic / fixed, each with an origin, an axis and limits),
linear couplings between joints, the motors that drive them, collision primitives (capsules,
boxes, spheres, cylinders), named frames (fingertips, thumb tip, palm) and the grasp types the
hand supports. A :class:`HandState` holds what changes: the joint vector and the wrist pose.

Conventions
-----------
- SI units (m, kg, rad). Every pose is a 4x4 homogeneous matrix named by frame:
  ``T_base_link`` is a link frame in the hand's base frame, ``T_world_base`` the wrist pose.
- A link frame *is* its parent joint's frame (the URDF convention): for joint ``j`` with
  parent link ``p`` and child link ``c``,
  ``T_base_c = T_base_p @ origin_j @ motion_j(q_j)`` with ``motion`` a rotation about
  ``axis_j`` (revolute) or a translation along it (prismatic), ``axis_j`` in the child frame.
- ``q`` is the vector of the *movable* joints in :attr:`HandModel.joint_names` order.
  Motors are the actuated inputs: ``q = motor_matrix @ m`` for the linear couplings
  (hands with a non-linear transmission, e.g. the Barrett clutch, provide their own function).
- Capsules and cylinders lie along their shape frame's z axis, centred at its origin;
  ``size`` is ``(radius, length)`` with ``length`` the cylinder part (cap centres at
  ``+-length/2``). Boxes: ``size`` = full edge lengths ``(x, y, z)``. Spheres: ``(radius,)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

__all__ = [
    "GRASP_TYPES",
    "Coupling",
    "Frame",
    "HandInputError",
    "HandModel",
    "HandState",
    "Joint",
    "JointLimitError",
    "Link",
    "Shape",
    "axis_motion",
    "rot_x",
    "rot_z",
    "transform",
]

#: Grasp-type names used across the project (dissertation Table 3 for the robot types).
GRASP_TYPES = ("power", "power_sphere", "precision", "precision_sphere", "lateral_pinch")


class HandInputError(ValueError):
    """A joint vector, motor vector or pose given to a hand model has the wrong shape or NaN."""


class JointLimitError(HandInputError):
    """A joint value lies outside the model's joint limits."""


def rot_x(a: float) -> np.ndarray:
    """4x4 rotation about x by ``a`` rad."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(a: float) -> np.ndarray:
    """4x4 rotation about z by ``a`` rad."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def transform(xyz=(0.0, 0.0, 0.0), R=None) -> np.ndarray:
    """4x4 transform from a translation ``xyz`` (m) and a 3x3 rotation ``R`` (default identity)."""
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = np.asarray(R, dtype=float)
    T[:3, 3] = np.asarray(xyz, dtype=float)
    return T


def axis_motion(kind: str, axis: np.ndarray, q: float) -> np.ndarray:
    """The 4x4 motion of a joint of ``kind`` about/along unit ``axis`` by ``q`` (rad or m)."""
    T = np.eye(4)
    if kind == "revolute":
        x, y, z = axis
        c, s = np.cos(q), np.sin(q)
        C = 1.0 - c
        T[:3, :3] = [
            [c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C],
        ]
    elif kind == "prismatic":
        T[:3, 3] = np.asarray(axis) * q
    return T


@dataclass(frozen=True)
class Link:
    """A rigid link. ``com`` (3,) m in the link frame; ``inertia`` (3, 3) kg m^2 about the COM.

    ``estimated`` says the inertial values are estimates (not published), as the model file notes.
    """

    name: str
    mass: float
    com: tuple = (0.0, 0.0, 0.0)
    inertia: tuple = ((1e-6, 0, 0), (0, 1e-6, 0), (0, 0, 1e-6))
    estimated: bool = True


@dataclass(frozen=True)
class Joint:
    """A joint between ``parent`` and ``child`` links.

    ``origin`` (4, 4): the child frame in the parent frame at ``q = 0``; ``axis`` (3,): unit axis
    in the child frame; ``kind``: ``"revolute"`` (rad), ``"prismatic"`` (m) or ``"fixed"``;
    ``lower``/``upper``: limits (rad or m, ignored for fixed joints).
    """

    name: str
    parent: str
    child: str
    origin: np.ndarray
    axis: tuple = (0.0, 0.0, 1.0)
    kind: str = "revolute"
    lower: float = 0.0
    upper: float = 0.0
    effort: float = 10.0
    velocity: float = 2.0


@dataclass(frozen=True)
class Coupling:
    """A linear joint coupling ``q[follower] = ratio * q[leader] + offset`` (URDF ``<mimic>``).

    ``rigid=False`` marks a coupling that can break (the Barrett clutch): the URDF still writes
    it as a mimic for documentation, but the simulator must apply the hand's own transmission.
    """

    follower: str
    leader: str
    ratio: float
    offset: float = 0.0
    rigid: bool = True
    source: str = ""


@dataclass(frozen=True)
class Shape:
    """A collision primitive attached to ``link`` with pose ``T_link_shape`` (4, 4).

    ``kind`` is ``"capsule"``, ``"cylinder"``, ``"box"`` or ``"sphere"``; see the module
    docstring for ``size``.
    """

    link: str
    kind: str
    size: tuple
    T_link_shape: np.ndarray
    name: str = ""


@dataclass(frozen=True)
class Frame:
    """A named frame rigidly attached to ``link``: ``T_link_frame`` (4, 4)."""

    name: str
    link: str
    T_link_frame: np.ndarray


@dataclass(frozen=True, eq=False)
class HandModel:
    """The fixed description of a robot hand (see the module docstring for conventions).

    Parameters
    ----------
    name : str
    base_link : str
        The root link; the hand's base (wrist) frame.
    links, joints : tuple of Link, tuple of Joint
        Joints in tree order (each joint's parent already placed).
    shapes : tuple of Shape
        Collision primitives.
    frames : tuple of Frame
        Named frames: at least the fingertip frames and the thumb tip frame.
    motor_names : tuple of str
        The actuated inputs (DOFs).
    motor_matrix : (n_joints, n_motors) array
        ``q = motor_matrix @ m`` for the nominal (rigid) transmission.
    couplings : tuple of Coupling
    grasp_types : tuple of str
        Grasp types the hand supports (names from :data:`GRASP_TYPES` or the human taxonomy).
    palm_links : tuple of str
        Links whose contacts count as palm contacts (power grasps need one).
    fingertip_frames : tuple of str
        Frame names of the fingertips, one per finger.
    thumb_tip_frame : str
        Frame name of the thumb tip (the frame the planner constrains, dissertation 6.3).
    eigengrasps : (k, n_joints) array or None
        Rows = eigengrasp directions in joint space; ``eigengrasp_origin`` (n_joints,) the
        posture they move from; ``eigengrasp_source`` says where they come from.
    source : str
        Where the model's numbers come from.
    """

    name: str
    base_link: str
    links: tuple
    joints: tuple
    shapes: tuple
    frames: tuple
    motor_names: tuple
    motor_matrix: np.ndarray
    couplings: tuple = ()
    grasp_types: tuple = ()
    palm_links: tuple = ()
    fingertip_frames: tuple = ()
    thumb_tip_frame: str = ""
    eigengrasps: np.ndarray | None = None
    eigengrasp_origin: np.ndarray | None = None
    eigengrasp_source: str = ""
    source: str = ""
    extra: dict = field(default_factory=dict)

    # ----- derived, cached ------------------------------------------------------------------
    @cached_property
    def movable_joints(self) -> tuple:
        """The non-fixed joints, in :attr:`joint_names` order."""
        return tuple(j for j in self.joints if j.kind != "fixed")

    @cached_property
    def joint_names(self) -> tuple:
        """Names of the movable joints: the order of ``q``."""
        return tuple(j.name for j in self.movable_joints)

    @property
    def n_joints(self) -> int:
        """Number of movable joints (length of ``q``)."""
        return len(self.movable_joints)

    @property
    def n_motors(self) -> int:
        """Number of actuated inputs (DOFs)."""
        return len(self.motor_names)

    @cached_property
    def lower(self) -> np.ndarray:
        """(n_joints,) lower joint limits, rad or m."""
        return np.array([j.lower for j in self.movable_joints])

    @cached_property
    def upper(self) -> np.ndarray:
        """(n_joints,) upper joint limits, rad or m."""
        return np.array([j.upper for j in self.movable_joints])

    @cached_property
    def link_names(self) -> tuple:
        """All link names, base first, in tree order."""
        return (self.base_link,) + tuple(j.child for j in self.joints)

    @cached_property
    def frame_map(self) -> dict:
        """Frame name -> :class:`Frame`."""
        return {f.name: f for f in self.frames}

    @cached_property
    def _plan(self) -> tuple:
        qi = {n: i for i, n in enumerate(self.joint_names)}
        return tuple(
            (
                j.parent,
                j.child,
                np.asarray(j.origin, float),
                j.kind,
                np.asarray(j.axis, float),
                qi.get(j.name, -1),
            )
            for j in self.joints
        )

    def joint_index(self, name: str) -> int:
        """Index of movable joint ``name`` in ``q``."""
        try:
            return self.joint_names.index(name)
        except ValueError:
            raise KeyError(
                f"hand {self.name!r} has no movable joint {name!r}; joints: {self.joint_names}"
            ) from None

    # ----- validation -----------------------------------------------------------------------
    def check_q(self, q, *, tol: float = 1e-9) -> np.ndarray:
        """Return ``q`` as a float (n_joints,) array, or raise a clear error.

        Raises
        ------
        HandInputError
            Wrong shape or non-finite values.
        JointLimitError
            A value outside ``[lower - tol, upper + tol]``.
        """
        q = np.asarray(q, dtype=float)
        if q.shape != (self.n_joints,):
            raise HandInputError(
                f"hand {self.name!r}: joint vector must have shape ({self.n_joints},) "
                f"(joints {self.joint_names}); found shape {q.shape}. Pass one value per joint."
            )
        bad = ~np.isfinite(q)
        if bad.any():
            names = [self.joint_names[i] for i in np.flatnonzero(bad)]
            raise HandInputError(
                f"hand {self.name!r}: joint values must be finite; found NaN/inf at {names}. "
                "Check where the configuration was computed."
            )
        out = (q < self.lower - tol) | (q > self.upper + tol)
        if out.any():
            i = int(np.flatnonzero(out)[0])
            raise JointLimitError(
                f"hand {self.name!r}: joint {self.joint_names[i]!r} must lie in "
                f"[{self.lower[i]:.6g}, {self.upper[i]:.6g}]; found {q[i]:.6g} "
                f"({int(out.sum())} joint(s) out of range). Clip with model.clip(q) or fix "
                "the configuration."
            )
        return q

    def clip(self, q) -> np.ndarray:
        """``q`` clipped to the joint limits (shape and finiteness still checked)."""
        q = np.asarray(q, dtype=float)
        if q.shape != (self.n_joints,) or not np.isfinite(q).all():
            self.check_q(q)
        return np.clip(q, self.lower, self.upper)

    def check_motors(self, m) -> np.ndarray:
        """Return motor vector ``m`` as a float (n_motors,) array, or raise HandInputError."""
        m = np.asarray(m, dtype=float)
        if m.shape != (self.n_motors,):
            raise HandInputError(
                f"hand {self.name!r}: motor vector must have shape ({self.n_motors},) "
                f"(motors {self.motor_names}); found shape {m.shape}."
            )
        if not np.isfinite(m).all():
            raise HandInputError(f"hand {self.name!r}: motor values must be finite; found {m}.")
        return m

    # ----- kinematics -----------------------------------------------------------------------
    def joints_from_motors(self, m, *, clip: bool = True) -> np.ndarray:
        """(n_joints,) joint vector of the nominal linear transmission ``motor_matrix @ m``.

        With ``clip=True`` each joint is clipped to its limits (a follower then sits at its limit
        while its leader moves on, as the Shadow J0/J1 tendon does); with ``clip=False`` a
        value outside the limits raises :class:`JointLimitError`.
        """
        m = self.check_motors(m)
        q = np.asarray(self.motor_matrix) @ m
        return np.clip(q, self.lower, self.upper) if clip else self.check_q(q)

    def fk(self, q, *, check: bool = True) -> dict:
        """Forward kinematics: link name -> ``T_base_link`` (4, 4) at joint vector ``q``."""
        q = self.check_q(q) if check else np.asarray(q, float)
        poses = {self.base_link: np.eye(4)}
        for parent, child, origin, kind, axis, i in self._plan:
            T = poses[parent] @ origin
            if i >= 0:
                T = T @ axis_motion(kind, axis, q[i])
            poses[child] = T
        return poses

    def frame_pose(self, q, name: str, *, check: bool = True) -> np.ndarray:
        """``T_base_frame`` (4, 4) of named frame ``name`` (a frame or a link name)."""
        poses = self.fk(q, check=check)
        if name in poses:
            return poses[name]
        try:
            f = self.frame_map[name]
        except KeyError:
            raise KeyError(
                f"hand {self.name!r} has no frame or link {name!r}; frames: {tuple(self.frame_map)}"
            ) from None
        return poses[f.link] @ f.T_link_frame

    def fingertip_positions(self, q, *, check: bool = True) -> np.ndarray:
        """(n_fingers, 3) fingertip-frame origins in the base frame, m."""
        poses = self.fk(q, check=check)
        out = []
        for n in self.fingertip_frames:
            f = self.frame_map[n]
            out.append((poses[f.link] @ f.T_link_frame)[:3, 3])
        return np.array(out)

    def shape_poses(self, q, *, check: bool = True) -> list:
        """``[(Shape, T_base_shape (4, 4)), ...]`` for every collision primitive."""
        poses = self.fk(q, check=check)
        return [(s, poses[s.link] @ s.T_link_shape) for s in self.shapes]

    def eigengrasp_posture(self, amplitudes) -> np.ndarray:
        """Joint vector ``clip(origin + amplitudes @ eigengrasps)``; (k,) amplitudes."""
        if self.eigengrasps is None:
            raise HandInputError(f"hand {self.name!r} defines no eigengrasps.")
        a = np.asarray(amplitudes, dtype=float)
        E = np.asarray(self.eigengrasps)
        if a.shape != (E.shape[0],) or not np.isfinite(a).all():
            raise HandInputError(
                f"hand {self.name!r}: eigengrasp amplitudes must be {E.shape[0]} finite values; "
                f"found {a!r}."
            )
        return np.clip(np.asarray(self.eigengrasp_origin) + a @ E, self.lower, self.upper)

    def zero(self) -> np.ndarray:
        """The joint vector closest to zero inside the limits (the open hand for our hands)."""
        return np.clip(np.zeros(self.n_joints), self.lower, self.upper)

    def new_state(self, q=None, T_world_base=None) -> HandState:
        """A mutable :class:`HandState` of this model (default: :meth:`zero`, wrist at origin)."""
        return HandState(self, q if q is not None else self.zero(), T_world_base)


class HandState:
    """The mutable state of a hand: joint vector ``q`` and wrist pose ``T_world_base``."""

    def __init__(self, model: HandModel, q=None, T_world_base=None):
        self.model = model
        self._q = model.check_q(q if q is not None else model.zero()).copy()
        self.T_world_base = np.eye(4)
        if T_world_base is not None:
            self.set_wrist(T_world_base)

    @property
    def q(self) -> np.ndarray:
        """(n_joints,) joint vector (a copy)."""
        return self._q.copy()

    @q.setter
    def q(self, value) -> None:
        self._q = self.model.check_q(value).copy()

    def set_wrist(self, T_world_base) -> None:
        """Set the wrist pose, a (4, 4) rigid transform."""
        T = np.asarray(T_world_base, dtype=float)
        if T.shape != (4, 4) or not np.isfinite(T).all():
            raise HandInputError(
                f"wrist pose must be a finite (4, 4) matrix; found shape {T.shape}."
            )
        R = T[:3, :3]
        if not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
            raise HandInputError("wrist pose rotation is not a proper rotation matrix.")
        self.T_world_base = T.copy()

    def link_poses(self) -> dict:
        """Link name -> ``T_world_link`` (4, 4)."""
        return {k: self.T_world_base @ v for k, v in self.model.fk(self._q, check=False).items()}

    def frame_pose(self, name: str) -> np.ndarray:
        """``T_world_frame`` of a named frame or link."""
        return self.T_world_base @ self.model.frame_pose(self._q, name, check=False)
