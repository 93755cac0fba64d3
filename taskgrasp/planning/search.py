"""Thumb-constrained search: the exhaustive grid and a coarse-to-fine optimiser.

Both enumerate (label, thumb direction sign, pitch, flexion[, spread]) and price each candidate
with one :class:`~taskgrasp.planning.evaluate.Evaluator` call.

- :func:`grid_search` (dissertation 6.3): every grid point of every label. Sphere types run two
  stages: (pitch, flexion) at a nominal spread, then the spread for the ``spread_top`` best
  (pitch, flexion) of stage 1: O(n^2) + O(n) instead of O(n^3).
- :func:`coarse_to_fine`: the same grid at ``coarse`` x the step first, then rounds of the
  full-resolution neighbourhood (+- one coarse step) of the ``refine_top`` best candidates so
  far, over all labels, until the best set stops changing; sphere types then search the spread
  of the best cells as the grid does. Its goal is the grid's best
  grasps at a fraction of the evaluations (measured by ``benchmark_planner``).

Candidates are ordered by the ranking key of :func:`score_key` (coverage first when a task is
given, then epsilon).

Palm contact of power types
---------------------------
With the thumb tip fixed and the wrist rigid, the palm touches the object only on a curve of
the (pitch, flexion) plane, which a 5-degree grid misses almost everywhere: the palm is either
a few millimetres off or inside the object. For power types each grid candidate's pitch is
therefore *snapped* within its own grid cell (+- half a step): rotating the hand about the
thumb's fingertip centre keeps the thumb constraint exactly, and a bisection on the palm's gap
finds the pitch at which the palm just touches, when the cell contains one (:func:`snap_palm`).
The snap queries distances only and costs no evaluation.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace

import numpy as np

from taskgrasp.sim.autograsp import shape_bound
from taskgrasp.sim.client import get_client

from .evaluate import Evaluation, Evaluator
from .thumb import SearchGrid, pad_target, thumb_pad, thumb_posture, wrist_from_thumb

__all__ = [
    "ThumbCandidate",
    "coarse_to_fine",
    "grid_search",
    "palm_gap",
    "palm_reach",
    "score_key",
    "snap_palm",
    "spread_stage",
    "thumb_candidate",
]


@dataclass(frozen=True)
class ThumbCandidate:
    """Coordinates of one thumb-constrained candidate (radians; ``sign`` flips the label's
    thumb direction)."""

    label: int
    sign: int
    pitch: float
    flexion: float
    spread: float

    def meta(self) -> dict:
        return dict(label=self.label, sign=self.sign, pitch=self.pitch, flexion=self.flexion,
                    spread=self.spread)  # fmt: skip


def thumb_candidate(hand, pad, labels, c: ThumbCandidate):
    """``(T_object_wrist, q_start)`` of a candidate (eqs. 6.9-6.10; see :mod:`.thumb`)."""
    q = thumb_posture(hand, c.flexion, c.spread)
    T_pad = pad_target(
        labels.positions[c.label],
        labels.normals[c.label],
        c.sign * labels.directions[c.label],
        c.pitch,
        radius=pad.radius,
    )
    return wrist_from_thumb(hand, pad, q, T_pad), q


def palm_gap(hand, obj, T_object_wrist, q, *, client=None, query: float = 0.05) -> float:
    """Smallest gap between the hand's palm links and the object (m; negative = overlap)."""
    client = client or get_client()
    lh, ob = client.hand(hand), client.object(obj)
    lh.set_wrist(T_object_wrist)
    lh.set_q(q)
    return min(lh.gap(ob, query, n) for n in hand.palm_links)


def palm_reach(hand, pad, q) -> float:
    """Largest distance (m) of a palm-link point from the thumb's fingertip-cap centre at
    posture ``q``: rotating the hand about the cap by ``a`` rad moves the palm by at most
    ``palm_reach * a``, so it changes the palm gap by at most that much."""
    poses = hand.fk(q)
    T_pad = poses[pad.link] @ pad.T_link_pad
    centre = T_pad[:3, 3] - pad.radius * T_pad[:3, 2]
    palm = set(hand.palm_links)
    return max(
        float(np.linalg.norm((poses[sh.link] @ sh.T_link_shape)[:3, 3] - centre)) + shape_bound(sh)
        for sh in hand.shapes
        if sh.link in palm
    )


def snap_palm(hand, obj, pad, labels, c: ThumbCandidate, half_width: float, *,
              target: float = 2e-4, iterations: int = 8) -> ThumbCandidate:  # fmt: skip
    """The candidate with its pitch moved within ``+- half_width`` (rad) so that the palm
    just touches the object (gap in ``[0, 2 target]``), or ``c`` unchanged when no pitch of
    the interval can (the gap at its centre exceeds what the rotation can change, see
    :func:`palm_reach`) or the gap has the same sign at both ends."""

    def gap(pitch):
        T, q = thumb_candidate(hand, pad, labels, replace(c, pitch=pitch))
        return palm_gap(hand, obj, T, q) - target

    g_c = gap(c.pitch)
    q = thumb_posture(hand, c.flexion, c.spread)
    if abs(g_c) > palm_reach(hand, pad, q) * half_width:
        return c
    lo, hi = c.pitch - half_width, c.pitch + half_width
    g_lo, g_hi = gap(lo), gap(hi)
    if g_lo * g_hi > 0:
        return c
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        g_mid = gap(mid)
        if g_mid * g_lo > 0:
            lo, g_lo = mid, g_mid
        else:
            hi = mid
    return replace(c, pitch=float(hi if g_lo < 0 else lo))


def score_key(e: Evaluation) -> tuple:
    """Sort key, larger = better: scored, then coverage (if any), then the smaller k_min
    (the grasp covers the whole task with less force), then epsilon."""
    if not e.scored:
        return (0, -np.inf, -np.inf, -np.inf)
    cov = e.coverage if np.isfinite(e.coverage) else -np.inf
    k_min = -e.k_min if np.isfinite(e.k_min) else -np.inf
    return (1, cov, k_min, e.epsilon)


def _evaluate(evaluator: Evaluator, pad, labels, cands: Iterable[ThumbCandidate], progress,
              half_width: float = 0.0):  # fmt: skip
    out = []
    snap = evaluator.needs_palm and half_width > 0
    for c in cands:
        if snap:
            c = snap_palm(evaluator.hand, evaluator.obj, pad, labels, c, half_width)
        T, q = thumb_candidate(evaluator.hand, pad, labels, c)
        out.append(evaluator(T, q, **c.meta()))
        if progress is not None:
            progress(1)
    return out


def spread_stage(evaluator, labels, stage1, grid, top, progress=None) -> list[Evaluation]:
    """Second stage of sphere types: the spread for the ``top`` best (label, sign, pitch,
    flexion) of stage 1."""
    pad = thumb_pad(evaluator.hand)
    best = sorted((e for e in stage1 if e.scored), key=score_key, reverse=True)[:top]
    cands = [
        ThumbCandidate(e.meta["label"], e.meta["sign"], e.meta["pitch"], e.meta["flexion"], s)
        for e in best
        for s in grid.spreads()
    ]
    return _evaluate(evaluator, pad, labels, cands, progress)


def _signs(both_directions: bool) -> tuple:
    return (1, -1) if both_directions else (1,)


def grid_search(
    evaluator: Evaluator,
    labels,
    grid: SearchGrid,
    *,
    label_ids: Iterable[int] | None = None,
    both_directions: bool = True,
    search_spread: bool = False,
    spread_top: int = 5,
    stage1_only: bool = False,
    progress: Callable[[int], None] | None = None,
) -> list[Evaluation]:
    """Evaluate the full thumb grid of ``labels`` (a :class:`ThumbLabels`).

    Parameters
    ----------
    evaluator : Evaluator
    labels : ThumbLabels
    grid : SearchGrid
    label_ids : iterable of int, optional
        Which labels (default: all).
    both_directions : bool
        Also search the thumb pointing along ``-d`` (the label's axis is the constraint, its
        sign a convention).
    search_spread : bool
        Sphere types: run the second (spread) stage; otherwise the spread stays 0.
    spread_top : int
        Stage-1 candidates whose spread is searched.
    stage1_only : bool
        Sphere types: stop after stage 1 (at the nominal spread); run :func:`spread_stage` on
        the pooled results (how the parallel planner splits labels over processes).
    progress : callable, optional
        Called with the number of candidates done (e.g. ``tqdm.update``).

    Returns
    -------
    list of Evaluation
        In evaluation order.
    """
    pad = thumb_pad(evaluator.hand)
    ids = range(len(labels)) if label_ids is None else label_ids
    spread0 = grid.stage1_spread if search_spread else 0.0
    cands = [
        ThumbCandidate(int(i), s, float(p), float(f), spread0)
        for i in ids
        for s in _signs(both_directions)
        for p in grid.pitches()
        for f in grid.flexions()
    ]
    out = _evaluate(evaluator, pad, labels, cands, progress, grid.step / 2)
    if search_spread and not stage1_only:
        out += spread_stage(evaluator, labels, out, grid, spread_top, progress)
    return out


def coarse_to_fine(
    evaluator: Evaluator,
    labels,
    grid: SearchGrid,
    *,
    label_ids: Iterable[int] | None = None,
    both_directions: bool = True,
    search_spread: bool = False,
    coarse: int = 3,
    refine_top: int = 8,
    max_rounds: int = 6,
    spread_top: int = 5,
    progress: Callable[[int], None] | None = None,
) -> list[Evaluation]:
    """Coarse grid (``coarse`` x the step) over all labels, then rounds of the fine grid within
    +- ``coarse`` steps of the ``refine_top`` best candidates so far, until the best set stops
    changing (at most ``max_rounds``); other parameters as :func:`grid_search`."""
    pad = thumb_pad(evaluator.hand)
    ids = list(range(len(labels)) if label_ids is None else label_ids)
    spread0 = grid.stage1_spread if search_spread else 0.0
    pitches, flexions = grid.pitches(), grid.flexions()
    coarse_p, coarse_f = pitches[::coarse], flexions[::coarse]
    cands = [
        ThumbCandidate(i, s, float(p), float(f), spread0)
        for i in ids
        for s in _signs(both_directions)
        for p in coarse_p
        for f in coarse_f
    ]
    out = _evaluate(evaluator, pad, labels, cands, progress, coarse * grid.step / 2)
    seen = {(c.label, c.sign, c.pitch, c.flexion) for c in cands}
    step_f = grid.flexion_step or grid.step
    top_keys = None
    for _ in range(max_rounds):  # refine around the current best until they stop changing
        best = sorted((e for e in out if e.scored), key=score_key, reverse=True)[:refine_top]
        keys = [(e.meta["label"], e.meta["sign"], e.meta["pitch"], e.meta["flexion"]) for e in best]
        if keys == top_keys:
            break
        top_keys = keys
        fine = []
        for label, sign, pitch, flexion in keys:
            near_p = pitches[np.abs(pitches - pitch) <= coarse * grid.step * (1 - 1e-9)]
            near_f = flexions[np.abs(flexions - flexion) <= coarse * step_f * (1 - 1e-9)]
            for p in near_p:
                for f in near_f:
                    key = (label, sign, float(p), float(f))
                    if key not in seen:
                        seen.add(key)
                        fine.append(ThumbCandidate(*key, spread0))
        if not fine:
            break
        out += _evaluate(evaluator, pad, labels, fine, progress, grid.step / 2)
    if search_spread:
        out += spread_stage(evaluator, labels, out, grid, spread_top, progress)
    return out
