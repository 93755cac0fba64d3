"""Validation of poses and time vectors (private)."""

from __future__ import annotations

import numpy as np

from .errors import KinematicsInputError

#: Tolerance on ``R^T R = I`` and ``det R = 1`` for a rigid transform.
RIGID_ATOL = 1e-6


def rigid_transforms(T, name: str) -> np.ndarray:
    """Return ``T`` as a float (N, 4, 4) array of rigid transforms, or raise.

    A single (4, 4) pose becomes shape (1, 4, 4).
    """
    try:
        a = np.asarray(T, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise KinematicsInputError(
            f"{name}: expected a (4, 4) or (N, 4, 4) array of homogeneous transforms; "
            f"could not convert it ({exc})."
        ) from exc
    if a.ndim == 2:
        a = a[None]
    if a.ndim != 3 or a.shape[1:] != (4, 4) or a.shape[0] == 0:
        raise KinematicsInputError(
            f"{name}: expected shape (4, 4) or (N, 4, 4) with N >= 1; found {np.shape(T)}. "
            "Stack one homogeneous transform per waypoint."
        )
    if not np.all(np.isfinite(a)):
        index = int(np.argwhere(~np.isfinite(a))[0][0])
        raise KinematicsInputError(
            f"{name}: expected finite transforms; found NaN/inf at waypoint {index}. "
            "Repair or drop that waypoint (and its time stamp)."
        )
    R = a[:, :3, :3]
    ortho = np.abs(np.einsum("nji,njk->nik", R, R) - np.eye(3)).max(axis=(1, 2))
    det = np.linalg.det(R)
    bottom = np.abs(a[:, 3] - np.array([0.0, 0.0, 0.0, 1.0])).max(axis=1)
    bad = (ortho > RIGID_ATOL) | (np.abs(det - 1.0) > RIGID_ATOL) | (bottom > 0)
    if np.any(bad):
        index = int(np.flatnonzero(bad)[0])
        raise KinematicsInputError(
            f"{name}: expected rigid transforms (R^T R = I and det R = +1 within {RIGID_ATOL}, "
            f"last row [0, 0, 0, 1]); waypoint {index} has |R^T R - I| = {ortho[index]:.3g}, "
            f"det R = {det[index]:.6g}, last row {a[index, 3].tolist()}. Re-orthonormalise the "
            "rotation (e.g. scipy Rotation.from_matrix(R).as_matrix()) and do not scale poses."
        )
    return a


def time_vector(t, name: str, n: int | None = None, *, min_length: int = 1) -> np.ndarray:
    """Return ``t`` as a finite, strictly increasing float (N,) array of seconds, or raise."""
    a = np.asarray(t, dtype=np.float64)
    if a.ndim != 1:
        raise KinematicsInputError(f"{name}: expected a 1-D array of times in s; found {a.shape}.")
    if n is not None and a.shape[0] != n:
        raise KinematicsInputError(
            f"{name}: expected {n} time stamps (one per pose); found {a.shape[0]}. "
            "Give one time stamp per waypoint."
        )
    if a.shape[0] < min_length:
        raise KinematicsInputError(
            f"{name}: expected at least {min_length} waypoints for the derivatives; found "
            f"{a.shape[0]}. Sample the trajectory more densely."
        )
    if not np.all(np.isfinite(a)):
        index = int(np.flatnonzero(~np.isfinite(a))[0])
        raise KinematicsInputError(
            f"{name}: expected finite times; found {a[index]} at waypoint {index}. "
            "Repair or drop that waypoint."
        )
    steps = np.diff(a)
    if np.any(steps <= 0):
        index = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise KinematicsInputError(
            f"{name}: expected strictly increasing times; t[{index}] = {a[index]} <= "
            f"t[{index - 1}] = {a[index - 1]}. Sort the waypoints by time and drop duplicates."
        )
    return a
