"""Barrett BH8-280 hand written by the project from its published DH parameters.

Source: ../shared/reference/MODELS.md, "Barrett BH8-280 hand" (modified/Craig DH per finger
relative to the palm-centre frame, z out of the palm)::

    joint       a(i-1)     alpha(i-1)  d    theta
    1 spread    r_k * Aw   0           Dw   r_k * th1 - (pi/2) * j_k
    2 proximal  A1         +pi/2       0    th2 + Phi2
    3 distal    A2         0           0    th3 + Phi3
    tip         A3         -pi/2       D3   0

    r = [-1, +1, 0], j = [1, 1, -1] for F1, F2, F3 (F3 = the thumb, no spread joint)
    Aw = 0.025, A1 = 0.050, A2 = 0.070, A3 = 0.050, Dw = 0.076, D3 = 0.0095 m
    Phi2 = 0 deg, Phi3 = 42 deg
    ranges: spread 0..180 deg, proximal 0..140 deg, distal 0..48 deg
    transmission: motor-to-proximal 125:1, motor-to-distal 375:1 (distal = proximal / 3 while
    both move), spread 17.5:1; the TorqueSwitch clutch lets the distal link keep closing after
    the proximal link is stopped by contact.
    masses: finger ~0.179 kg each, palm ~0.61 kg, COM near (0, -0.0045, 0.037).

Dissertation (section 6.3, Fig. 36, Table 3): four DOFs (3 flexion + spread), F3 is the thumb,
grasp types power, power sphere, precision, precision sphere, lateral pinch; f_max = 20 N.

Model choices (not published numbers, so marked here as estimates):

- Links: ``palm``, ``f<k>_knuckle``, ``f<k>_proximal_link``, ``f<k>_distal_link``; frames
  ``f<k>_tip`` (the DH tip frame), ``palm_center``.
- Joints: 8 = F1 spread, F1 proximal, F1 distal, F2 spread, F2 proximal, F2 distal, F3 proximal,
  F3 distal. The joint variables are the DH ``th`` (the constant offsets are in the origins).
- Motors (4): ``spread`` (rad of th1; both spreading fingers follow it, the DH sign ``r_k``
  makes them move in opposite directions), ``f1``, ``f2``, ``f3``: flexion motor positions
  expressed as the proximal angle they give while coupled (motor revolutions / 125), so
  ``th2 = m``, ``th3 = m / 3`` (125:375). A flexion motor runs from 0 to ``3 * 48 deg`` (the
  distal limit); the proximal joint stops at its 140 deg limit like at a contact.
- Collision primitives: capsules of radius ``D3`` (the pad offset of the tip frame) along the
  proximal and distal links, a capsule of radius 0.012 m along each knuckle link (spread axis
  to flexion axis), a palm box 0.09 x 0.10 m whose top lies 0.012 m under the flexion axes.
  These radii and the palm box are estimates chosen to envelope the DH skeleton.
- Link masses: the 0.179 kg finger mass split over knuckle/proximal/distal in proportion to
  A1 : A2 : A3; inertias of uniform rods/boxes. Estimates.
"""

from __future__ import annotations

import numpy as np

from .base import Coupling, Frame, HandInputError, HandModel, Joint, Link, Shape, rot_x, rot_z
from .base import transform as _T

__all__ = [
    "AW",
    "A1",
    "A2",
    "A3",
    "D3",
    "DW",
    "PHI2",
    "PHI3",
    "barrett_bh8_280",
    "barrett_clutch",
    "barrett_joints_from_motors",
]

# Published numbers (MODELS.md).
AW, A1, A2, A3, DW, D3 = 0.025, 0.050, 0.070, 0.050, 0.076, 0.0095
PHI2, PHI3 = 0.0, np.deg2rad(42.0)
R_K = (-1, +1, 0)
J_K = (1, 1, -1)
SPREAD_MAX = np.pi  # 0..180 deg
PROXIMAL_MAX = np.deg2rad(140.0)
DISTAL_MAX = np.deg2rad(48.0)
MOTOR_TO_PROXIMAL, MOTOR_TO_DISTAL, MOTOR_TO_SPREAD = 125.0, 375.0, 17.5
COUPLING = MOTOR_TO_PROXIMAL / MOTOR_TO_DISTAL  # distal = proximal * 1/3 while both move
FLEX_MOTOR_MAX = DISTAL_MAX / COUPLING  # 144 deg of proximal-equivalent motor travel
FINGER_MASS, PALM_MASS, PALM_COM = 0.179, 0.61, (0.0, -0.0045, 0.037)
F_MAX = 20.0  # N, dissertation

# Estimates (see the module docstring).
LINK_RADIUS = D3
KNUCKLE_RADIUS = 0.012
PALM_HALF = (0.045, 0.05, (DW - KNUCKLE_RADIUS) / 2)


def _rod_inertia(mass: float, length: float, radius: float) -> tuple:
    """Uniform rod along x about its COM (estimate)."""
    ix = 0.5 * mass * radius**2
    iy = mass * (3 * radius**2 + length**2) / 12.0
    return ((ix, 0, 0), (0, iy, 0), (0, 0, iy))


def _capsule_x(link: str, length: float, radius: float, name: str) -> Shape:
    """A capsule from the link origin to (length, 0, 0) (frame z along link x)."""
    R = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], dtype=float)  # z_shape = x_link
    return Shape(link, "capsule", (radius, length), _T((length / 2, 0, 0), R), name)


def barrett_clutch(motor, proximal_stop=np.inf) -> tuple:
    """Proximal and distal angles of one Barrett finger: the TorqueSwitch (breakaway) law.

    A pure function of the flexion motor command and the proximal link's contact state.

    Parameters
    ----------
    motor : float or array
        Flexion motor position as the proximal angle it gives while coupled, rad
        (motor revolutions x 2 pi / 125). Valid range ``[0, 3 * 48 deg]``.
    proximal_stop : float or array
        The motor position at which the proximal link was stopped (by contact), rad;
        ``inf`` = never stopped. The proximal joint limit (140 deg) acts as a stop too.

    Returns
    -------
    (theta_proximal, theta_distal) : floats or arrays, rad
        ``theta_proximal = min(motor, proximal_stop, 140 deg)`` and
        ``theta_distal = min(motor / 3, 48 deg)``: before breakaway both links move at 125:375;
        after it the proximal link holds and the distal link keeps closing at its own 375:1
        rate (MODELS.md transmission and TorqueSwitch).

    Raises
    ------
    HandInputError
        NaN, a negative motor value, or a motor value beyond ``3 * 48 deg``.
    """
    m = np.asarray(motor, dtype=float)
    s = np.asarray(proximal_stop, dtype=float)
    if np.isnan(m).any() or np.isnan(s).any():
        raise HandInputError("barrett_clutch: motor and proximal_stop must not be NaN.")
    if (m < -1e-12).any() or (m > FLEX_MOTOR_MAX + 1e-12).any():
        raise HandInputError(
            f"barrett_clutch: flexion motor must lie in [0, {FLEX_MOTOR_MAX:.6g}] rad "
            f"(distal limit 48 deg x 3); found {m}. Clip the motor command."
        )
    prox = np.minimum(np.minimum(m, s), PROXIMAL_MAX)
    prox = np.maximum(prox, 0.0)
    dist = np.minimum(m * COUPLING, DISTAL_MAX)
    if prox.ndim == 0:
        return float(prox), float(dist)
    return prox, dist


def barrett_joints_from_motors(motors, proximal_stops=(np.inf, np.inf, np.inf)) -> np.ndarray:
    """The 8 joint angles from the 4 motors ``[spread, f1, f2, f3]`` and the clutch states.

    Parameters
    ----------
    motors : (4,) array
        ``spread`` in [0, pi] rad, flexion motors in [0, 3 * 48 deg] (see :func:`barrett_clutch`).
    proximal_stops : (3,) array
        Per finger, the motor position at which its proximal link stopped (inf = free).

    Returns
    -------
    (8,) array
        In :attr:`HandModel.joint_names` order of :func:`barrett_bh8_280`.
    """
    m = np.asarray(motors, dtype=float)
    if m.shape != (4,) or not np.isfinite(m).all():
        raise HandInputError(
            f"Barrett motors must be 4 finite values [spread, f1, f2, f3]; found {motors!r}."
        )
    if not -1e-12 <= m[0] <= SPREAD_MAX + 1e-12:
        raise HandInputError(f"Barrett spread motor must lie in [0, pi] rad; found {m[0]:.6g}.")
    stops = np.asarray(proximal_stops, dtype=float)
    if stops.shape != (3,):
        raise HandInputError(f"proximal_stops must have shape (3,); found {stops.shape}.")
    p1, d1 = barrett_clutch(m[1], stops[0])
    p2, d2 = barrett_clutch(m[2], stops[1])
    p3, d3 = barrett_clutch(m[3], stops[2])
    return np.array([m[0], p1, d1, m[0], p2, d2, p3, d3])


def barrett_bh8_280() -> HandModel:
    """The Barrett BH8-280 :class:`~taskgrasp.models.hands.base.HandModel` (see module doc)."""
    fl = FINGER_MASS / (A1 + A2 + A3)
    links = [
        Link(
            "palm",
            PALM_MASS,
            PALM_COM,
            tuple(
                tuple(
                    PALM_MASS
                    / 3.0
                    * ((PALM_HALF[(i + 1) % 3]) ** 2 + (PALM_HALF[(i + 2) % 3]) ** 2)
                    if i == k
                    else 0.0
                    for k in range(3)
                )
                for i in range(3)
            ),
        )
    ]
    joints, shapes, frames = [], [], []
    for k in range(3):
        f = f"f{k + 1}"
        r, jk = R_K[k], J_K[k]
        # joint 1 (spread; F3: fixed): Rx(0) Tx(r Aw) Tz(Dw) Rz(-pi/2 j)
        o1 = _T((r * AW, 0, DW)) @ rot_z(-np.pi / 2 * jk)
        if r != 0:
            joints.append(
                Joint(
                    f"{f}_spread",
                    "palm",
                    f"{f}_knuckle",
                    o1,
                    (0, 0, float(r)),
                    "revolute",
                    0.0,
                    SPREAD_MAX,
                    effort=5.0,
                    velocity=1.0,
                )
            )
        else:
            joints.append(Joint(f"{f}_base", "palm", f"{f}_knuckle", o1, kind="fixed"))
        # joint 2 (proximal): Rx(+pi/2) Tx(A1) Rz(Phi2)
        o2 = rot_x(np.pi / 2) @ _T((A1, 0, 0)) @ rot_z(PHI2)
        joints.append(
            Joint(
                f"{f}_proximal",
                f"{f}_knuckle",
                f"{f}_proximal_link",
                o2,
                (0, 0, 1),
                "revolute",
                0.0,
                PROXIMAL_MAX,
                effort=5.0,
                velocity=1.0,
            )
        )
        # joint 3 (distal): Tx(A2) Rz(Phi3)
        o3 = _T((A2, 0, 0)) @ rot_z(PHI3)
        joints.append(
            Joint(
                f"{f}_distal",
                f"{f}_proximal_link",
                f"{f}_distal_link",
                o3,
                (0, 0, 1),
                "revolute",
                0.0,
                DISTAL_MAX,
                effort=5.0,
                velocity=1.0,
            )
        )
        links += [
            Link(
                f"{f}_knuckle", fl * A1, (A1 / 2, 0, 0), _rod_inertia(fl * A1, A1, KNUCKLE_RADIUS)
            ),
            Link(
                f"{f}_proximal_link",
                fl * A2,
                (A2 / 2, 0, 0),
                _rod_inertia(fl * A2, A2, LINK_RADIUS),
            ),
            Link(
                f"{f}_distal_link", fl * A3, (A3 / 2, 0, 0), _rod_inertia(fl * A3, A3, LINK_RADIUS)
            ),
        ]
        shapes += [
            _capsule_x(f"{f}_knuckle", A1, KNUCKLE_RADIUS, f"{f}_knuckle"),
            _capsule_x(f"{f}_proximal_link", A2, LINK_RADIUS, f"{f}_proximal"),
            _capsule_x(f"{f}_distal_link", A3, LINK_RADIUS, f"{f}_distal"),
        ]
        # tip: Rx(-pi/2) Tx(A3) Tz(D3)
        frames.append(Frame(f"{f}_tip", f"{f}_distal_link", rot_x(-np.pi / 2) @ _T((A3, 0, D3))))
    shapes.append(
        Shape("palm", "box", tuple(2 * h for h in PALM_HALF), _T((0, 0, PALM_HALF[2])), "palm")
    )
    frames.append(Frame("palm_center", "palm", _T((0, 0, DW - KNUCKLE_RADIUS))))
    names = [j.name for j in joints if j.kind != "fixed"]
    M = np.zeros((len(names), 4))
    for i, n in enumerate(names):
        if n.endswith("spread"):
            M[i, 0] = 1.0
        else:
            k = int(n[1])
            M[i, k] = 1.0 if n.endswith("proximal") else COUPLING
    couplings = (
        Coupling(
            "f1_spread",
            "f2_spread",
            1.0,
            source="MODELS.md: both spreading fingers move "
            "together (opposite directions via DH sign r_k)",
        ),
    ) + tuple(
        Coupling(
            f"f{k}_distal",
            f"f{k}_proximal",
            COUPLING,
            rigid=False,
            source="MODELS.md: motor-to-proximal 125:1, motor-to-distal 375:1; TorqueSwitch "
            "breakaway after proximal contact (barrett_clutch)",
        )
        for k in (1, 2, 3)
    )
    return HandModel(
        name="barrett_bh8_280",
        base_link="palm",
        links=tuple(links),
        joints=tuple(joints),
        shapes=tuple(shapes),
        frames=tuple(frames),
        motor_names=("spread", "f1", "f2", "f3"),
        motor_matrix=M,
        couplings=couplings,
        grasp_types=("power", "power_sphere", "precision", "precision_sphere", "lateral_pinch"),
        # the knuckle (spread) links lie on the palm face and only turn about its normal: an
        # object pressed against the palm touches them first (they stand 24 mm proud of the
        # palm box), so power grasps count them as palm contacts (Table 3)
        palm_links=("palm", "f1_knuckle", "f2_knuckle", "f3_knuckle"),
        fingertip_frames=("f1_tip", "f2_tip", "f3_tip"),
        thumb_tip_frame="f3_tip",
        source="MODELS.md (Barrett BH8-280 DH, ranges, transmission, masses); dissertation 6.3, "
        "Table 3. Collision radii, palm box and link-mass split are estimates.",
        extra={
            "f_max": F_MAX,
            "flex_motor_max": FLEX_MOTOR_MAX,
            "coupling": COUPLING,
            "motor_to_spread": MOTOR_TO_SPREAD,
        },
    )
