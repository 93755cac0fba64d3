"""Combining the force and motion criteria (dissertation 5.2).

Inputs are per-grasp arrays: the task wrench coverage ``q_w`` in [0, 1] (larger is better) and
the motion effort ``q_e`` >= 0 (smaller is better, NaN = unreachable: the grasp has no effort).

- :func:`weighted_sum`: ``score = w * norm(q_w) + (1 - w) * (1 - norm(q_e))`` over the reachable
  grasps, with min-max (default) or max normalisation; unreachable grasps get NaN.
- :func:`serial_selection`: keep grasps with ``q_w >= threshold`` (arm independent, offline),
  drop unreachable ones, pick the least effort (Fig. 28).
- :func:`pareto_front`: grasps not dominated in (max q_w, min q_e) among the reachable ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import KinematicsInputError

__all__ = ["NORMALISATIONS", "Selection", "pareto_front", "serial_selection", "weighted_sum"]


def _pair(q_w, q_e) -> tuple[np.ndarray, np.ndarray]:
    q_w = np.asarray(q_w, dtype=np.float64)
    q_e = np.asarray(q_e, dtype=np.float64)
    if q_w.ndim != 1 or q_w.shape != q_e.shape:
        raise KinematicsInputError(
            f"q_w, q_e: expected two 1-D arrays of the same length (one value per grasp); found "
            f"shapes {q_w.shape} and {q_e.shape}."
        )
    if not np.all(np.isfinite(q_w)):
        raise KinematicsInputError(
            "q_w: expected finite wrench coverage values; found NaN/inf. A grasp without a "
            "coverage value cannot be ranked: drop it first."
        )
    if np.any(q_e[np.isfinite(q_e)] < 0) or np.any(np.isinf(q_e)):
        raise KinematicsInputError(
            "q_e: expected efforts >= 0, NaN marking unreachable grasps; found negative or inf."
        )
    return q_w, q_e


def _minmax(x: np.ndarray) -> np.ndarray:
    span = x.max() - x.min()
    return np.zeros_like(x) if span == 0 else (x - x.min()) / span


def _max(x: np.ndarray) -> np.ndarray:
    top = np.abs(x).max()
    return np.zeros_like(x) if top == 0 else x / top


#: Registry of normalisations over the reachable grasps: name -> f(values) -> [0, 1] values.
NORMALISATIONS = {"minmax": _minmax, "max": _max}


def weighted_sum(q_w, q_e, *, weight: float = 0.5, normalisation: str = "minmax") -> np.ndarray:
    """Global score of each grasp (larger is better); NaN for unreachable grasps.

    Parameters
    ----------
    q_w, q_e : (G,) arrays
    weight : float
        In [0, 1]: the weight of the force criterion (``1 - weight`` on the motion criterion).
    normalisation : str
        A key of :data:`NORMALISATIONS`, applied to each criterion over the reachable grasps.

    Returns
    -------
    (G,) array
    """
    q_w, q_e = _pair(q_w, q_e)
    if not 0.0 <= weight <= 1.0:
        raise KinematicsInputError(f"weight: expected a value in [0, 1]; found {weight}.")
    if normalisation not in NORMALISATIONS:
        raise KinematicsInputError(
            f"normalisation: expected one of {sorted(NORMALISATIONS)}; found {normalisation!r}."
        )
    score = np.full(q_w.shape, np.nan)
    ok = np.isfinite(q_e)
    if ok.any():
        norm = NORMALISATIONS[normalisation]
        score[ok] = weight * norm(q_w[ok]) + (1.0 - weight) * (1.0 - norm(q_e[ok]))
    return score


@dataclass(frozen=True)
class Selection:
    """Outcome of :func:`serial_selection`.

    Attributes
    ----------
    index : int or None
        The chosen grasp, None if no grasp passes every stage.
    candidates : tuple of int
        Grasps with ``q_w >= threshold``.
    reachable : tuple of int
        Candidates with a motion effort.
    reason : str
        ``"ok"`` or which stage left no grasp.
    """

    index: int | None
    candidates: tuple[int, ...]
    reachable: tuple[int, ...]
    reason: str


def serial_selection(q_w, q_e, *, threshold: float) -> Selection:
    """Coverage threshold -> reachability -> least effort (dissertation 5.2, Fig. 28)."""
    q_w, q_e = _pair(q_w, q_e)
    candidates = tuple(int(i) for i in np.flatnonzero(q_w >= threshold))
    if not candidates:
        return Selection(None, (), (), f"no grasp has coverage q_w >= {threshold}")
    reachable = tuple(i for i in candidates if np.isfinite(q_e[i]))
    if not reachable:
        return Selection(None, candidates, (), "no candidate grasp is reachable by the arm")
    best = min(reachable, key=lambda i: q_e[i])
    return Selection(best, candidates, reachable, "ok")


def pareto_front(q_w, q_e) -> np.ndarray:
    """(G,) bool: reachable grasps that no other reachable grasp dominates.

    Grasp ``j`` dominates ``i`` if ``q_w[j] >= q_w[i]`` and ``q_e[j] <= q_e[i]`` with at least
    one strict. Unreachable grasps (NaN effort) are never on the front.
    """
    q_w, q_e = _pair(q_w, q_e)
    ok = np.isfinite(q_e)
    w, e = q_w[:, None], q_e[:, None]
    dominated_by = (q_w[None] >= w) & (q_e[None] <= e) & ((q_w[None] > w) | (q_e[None] < e))
    dominated_by &= ok[None] & ok[:, None]
    return ok & ~dominated_by.any(axis=1)
