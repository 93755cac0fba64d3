"""Arm models written by the project: PUMA 560 and FANUC LR Mate 200iC (pinocchio, URDF).

``ARMS`` is the registry of arm descriptions: ``ARMS["puma560"]()`` returns an
:class:`~taskgrasp.models.arms.spec.ArmSpec`; :func:`build_arm` makes the pinocchio model.
"""

from __future__ import annotations

from .fanuc_lrmate200ic import fanuc_lrmate200ic
from .puma560 import puma560
from .spec import GRAVITY, ArmModel, ArmSpec, LinkInertial, Payload, build_arm, dh_transform, fk_dh
from .urdf import arm_urdf, write_arm_urdf

__all__ = [
    "ARMS",
    "GRAVITY",
    "ArmModel",
    "ArmSpec",
    "LinkInertial",
    "Payload",
    "arm_urdf",
    "build_arm",
    "dh_transform",
    "fanuc_lrmate200ic",
    "fk_dh",
    "puma560",
    "write_arm_urdf",
]

#: Registry of arm descriptions (name -> callable returning an ArmSpec).
ARMS = {"puma560": puma560, "fanuc_lrmate200ic": fanuc_lrmate200ic}
