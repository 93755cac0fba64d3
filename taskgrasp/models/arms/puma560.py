"""Unimation PUMA 560: standard DH kinematics and Corke / Armstrong-Helouvry dynamics.

Numbers from the project's collection of published values (``reference/MODELS.md``, section
"PUMA 560 arm"), which come from:

- B. Armstrong, O. Khatib, J. Burdick, "The explicit dynamic model and inertial parameters of
  the PUMA 560 arm", Proc. IEEE ICRA 1986, pp. 510-518 (kinematics, link inertials);
- P. Corke, B. Armstrong-Helouvry, "A search for consensus among model parameters reported for
  the PUMA 560 robot", Proc. IEEE ICRA 1994, pp. 1608-1613 (the consensus set used here: motor
  inertia, gear ratios, viscous and Coulomb friction);
- P. Corke, "Robotics, Vision and Control" and its Robotics Toolbox (``Puma560`` model), whose
  frame conventions these numbers follow.

Link 1's mass is not known; only its inertia about the joint-1 axis (``Iyy = 0.35``) matters.
Products of inertia are zero. Velocity and acceleration limits are not published here:
``inf`` (set them per study through the ``conf/arm`` config).
"""

from __future__ import annotations

import numpy as np

from .spec import ArmSpec, LinkInertial

__all__ = ["PEDESTAL_HEIGHT", "puma560"]

#: Height of the shoulder above the floor with Unimation's pedestal, m (d1 with pedestal).
PEDESTAL_HEIGHT = 0.6718

_DEG = np.pi / 180.0

LINKS = (
    LinkInertial.diagonal(0.0, (0.0, 0.0, 0.0), 0.0, 0.35, 0.0),
    LinkInertial.diagonal(17.4, (-0.3638, 0.006, 0.2275), 0.13, 0.524, 0.539),
    LinkInertial.diagonal(4.8, (-0.0203, -0.0141, 0.070), 0.066, 0.086, 0.0125),
    LinkInertial.diagonal(0.82, (0.0, 0.019, 0.0), 1.8e-3, 1.3e-3, 1.8e-3),
    LinkInertial.diagonal(0.34, (0.0, 0.0, 0.0), 0.3e-3, 0.4e-3, 0.3e-3),
    LinkInertial.diagonal(0.09, (0.0, 0.0, 0.032), 0.15e-3, 0.15e-3, 0.04e-3),
)


def puma560(*, pedestal: bool = True) -> ArmSpec:
    """The PUMA 560 description.

    Parameters
    ----------
    pedestal : bool
        ``d1 = 0.6718`` m (shoulder height on the pedestal) if True, else ``d1 = 0`` (the base
        frame at the shoulder, as in MODELS.md's gravity check value). Dynamics do not depend on
        ``d1``.
    """
    deg = _DEG
    return ArmSpec(
        name="puma560",
        d=(PEDESTAL_HEIGHT if pedestal else 0.0, 0.0, 0.15005, 0.4318, 0.0, 0.0),
        a=(0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0),
        alpha=(90 * deg, 0.0, -90 * deg, 90 * deg, -90 * deg, 0.0),
        offset=(0.0,) * 6,
        sign=(1.0,) * 6,
        lower=tuple(v * deg for v in (-160, -45, -225, -110, -100, -266)),
        upper=tuple(v * deg for v in (160, 225, 45, 170, 100, 266)),
        velocity_limit=(np.inf,) * 6,
        acceleration_limit=(np.inf,) * 6,
        links=LINKS,
        motor_inertia=(2.0e-4, 2.0e-4, 2.0e-4, 3.3e-5, 3.3e-5, 3.3e-5),
        gear_ratio=(-62.61, 107.815, -53.706, 76.036, 71.923, 76.686),
        viscous=(1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6),
        coulomb=(
            (0.395, -0.435),
            (0.126, -0.071),
            (0.132, -0.105),
            (11.2e-3, -16.9e-3),
            (9.26e-3, -14.5e-3),
            (3.96e-3, -10.5e-3),
        ),
        inertial_source="published",
        reference=(
            "Armstrong, Khatib, Burdick ICRA 1986; Corke & Armstrong-Helouvry ICRA 1994 "
            "(consensus parameters); Corke, Robotics Toolbox Puma560 conventions"
        ),
        named_poses={
            "qz": (0.0,) * 6,
            "qr": (0.0, 90 * deg, -90 * deg, 0.0, 0.0, 0.0),
            "qn": (0.0, 45 * deg, -180 * deg, 0.0, 45 * deg, 0.0),
        },
        link_radius=(0.09, 0.07, 0.06, 0.04, 0.035, 0.03),
    )
