"""Hand models written by the project: Barrett BH8-280, Shadow Dexterous Hand, parallel jaw.

``HANDS`` is the registry of hand models: ``HANDS["barrett"]()`` returns a
:class:`~taskgrasp.models.hands.base.HandModel` (a fixed description with numpy forward
kinematics); :func:`hand_urdf` writes it as URDF for pybullet, :func:`hand_pinocchio_model`
builds the pinocchio model. The Shadow hand needs ``mujoco`` + ``gymnasium-robotics``
(imported only when ``HANDS["shadow"]()`` is called).
"""

from __future__ import annotations

from .barrett import barrett_bh8_280, barrett_clutch, barrett_joints_from_motors
from .base import (
    GRASP_TYPES,
    Coupling,
    Frame,
    HandInputError,
    HandModel,
    HandState,
    Joint,
    JointLimitError,
    Link,
    Shape,
)
from .parallel_jaw import parallel_jaw
from .shadow import shadow_hand
from .urdf import hand_pinocchio_model, hand_urdf, write_hand_urdf

__all__ = [
    "GRASP_TYPES",
    "HANDS",
    "Coupling",
    "Frame",
    "HandInputError",
    "HandModel",
    "HandState",
    "Joint",
    "JointLimitError",
    "Link",
    "Shape",
    "barrett_bh8_280",
    "barrett_clutch",
    "barrett_joints_from_motors",
    "hand_pinocchio_model",
    "hand_urdf",
    "parallel_jaw",
    "shadow_hand",
    "write_hand_urdf",
]

#: Registry of hand models (name -> callable returning a HandModel).
HANDS = {"barrett": barrett_bh8_280, "shadow": shadow_hand, "parallel_jaw": parallel_jaw}
