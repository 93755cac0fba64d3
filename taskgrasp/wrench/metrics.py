"""Grasp quality metrics and their registry :data:`METRICS`.

Every metric takes a :class:`~taskgrasp.wrench.gws.GraspWrenchSpace` (``gws``) and, for the task
metrics, task wrenches ``(L, 6)`` in N, object frame, torque about the COM divided by the same
characteristic length as the GWS. NaN is returned only where documented, with the reason in the
docstring; a real 0.0 is a real zero.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ._validate import positive_float, wrenches6
from .coverage import coverage_curve
from .errors import WrenchInputError
from .gws import GraspWrenchSpace, gauge_intervals
from .robust import robust_quality

__all__ = [
    "METRICS",
    "epsilon_l1",
    "epsilon_linf",
    "k0",
    "k_min",
    "task_coverage",
    "task_ellipsoid",
    "volume",
]


def epsilon_l1(gws: GraspWrenchSpace) -> float:
    """Signed Ferrari-Canny epsilon of the L1 unit GWS (N per N of total normal force).

    Radius of the largest origin-centred ball inside the L1 GWS when the grasp is force
    closure; ``-distance(origin, GWS)`` when the origin is outside; 0.0 when it is on the
    boundary. See :attr:`GraspWrenchSpace.epsilon`.
    """
    return _as_norm(gws, "l1").epsilon


def epsilon_linf(gws: GraspWrenchSpace) -> float:
    """Signed epsilon of the L-infinity unit GWS (every normal force <= 1 N).

    Built lazily (and cached) from ``gws.primitive`` when ``gws`` is the L1 GWS. Cost: a 6-D
    Minkowski sum, intrinsically large (8-edge pyramids: ~1 s for 3 contacts, ~11 s for 4;
    5 or more raise :class:`~taskgrasp.wrench.errors.WrenchSpaceTooLargeError` by default, see
    :meth:`GraspWrenchSpace.from_primitive_wrenches`).
    """
    return _as_norm(gws, "linf").epsilon


def volume(gws: GraspWrenchSpace) -> float:
    """6-D volume of ``gws`` (its own norm), N^6 per (N of normal force)^6."""
    return gws.volume


def task_coverage(gws: GraspWrenchSpace, wrenches, k: float) -> float:
    """Task wrench coverage Q(G) at scale k (eq. 4.9), by the direct facet test.

    Parameters
    ----------
    gws : GraspWrenchSpace
    wrenches : array_like, shape (L, 6)
        Wrenches the grasp must supply (the negated task wrench cluster rows), L >= 1.
    k : float
        Scale of the unit GWS (N of total normal force for L1), > 0; e.g. :func:`k0`.

    Returns
    -------
    float
        Fraction of task wrenches inside ``k * gws`` in [0, 1] (membership within
        :data:`~taskgrasp.wrench.gws.MEMBERSHIP_RTOL`).
    """
    w = wrenches6(wrenches)
    return float(np.mean(gws.contains(w, k)))


def k_min(gws: GraspWrenchSpace, wrenches) -> float:
    """Smallest scale k with every task wrench in ``k * gws`` (k_m of eq. 4.7).

    The maximum gauge for a force-closure grasp; +inf when no single scale contains every
    wrench. ``1 / k_min`` is Q_m of eq. 4.6.
    """
    w = wrenches6(wrenches)
    lo, hi = gauge_intervals(gws, w)
    lo_max, hi_min = float(np.max(lo)), float(np.min(hi))
    return lo_max if lo_max <= hi_min else float("inf")


def k0(task_wrenches, f_max: float = float("inf")) -> float:
    """The scale of eq. 4.10: ``min(max_i ||f_i||, f_max)``.

    Parameters
    ----------
    task_wrenches : array_like, shape (L, 6)
        Task wrenches; only the force part ``f_i = w_i[:3]`` (N) is used.
    f_max : float
        Force capability of the hand in N (> 0; 20 N for the Barrett hand; inf = no cap).

    Returns
    -------
    float
        k0 in N. Raises :class:`~taskgrasp.wrench.errors.WrenchInputError` when every task
        force is zero (k0 would be 0, which scales the GWS to a point).
    """
    w = wrenches6(task_wrenches)
    cap = positive_float(f_max, "f_max", allow_inf=True)
    a = float(np.max(np.linalg.norm(w[:, :3], axis=1)))
    if a == 0.0:
        raise WrenchInputError(
            "task_wrenches: every task force is zero, so k0 = max ||f_i|| = 0 is not a usable "
            "scale. Choose k explicitly (e.g. the hand's force capability)."
        )
    return min(a, cap)


def task_ellipsoid(
    gws: GraspWrenchSpace, wrenches, *, center: str = "mean", n_std: float = 1.0
) -> float:
    """Li & Sastry's task-ellipsoid quality: largest scale s with ``s * E`` inside the GWS.

    ``E = {c + A u : |u| <= 1}`` with ``A = n_std * Sigma^(1/2)`` (symmetric square root of the
    task wrenches' population covariance, ``ddof = 0``) and ``c`` their mean
    (``center="mean"``) or the origin (``center="origin"``). Scaling is about the wrench-space
    origin, so ``s = 1 / k_E`` with ``k_E`` the smallest GWS scale containing E: eq. 4.6's
    ``Q_m = 1 / k_m`` with an ellipsoidal task wrench space. Computed exactly from the facets:
    the support of E along ``n_j`` is ``h_j = n_j . c + |A^T n_j|`` and ``s E in GWS`` iff
    ``s h_j <= b_j`` for all j.

    Returns
    -------
    float
        s (dimensionless). +inf when E is the single point 0 (all task wrenches zero); NaN when
        no scale s >= 0 fits E in the GWS (possible only without force closure).
    """
    w = wrenches6(wrenches)
    n_std = positive_float(n_std, "n_std")
    if center == "mean":
        c = w.mean(axis=0)
    elif center == "origin":
        c = np.zeros(6)
    else:
        raise WrenchInputError(f"center: expected 'mean' or 'origin'; found {center!r}.")
    x = w - w.mean(axis=0)
    cov = x.T @ x / len(w)
    evals, evecs = np.linalg.eigh(cov)
    A = n_std * (evecs * np.sqrt(np.clip(evals, 0.0, None))) @ evecs.T
    h = gws.normals @ c + np.linalg.norm(gws.normals @ A, axis=1)
    b, tol = gws.offsets, gws.origin_tol
    # s h_j <= b_j for all j, in terms of k = 1/s:  h_j <= k b_j
    pos, neg = b > tol, b < -tol
    zer = ~(pos | neg)
    lo = max(0.0, float(np.max(h[pos] / b[pos], initial=0.0)))
    hi = float(np.min(h[neg] / b[neg], initial=np.inf))
    if np.any(zer) and np.max(h[zer]) > tol:
        return float("nan")
    if lo > hi:
        return float("nan")
    return float("inf") if lo == 0.0 else 1.0 / lo


def _as_norm(gws: GraspWrenchSpace, norm: str) -> GraspWrenchSpace:
    if gws.norm == "points":
        if norm == "l1":
            return gws  # raw hull points: treat as the hull itself
        raise WrenchInputError(
            "this GWS was built from raw points; the L-infinity GWS needs the per-contact "
            "primitive wrenches (build it with GraspWrenchSpace.from_contacts)."
        )
    return gws.with_norm(norm)


#: Registry of metric callables (look up by name; never getattr on strings). Signatures:
#: ``epsilon_l1(gws)``, ``epsilon_linf(gws)``, ``volume(gws)``,
#: ``task_coverage(gws, wrenches, k)``, ``coverage_curve(gws, wrenches) -> CoverageCurve``,
#: ``k_min(gws, wrenches)``, ``k0(task_wrenches, f_max)``,
#: ``task_ellipsoid(gws, wrenches, *, center, n_std)``,
#: ``robust_quality(points, normals, *, quality, rng, ...) -> RobustQuality``.
METRICS: dict[str, Callable] = {
    "epsilon_l1": epsilon_l1,
    "epsilon_linf": epsilon_linf,
    "volume": volume,
    "task_coverage": task_coverage,
    "coverage_curve": coverage_curve,
    "k_min": k_min,
    "k0": k0,
    "task_ellipsoid": task_ellipsoid,
    "robust_quality": robust_quality,
}
