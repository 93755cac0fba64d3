"""Helpers of the simulator tests (imported by the test modules)."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def open_posture(hand):
    """The pre-grasp: open hand (jaw fully open)."""
    q = hand.zero()
    if hand.name == "parallel_jaw":
        q = hand.upper.copy()
    return q


def palm_pose(rot_z_deg: float = 0.0, distance: float = 0.15) -> np.ndarray:
    """Palm frame below the object (z up, toward the COM), rotated about z."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("z", rot_z_deg, degrees=True).as_matrix()
    T[2, 3] = -distance
    return T
