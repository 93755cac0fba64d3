"""Small pose and timing helpers of the executor: pybullet handle, 4x4 <-> (position,
scalar-last quaternion), inverse, rotation angle, min-jerk ramp."""

from __future__ import annotations

import math

import numpy as np


def _pb():
    import pybullet

    return pybullet


# ---------------------------------------------------------------------------- helpers
def _R_quat(R) -> list:
    """Scalar-last quaternion of a rotation matrix (Shepperd's method), in Python floats
    (the same IEEE operations as on numpy scalars, without their overhead)."""
    r = np.asarray(R, float).tolist()
    t = r[0][0] + r[1][1] + r[2][2]
    if t > 0:
        s = 2.0 * math.sqrt(t + 1.0)
        q = [(r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s, s / 4]
    else:
        d = (r[0][0], r[1][1], r[2][2])
        i = d.index(max(d))  # the first largest, as numpy's argmax
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + r[i][i] - r[j][j] - r[k][k])
        q = [0.0, 0.0, 0.0, (r[k][j] - r[j][k]) / s]
        q[i], q[j], q[k] = s / 4, (r[j][i] + r[i][j]) / s, (r[k][i] + r[i][k]) / s
    n = math.sqrt(sum(v * v for v in q))
    return [v / n for v in q]


def _T(pos, quat) -> np.ndarray:
    """(4, 4) pose of a position (3,) and a scalar-last unit quaternion (4,): the entries of
    :func:`~taskgrasp.sim.demonstration._quat_to_R`, the same expressions, in one array
    (this runs a few times per physics step)."""
    x, y, z, w = quat
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), pos[0]],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w), pos[1]],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y), pos[2]],
        [0.0, 0.0, 0.0, 1.0],
    ], dtype=float)  # fmt: skip


def _pq(T):
    return [float(T[0, 3]), float(T[1, 3]), float(T[2, 3])], _R_quat(T[:3, :3])


def _inv(T) -> np.ndarray:
    """Inverse (4, 4) of a rigid transform: ``[R^T, -R^T t]``."""
    out = np.eye(4)
    Rt = T[:3, :3].T
    out[:3, :3] = Rt
    out[:3, 3] = -Rt @ T[:3, 3]
    return out


def clamp(x: float, lo: float, hi: float) -> float:
    """``numpy.clip`` of one number (the same value; numpy's is ~15x slower on scalars, and
    the drives clamp once per joint and physics step)."""
    return min(max(x, lo), hi)


def _norm(v) -> float:
    """``float(np.linalg.norm(v))`` of a real 1-D array: numpy computes it as
    ``sqrt(v.dot(v))``, the same dot here, without its argument handling."""
    return math.sqrt(v.dot(v))


def _angle(R) -> float:
    return float(np.arccos(clamp((R[0, 0] + R[1, 1] + R[2, 2] - 1.0) / 2.0, -1.0, 1.0)))


def _mj(u):
    scalar = isinstance(u, (float, int)) or np.ndim(u) == 0  # np.float64 is a float
    u = clamp(u, 0.0, 1.0) if scalar else np.clip(u, 0.0, 1.0)
    return u**3 * (10 - 15 * u + 6 * u**2)
