"""Task wrench coverage Q(k) for all scales k at once (dissertation eqs. 4.7-4.9, Fig. 18).

``Q(k) = |{w_i in TWC : w_i in k * UGWS}| / |TWC|``. With each wrench's gauge interval
``[lo_i, hi_i]`` (:meth:`GraspWrenchSpace.gauge_interval`), ``w_i in k UGWS`` iff
``lo_i <= k <= hi_i``, so after sorting the ``lo`` and ``hi`` once,

    Q(k) = (#{lo_i <= k} - #{hi_i < k}) / L

is two binary searches for any k. For a force-closure grasp ``hi = inf``: Q is the empirical
CDF of the gauges, non-decreasing, right-continuous, and equals 1 from ``k_min = max_i lo_i``
on (eq. 4.7 for the sampled task wrench set). For a grasp that is not force closure Q can fall
again as k grows (a wrench leaves the scaled hull) and may never reach 1.

Sign: the wrenches given here are the ones the grasp must **supply**. A task wrench cluster
row (the environment's wrench on the tool) enters negated; the planner does that once, in
:meth:`taskgrasp.planning.TaskWrenches.from_twc`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import scale_k, wrenches6

#: Relative rounding tolerance of a gauge compared with k (a few hundred ulps; far below the
#: facet-membership tolerance ``MEMBERSHIP_RTOL`` of :meth:`GraspWrenchSpace.contains`).
GAUGE_RTOL = 1e-12

__all__ = ["CoverageCurve", "coverage_curve"]


@dataclass(frozen=True, eq=False)
class CoverageCurve:
    """The step function Q(k) of one grasp and one task wrench set.

    Attributes
    ----------
    lower : ndarray, shape (L,)
        Sorted entry scales ``lo_i`` (the gauges; +inf for wrenches no scale contains).
    upper : ndarray, shape (L,)
        Sorted exit scales ``hi_i`` (+inf for force-closure grasps).
    """

    lower: np.ndarray
    upper: np.ndarray

    @property
    def n_wrenches(self) -> int:
        """Number of task wrenches L."""
        return len(self.lower)

    @property
    def force_closure(self) -> bool:
        """No wrench ever leaves the scaled GWS (true for force-closure grasps)."""
        return bool(np.isinf(self.upper[0]))

    @property
    def k_min(self) -> float:
        """Smallest k with Q(k) = 1 (eq. 4.7); +inf when no single k covers every wrench."""
        lo_max, hi_min = float(self.lower[-1]), float(self.upper[0])
        return lo_max if lo_max <= hi_min else float("inf")

    def __call__(self, k):
        """Evaluate Q at scale(s) k > 0 (N of total normal force).

        Parameters
        ----------
        k : float or array_like
            Scales, each > 0 and finite.

        Returns
        -------
        float or ndarray
            Fractions in [0, 1], same shape as ``k``.
        """
        ks = scale_k(k)
        # a wrench whose gauge equals k up to rounding (e.g. a pure normal force with k0 its
        # magnitude) counts as covered
        tol = GAUGE_RTOL * ks
        n_in = np.searchsorted(self.lower, ks + tol, side="right")
        n_out = np.searchsorted(self.upper, ks - tol, side="left")
        q = (n_in - n_out) / self.n_wrenches
        return float(q) if q.ndim == 0 else q

    def steps(self):
        """Breakpoints for plotting with ``step(k, q, where="post")``.

        Returns
        -------
        k : ndarray, shape (s,)
            0 followed by the distinct finite entry/exit scales, ascending.
        q : ndarray, shape (s,)
            Q on ``[k_i, k_{i+1})`` (Q at an exit scale itself still counts the wrench, so a
            drop is drawn from the exit scale on).
        """
        lo, hi = self.lower, self.upper
        finite = np.concatenate([lo[np.isfinite(lo)], hi[np.isfinite(hi)]])
        ks = np.unique(np.concatenate([[0.0], finite[finite > 0.0]]))
        n_in = np.searchsorted(self.lower, ks, side="right")
        n_out = np.searchsorted(self.upper, ks, side="right")
        return ks, (n_in - n_out) / self.n_wrenches


def coverage_curve(gws, wrenches) -> CoverageCurve:
    """Q(k) of a grasp for all k at once.

    Parameters
    ----------
    gws : GraspWrenchSpace
        Usually the L1 unit GWS (k is then the total normal force in N).
    wrenches : array_like, shape (L, 6)
        Wrenches the grasp must supply (the negated TWC rows), N, object frame, torque /
        char_length, L >= 1.

    Returns
    -------
    CoverageCurve
    """
    w = wrenches6(wrenches)
    lo, hi = gws.gauge_interval(w)
    lo.sort()
    hi.sort()
    return CoverageCurve(lower=lo, upper=hi)
