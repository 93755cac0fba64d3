"""Arm descriptions (standard DH + inertials) and the pinocchio models built from them.

An :class:`ArmSpec` is the fixed description of a 6R serial arm written from published numbers
(see ``puma560.py`` and ``fanuc_lrmate200ic.py``). :func:`build_arm` turns it into an
:class:`ArmModel`: a pinocchio model built in code (no model file is read), plus the arm's
limits, motor data and the flange frame.

Conventions
-----------
- Standard (distal) DH: ``T_{i-1,i} = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`` with
  ``theta_i = sign_i * q_i + offset_i``. ``q`` are the robot's own joint angles (the
  controller's convention, in which the joint limits are given); ``sign_i = -1`` where the
  robot's joint axis points along ``-z_{i-1}`` of the DH frame.
- Link ``i``'s inertial parameters (mass, COM, inertia about the COM) are given in DH frame ``i``
  (as in Corke's Robotics Toolbox). Frame 0 is the arm's base frame, z up; gravity is
  ``(0, 0, -9.81)`` m/s^2 in it.
- ``T_dh6_flange`` is the constant pose of the tool flange (z out of the flange face) in DH
  frame 6. A mounted hand is a :class:`Payload` rigidly attached at the flange.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

__all__ = [
    "GRAVITY",
    "ArmModel",
    "ArmSpec",
    "LinkInertial",
    "Payload",
    "build_arm",
    "dh_transform",
    "fk_dh",
]

#: Gravity in the arm base frame, m/s^2.
GRAVITY = np.array([0.0, 0.0, -9.81])


@dataclass(frozen=True)
class LinkInertial:
    """Inertial parameters of one link, in its DH link frame.

    Parameters
    ----------
    mass : float
        kg.
    com : (3,) array
        Centre of mass in the link frame, m.
    inertia : (3, 3) array
        Rotational inertia about the COM, axes of the link frame, kg m^2.
    """

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[tuple[float, float, float], ...]

    @staticmethod
    def diagonal(mass: float, com, ixx: float, iyy: float, izz: float) -> LinkInertial:
        """A link with a diagonal inertia tensor (products of inertia zero)."""
        inertia = ((ixx, 0.0, 0.0), (0.0, iyy, 0.0), (0.0, 0.0, izz))
        return LinkInertial(float(mass), tuple(float(c) for c in com), inertia)


@dataclass(frozen=True)
class Payload:
    """A rigid body mounted at the flange (a hand, plus a held tool).

    Parameters
    ----------
    mass : float
        kg.
    com : (3,) array
        Centre of mass in the flange frame, m.
    inertia : (3, 3) array or None
        Rotational inertia about the COM in flange axes, kg m^2 (None: a point mass).
    name : str
        What it is, e.g. ``"barrett_bh8_280"``.
    """

    mass: float
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[tuple[float, float, float], ...] | None = None
    name: str = "payload"

    def __post_init__(self) -> None:
        if not np.isfinite(self.mass) or self.mass < 0:
            raise ValueError(
                f"Payload {self.name!r}: expected a finite mass >= 0 kg; found {self.mass}. "
                "Give the mounted hand's (plus tool's) mass in kilograms."
            )

    def combined(self, other: Payload, T_flange_other=None) -> Payload:
        """This payload plus ``other`` (whose COM/inertia are given in ``T_flange_other``)."""
        import pinocchio as pin

        placement = pin.SE3.Identity() if T_flange_other is None else _se3(T_flange_other)
        total = self.to_pin() + placement.act(other.to_pin())
        return Payload.from_pin(total, name=f"{self.name}+{other.name}")

    def to_pin(self):
        """The payload as a ``pinocchio.Inertia`` about the flange origin."""
        import pinocchio as pin

        inertia = np.zeros((3, 3)) if self.inertia is None else np.asarray(self.inertia, float)
        return pin.Inertia(float(self.mass), np.asarray(self.com, float), inertia)

    @staticmethod
    def from_pin(inertia, name: str = "payload") -> Payload:
        rot = np.asarray(inertia.inertia)
        return Payload(
            float(inertia.mass),
            tuple(float(c) for c in inertia.lever),
            tuple(tuple(float(x) for x in row) for row in rot),
            name,
        )


@dataclass(frozen=True)
class ArmSpec:
    """Fixed description of a 6R arm (standard DH, limits, inertials, motors).

    Arrays are length-6 tuples, one entry per joint, SI units (m, rad, kg).

    Parameters
    ----------
    name : str
    d, a, alpha, offset : tuple of 6 float
        Standard DH parameters; ``theta_i = sign_i * q_i + offset_i``.
    sign : tuple of 6 float
        +1 or -1: the robot's joint angle ``q_i`` turns about ``+z_{i-1}`` or ``-z_{i-1}``.
    lower, upper : tuple of 6 float
        Joint limits of ``q``, rad.
    velocity_limit, acceleration_limit : tuple of 6 float
        rad/s and rad/s^2 (``inf`` where not published).
    links : tuple of 6 LinkInertial
        In DH link frames.
    motor_inertia, gear_ratio, viscous, coulomb : tuples
        Motor rotor inertia Jm (kg m^2, motor side), gear ratio G (joint = motor / G),
        viscous friction B (N m s/rad, motor side) and Coulomb friction ``(tau_c+, tau_c-)``
        (N m, motor side), as in Corke's toolbox. Zero where not published.
    T_dh6_flange : (4, 4) tuple
        Flange pose in DH frame 6.
    inertial_source : str
        ``"published"`` or ``"estimated"`` (then the numbers are the project's estimates).
    reference : str
        Where the numbers come from.
    """

    name: str
    d: tuple[float, ...]
    a: tuple[float, ...]
    alpha: tuple[float, ...]
    offset: tuple[float, ...]
    sign: tuple[float, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    velocity_limit: tuple[float, ...]
    acceleration_limit: tuple[float, ...]
    links: tuple[LinkInertial, ...]
    motor_inertia: tuple[float, ...] = (0.0,) * 6
    gear_ratio: tuple[float, ...] = (1.0,) * 6
    viscous: tuple[float, ...] = (0.0,) * 6
    coulomb: tuple[tuple[float, float], ...] = ((0.0, 0.0),) * 6
    T_dh6_flange: tuple[tuple[float, ...], ...] = tuple(map(tuple, np.eye(4)))
    inertial_source: str = "published"
    reference: str = ""
    named_poses: dict[str, tuple[float, ...]] = field(default_factory=dict)
    link_radius: tuple[float, ...] = (0.05,) * 6

    @property
    def n(self) -> int:
        return 6

    def dh_arrays(self) -> dict[str, np.ndarray]:
        """The DH table as float arrays of shape (6,)."""
        return {
            k: np.asarray(getattr(self, k), float) for k in ("d", "a", "alpha", "offset", "sign")
        }

    def link_segments(self, i: int) -> list[tuple[np.ndarray, np.ndarray]]:
        """Line segments of link ``i`` (0-based) in its DH frame, for primitive shapes.

        The link runs from the origin of DH frame ``i-1`` along ``z_{i-1}`` by ``d_i``, then
        along ``x_i`` by ``a_i`` to the origin of frame ``i``. A link with neither offset gets
        one segment of length ``2 * link_radius`` along ``z_{i-1}`` centred on its origin.
        """
        d, a, alpha = self.d[i], self.a[i], self.alpha[i]
        start = np.array([-a, -d * np.sin(alpha), -d * np.cos(alpha)])
        corner = np.array([-a, 0.0, 0.0])
        origin = np.zeros(3)
        segments = [
            (p, q) for p, q in ((start, corner), (corner, origin)) if np.linalg.norm(q - p) > 1e-9
        ]
        if not segments:
            axis = np.array([0.0, np.sin(alpha), np.cos(alpha)])  # z_{i-1} in frame i
            r = self.link_radius[i]
            segments = [(-r * axis, r * axis)]
        return segments

    def with_dh(self, **changes) -> ArmSpec:
        """A copy with some fields replaced (e.g. ``d=(0, ...)`` without the pedestal)."""
        return replace(self, **changes)


def dh_transform(theta, d: float, a: float, alpha: float) -> np.ndarray:
    """Standard DH link transform ``Rz(theta) Tz(d) Tx(a) Rx(alpha)``, vectorised over theta.

    Parameters
    ----------
    theta : (...,) array, rad

    Returns
    -------
    (..., 4, 4) array
    """
    theta = np.asarray(theta, float)
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    T = np.zeros((*theta.shape, 4, 4))
    T[..., 0, 0] = ct
    T[..., 0, 1] = -st * ca
    T[..., 0, 2] = st * sa
    T[..., 0, 3] = a * ct
    T[..., 1, 0] = st
    T[..., 1, 1] = ct * ca
    T[..., 1, 2] = -ct * sa
    T[..., 1, 3] = a * st
    T[..., 2, 1] = sa
    T[..., 2, 2] = ca
    T[..., 2, 3] = d
    T[..., 3, 3] = 1.0
    return T


def fk_dh(spec: ArmSpec, q, *, frames: bool = False) -> np.ndarray:
    """Forward kinematics straight from the DH table (numpy, independent of pinocchio).

    Parameters
    ----------
    spec : ArmSpec
    q : (..., 6) array
        Robot joint angles, rad.
    frames : bool
        If True return every DH frame ``T_0i`` for i = 1..6 plus the flange.

    Returns
    -------
    (..., 4, 4) array, or (..., 7, 4, 4) if ``frames``
        ``T_base_flange`` (base = DH frame 0).
    """
    dh = spec.dh_arrays()
    q = np.asarray(q, float)
    theta = dh["sign"] * q + dh["offset"]
    T = np.broadcast_to(np.eye(4), (*q.shape[:-1], 4, 4)).copy()
    out = []
    for i in range(6):
        T = T @ dh_transform(theta[..., i], dh["d"][i], dh["a"][i], dh["alpha"][i])
        out.append(T)
    flange = T @ np.asarray(spec.T_dh6_flange, float)
    if frames:
        return np.stack([*out, flange], axis=-3)
    return flange


def _se3(T):
    import pinocchio as pin

    T = np.asarray(T, float)
    return pin.SE3(T[:3, :3].copy(), T[:3, 3].copy())


@dataclass
class ArmModel:
    """A built arm: pinocchio model (+ a data buffer) with the spec's limits and motor data.

    Attributes
    ----------
    spec : ArmSpec
    model : pinocchio.Model
        Joints ``joint1..joint6`` (revolute about +-z), bodies carrying the link inertials
        (+ the payload on link 6), and the operational frame ``"flange"``.
    data : pinocchio.Data
    payload : Payload or None
    motor_inertia : bool
        Whether ``Jm G^2`` is in ``model.armature`` (reflected rotor inertia).
    friction : bool
        Whether :func:`taskgrasp.kinematics.dynamics.inverse_dynamics` adds joint friction.
    flange_frame_id : int
    """

    spec: ArmSpec
    model: object
    data: object
    payload: Payload | None
    motor_inertia: bool
    friction: bool
    flange_frame_id: int

    @property
    def lower(self) -> np.ndarray:
        return np.asarray(self.spec.lower, float)

    @property
    def upper(self) -> np.ndarray:
        return np.asarray(self.spec.upper, float)

    @property
    def velocity_limit(self) -> np.ndarray:
        return np.asarray(self.spec.velocity_limit, float)

    @property
    def acceleration_limit(self) -> np.ndarray:
        return np.asarray(self.spec.acceleration_limit, float)

    def fk(self, q) -> np.ndarray:
        """Flange pose ``T_base_flange`` (4, 4) from pinocchio, for one ``q`` of shape (6,)."""
        import pinocchio as pin

        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        return self.data.oMf[self.flange_frame_id].homogeneous.copy()

    def joint_frames(self, q) -> np.ndarray:
        """Poses of the 6 joint frames in the base frame (6, 4, 4), for one ``q`` (6,)."""
        import pinocchio as pin

        pin.forwardKinematics(self.model, self.data, np.asarray(q, float))
        return np.stack([self.data.oMi[j].homogeneous for j in range(1, 7)])

    def friction_torque(self, qd) -> np.ndarray:
        """Joint friction torque (..., 6) the motors must overcome, N m (Corke's model).

        ``tau_f = G^2 B qd + |G| tau_c(sign qd)`` (zero Coulomb term at ``qd == 0``), zero if the
        model was built with ``friction=False``.
        """
        qd = np.asarray(qd, float)
        if not self.friction:
            return np.zeros_like(qd)
        G = np.abs(np.asarray(self.spec.gear_ratio, float))
        B = np.asarray(self.spec.viscous, float)
        tc = np.asarray(self.spec.coulomb, float)
        coulomb = np.where(qd > 0, tc[:, 0], np.where(qd < 0, tc[:, 1], 0.0))
        return G * (B * G * qd + coulomb)


def build_arm(
    spec: ArmSpec,
    *,
    payload: Payload | None = None,
    motor_inertia: bool = False,
    friction: bool = False,
) -> ArmModel:
    """Build the pinocchio model of ``spec`` in code.

    Parameters
    ----------
    spec : ArmSpec
    payload : Payload, optional
        Mounted hand (+ tool) at the flange; its inertia is added to link 6.
    motor_inertia : bool
        Add the reflected rotor inertia ``Jm G^2`` as joint armature.
    friction : bool
        Let the inverse dynamics add viscous + Coulomb joint friction.

    Returns
    -------
    ArmModel
    """
    import pinocchio as pin

    dh = spec.dh_arrays()
    model = pin.Model()
    model.name = spec.name
    model.gravity = pin.Motion(GRAVITY, np.zeros(3))
    parent = 0
    # placement of joint i in joint i-1's frame: A_{i-1} Rz(offset_i)
    previous_link = pin.SE3.Identity()
    for i in range(6):
        placement = previous_link * pin.SE3(_rz(dh["offset"][i]), np.zeros(3))
        axis = np.array([0.0, 0.0, float(np.sign(dh["sign"][i]) or 1.0)])
        joint = pin.JointModelRZ() if axis[2] > 0 else pin.JointModelRevoluteUnaligned(axis)
        jid = model.addJoint(
            parent,
            joint,
            placement,
            f"joint{i + 1}",
            np.array([np.inf]),
            np.array([spec.velocity_limit[i]]),
            np.array([spec.lower[i]]),
            np.array([spec.upper[i]]),
        )
        A_i = _se3(dh_transform(0.0, dh["d"][i], dh["a"][i], dh["alpha"][i]))
        link = spec.links[i]
        inertia = A_i.act(
            pin.Inertia(link.mass, np.asarray(link.com, float), np.asarray(link.inertia, float))
        )
        flange = A_i * _se3(spec.T_dh6_flange)
        if i == 5 and payload is not None:
            inertia = inertia + flange.act(payload.to_pin())
        model.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
        model.addFrame(pin.Frame(f"link{i + 1}", jid, 0, A_i, pin.FrameType.OP_FRAME))
        previous_link = A_i
        parent = jid
    flange_id = model.addFrame(pin.Frame("flange", parent, 0, flange, pin.FrameType.OP_FRAME))
    if motor_inertia:
        G = np.asarray(spec.gear_ratio, float)
        model.armature = np.asarray(spec.motor_inertia, float) * G**2
    return ArmModel(
        spec=spec,
        model=model,
        data=model.createData(),
        payload=payload,
        motor_inertia=motor_inertia,
        friction=friction,
        flange_frame_id=flange_id,
    )


def _rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
