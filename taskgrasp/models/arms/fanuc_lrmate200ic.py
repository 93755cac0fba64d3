"""FANUC LR Mate 200iC: kinematics from the public description, ESTIMATED inertial parameters.

Kinematics (``reference/MODELS.md``, section "FANUC LR Mate 200iC arm"), from the public
ROS-Industrial description (``fanuc_lrmate200ic_support``): joint origins J1 (0, 0, 0.330)
axis +z; J2 (0.075, 0, 0) +y; J3 (0, 0, 0.300) -y; J4 (0, 0, 0.075) -x; J5 (0.320, 0, 0) -y;
J6 (0.080, 0, 0) -x; tool flange = link 6 rotated rpy (pi, -pi/2, 0). The equivalent standard DH
table used here: d = [0.330, 0, 0, 0.320, 0, 0.080], a = [0.075, 0.300, 0.075, 0, 0, 0],
alpha = [-90, 0, -90, +90, -90, 0] deg, theta offset -90 deg on J2, and
``q_DH = [q1, q2, -q3, -q4, -q5, -q6]`` of the description's joint angles (the ``sign`` column).
With these, DH frame 6 *is* the description's flange frame (checked by the tests).
Limits (deg): J1 +-170, J2 -60..140, J3 -142..230, J4 +-190, J5 +-120, J6 +-360; maximum speeds
(deg/s) 350, 350, 400, 450, 450, 720 (FANUC data sheet values quoted in MODELS.md).

INERTIAL PARAMETERS ARE ESTIMATES (no inertial data is published): each link is modelled as
solid cylinders along its DH segments (radii in ``LINK_RADIUS``, chosen by the project from the
arm's outer dimensions), at one uniform density scaled so that the moving links plus a fixed
base cylinder weigh the quoted arm mass of 27 kg. Use them for comparing grasps on the same arm,
not as the real robot's torques. Acceleration limits are not published: ``inf``.
"""

from __future__ import annotations

import numpy as np

from .spec import ArmSpec, LinkInertial

__all__ = ["ARM_MASS", "BASE_CYLINDER", "LINK_RADIUS", "estimate_inertials", "fanuc_lrmate200ic"]

_DEG = np.pi / 180.0

#: Quoted total arm mass, kg (MODELS.md: "about 27 kg").
ARM_MASS = 27.0
#: Project's estimate of link radii for the cylinder model, m (not published numbers).
LINK_RADIUS = (0.075, 0.055, 0.05, 0.04, 0.04, 0.03)
#: Fixed base below J1 for the mass budget: (radius, height), m (project's estimate).
BASE_CYLINDER = (0.09, 0.10)


def _cylinder_inertial(p0: np.ndarray, p1: np.ndarray, radius: float, density: float):
    """Mass, COM and inertia about the COM (link axes) of a solid cylinder from p0 to p1."""
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    mass = density * np.pi * radius**2 * length
    u = axis / length
    axial = 0.5 * mass * radius**2
    transverse = mass * (3 * radius**2 + length**2) / 12.0
    inertia = transverse * np.eye(3) + (axial - transverse) * np.outer(u, u)
    return mass, 0.5 * (p0 + p1), inertia


def estimate_inertials(spec: ArmSpec, total_mass: float = ARM_MASS) -> tuple[LinkInertial, ...]:
    """Uniform-density cylinder estimate of the link inertials of ``spec``.

    Parameters
    ----------
    spec : ArmSpec
        Its DH segments (:meth:`ArmSpec.link_segments`) and ``link_radius`` give the shapes.
    total_mass : float
        Mass of moving links + the fixed base cylinder, kg.

    Returns
    -------
    tuple of 6 LinkInertial
        In DH link frames (ESTIMATES).
    """
    r_base, h_base = BASE_CYLINDER
    base_volume = np.pi * r_base**2 * h_base
    parts = []
    for i in range(6):
        parts.append([(p0, p1, spec.link_radius[i]) for p0, p1 in spec.link_segments(i)])
    volume = base_volume + sum(
        np.pi * r**2 * np.linalg.norm(p1 - p0) for link in parts for p0, p1, r in link
    )
    density = total_mass / volume
    links = []
    for link in parts:
        pieces = [_cylinder_inertial(p0, p1, r, density) for p0, p1, r in link]
        mass = sum(m for m, _, _ in pieces)
        com = sum(m * c for m, c, _ in pieces) / mass
        inertia = sum(
            inertia_c + m * (np.dot(c - com, c - com) * np.eye(3) - np.outer(c - com, c - com))
            for m, c, inertia_c in pieces
        )
        links.append(
            LinkInertial(
                float(mass),
                tuple(float(x) for x in com),
                tuple(tuple(float(x) for x in row) for row in inertia),
            )
        )
    return tuple(links)


def fanuc_lrmate200ic() -> ArmSpec:
    """The FANUC LR Mate 200iC description (inertials ESTIMATED, see the module docstring)."""
    deg = _DEG
    spec = ArmSpec(
        name="fanuc_lrmate200ic",
        d=(0.330, 0.0, 0.0, 0.320, 0.0, 0.080),
        a=(0.075, 0.300, 0.075, 0.0, 0.0, 0.0),
        alpha=(-90 * deg, 0.0, -90 * deg, 90 * deg, -90 * deg, 0.0),
        offset=(0.0, -90 * deg, 0.0, 0.0, 0.0, 0.0),
        sign=(1.0, 1.0, -1.0, -1.0, -1.0, -1.0),
        lower=tuple(v * deg for v in (-170, -60, -142, -190, -120, -360)),
        upper=tuple(v * deg for v in (170, 140, 230, 190, 120, 360)),
        velocity_limit=tuple(v * deg for v in (350, 350, 400, 450, 450, 720)),
        acceleration_limit=(np.inf,) * 6,
        links=(LinkInertial.diagonal(0.0, (0, 0, 0), 0.0, 0.0, 0.0),) * 6,
        inertial_source="estimated",
        reference=(
            "ROS-Industrial fanuc_lrmate200ic_support description (kinematics, limits); FANUC "
            "data sheet (speeds, 27 kg); inertials: taskgrasp uniform-density cylinder ESTIMATE"
        ),
        named_poses={"home": (0.0,) * 6},
        link_radius=LINK_RADIUS,
    )
    return spec.with_dh(links=estimate_inertials(spec))
