"""Independent references for the wrench tests: LPs on the hull's generating points only."""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

from taskgrasp.wrench.benchmark import CHAR_LENGTH, random_grasp, random_task_wrenches

__all__ = [
    "CHAR_LENGTH",
    "lp_member",
    "lp_ray_distance",
    "lp_support",
    "random_grasp",
    "random_task_wrenches",
    "random_rotation",
]

_OPTS = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}


def lp_support(V: np.ndarray, n: np.ndarray) -> float:
    """max n . x over x in conv(V), by LP over convex weights."""
    res = linprog(
        -(V @ n),
        A_eq=np.ones((1, len(V))),
        b_eq=[1.0],
        bounds=(0, None),
        method="highs",
        options=_OPTS,
    )
    assert res.status == 0, res.message
    return -res.fun


def lp_ray_distance(V: np.ndarray, d: np.ndarray) -> float:
    """Largest t with t d in conv(V) (ray casting from the origin), by LP."""
    p = len(V)
    A = np.zeros((7, p + 1))
    A[:6, :p] = V.T
    A[:6, p] = -d
    A[6, :p] = 1.0
    c = np.zeros(p + 1)
    c[p] = -1.0
    res = linprog(
        c,
        A_eq=A,
        b_eq=np.r_[np.zeros(6), 1.0],
        bounds=[(0, None)] * p + [(None, None)],
        method="highs",
        options=_OPTS,
    )
    assert res.status == 0, res.message
    return -res.fun


def lp_member(V: np.ndarray, w: np.ndarray, k: float) -> bool:
    """w in k conv(V)?  Feasibility of V^T lam = w, sum lam = k, lam >= 0."""
    A = np.vstack([V.T, np.ones(len(V))])
    res = linprog(
        np.zeros(len(V)),
        A_eq=A,
        b_eq=np.append(w, k),
        bounds=(0, None),
        method="highs",
        options=_OPTS,
    )
    assert res.status in (0, 2), res.message
    return res.status == 0


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """Uniform random rotation matrix (QR of a Gaussian matrix, det +1)."""
    q, r = np.linalg.qr(rng.standard_normal((3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q
