"""Ranking planned grasps: by epsilon, by task coverage, by a weighted sum with motion effort,
or serially (dissertation 4.3 and 5.2).

- ``epsilon``: the non-task baseline (largest L1 epsilon first).
- ``coverage``: largest ``Q(G, k0)`` first; ties (often several grasps cover the whole task
  at k0) go to the smaller ``k_min`` (eq. 4.7: the whole task covered with less force), then
  to epsilon.
- ``weighted``: ``w norm(Q) + (1 - w)(1 - norm(Q_e))`` over the reachable grasps
  (:func:`taskgrasp.kinematics.combine.weighted_sum`).
- ``serial``: ``Q >= threshold`` -> reachable by the arm -> least ``Q_e``
  (:func:`taskgrasp.kinematics.combine.serial_selection`, Fig. 28); the remaining grasps follow
  by coverage.

Only force-closure grasps are ranked. The motion effort is the costly score (an IK track and
inverse dynamics along the whole task motion), so it is computed for the ``effort_top`` best
grasps by coverage only.
"""

from __future__ import annotations

import numpy as np

from taskgrasp.kinematics.combine import serial_selection, weighted_sum

from .evaluate import Evaluation
from .thumb import PlanningInputError

__all__ = ["RANKINGS", "rank"]

RANKINGS = ("epsilon", "coverage", "weighted", "serial")


def _order(*keys: np.ndarray) -> list[int]:
    """Indices by ``keys`` in order of priority, each descending, NaN last."""
    cols = [np.where(np.isfinite(k), k, -np.inf) for k in keys]
    return [int(i) for i in np.lexsort([-c for c in cols[::-1]])]


def rank(
    grasps: list[Evaluation],
    by: str,
    *,
    effort: np.ndarray | None = None,
    weight: float = 0.5,
    threshold: float = 0.9,
) -> list[int]:
    """Order of ``grasps`` (indices, best first) for the ranking ``by``.

    Parameters
    ----------
    grasps : list of Evaluation
        Scored force-closure grasps.
    by : str
        One of :data:`RANKINGS`.
    effort : (G,) array, optional
        Motion effort ``Q_e`` per grasp (NaN = unreachable or not computed); required by
        ``weighted`` and ``serial``.
    weight, threshold : float
        Of ``weighted`` and ``serial``.
    """
    if by not in RANKINGS:
        raise PlanningInputError(f"rank: expected one of {', '.join(RANKINGS)}; found {by!r}")
    eps = np.array([g.epsilon for g in grasps], float)
    cov = np.array([g.coverage for g in grasps], float)
    k_min = -np.array([g.k_min for g in grasps], float)  # smaller k_min is better
    if by in ("coverage", "weighted", "serial") and not np.isfinite(cov).any():
        raise PlanningInputError(
            f"rank={by} needs a task (coverage); give task=... or rank=epsilon"
        )
    if by == "epsilon":
        return _order(eps, cov)
    if by == "coverage":
        return _order(cov, k_min, eps)
    if effort is None:
        raise PlanningInputError(f"rank={by} needs the motion effort; give arm=... and a task")
    effort = np.asarray(effort, float)
    if by == "weighted":
        score = weighted_sum(np.nan_to_num(cov, nan=0.0), effort, weight=weight)
        return _order(score, cov)
    chosen = serial_selection(np.nan_to_num(cov, nan=0.0), effort, threshold=threshold)
    rest = [i for i in _order(cov, k_min, eps) if i != chosen.index]
    return ([chosen.index] if chosen.index is not None else []) + rest
