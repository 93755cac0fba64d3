"""Small pose and timing helpers of the executor: pybullet handle, 4x4 <-> (position,
scalar-last quaternion), inverse, rotation angle, min-jerk ramp."""

from __future__ import annotations

import numpy as np

from taskgrasp.sim.demonstration import _quat_to_R


def _pb():
    import pybullet

    return pybullet


# ---------------------------------------------------------------------------- helpers
def _R_quat(R) -> list:
    """Scalar-last quaternion of a rotation matrix (Shepperd's method)."""
    t = R[0, 0] + R[1, 1] + R[2, 2]
    if t > 0:
        s = 2.0 * np.sqrt(t + 1.0)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
        q = [0.0, 0.0, 0.0, (R[k, j] - R[j, k]) / s]
        q[i], q[j], q[k] = s / 4, (R[j, i] + R[i, j]) / s, (R[k, i] + R[i, k]) / s
    n = np.sqrt(sum(v * v for v in q))
    return [float(v / n) for v in q]


def _T(pos, quat) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = _quat_to_R(quat)
    T[:3, 3] = pos
    return T


def _pq(T):
    return [float(T[0, 3]), float(T[1, 3]), float(T[2, 3])], _R_quat(T[:3, :3])


def _inv(T) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


def clamp(x: float, lo: float, hi: float) -> float:
    """``numpy.clip`` of one number (the same value; numpy's is ~15x slower on scalars, and
    the drives clamp once per joint and physics step)."""
    return min(max(x, lo), hi)


def _angle(R) -> float:
    return float(np.arccos(clamp((R[0, 0] + R[1, 1] + R[2, 2] - 1.0) / 2.0, -1.0, 1.0)))


def _mj(u):
    u = clamp(u, 0.0, 1.0) if np.ndim(u) == 0 else np.clip(u, 0.0, 1.0)
    return u**3 * (10 - 15 * u + 6 * u**2)
