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
  grasps at a fraction of the evaluations (measured by ``benchmark_planner``). When the coarse
  pass and its refinement find no force closure it *widens* instead of giving up: it refines
  around the nearest misses (:func:`closure_residual`), then falls back to the rest of the
  full grid, nearest misses first (see :func:`coarse_to_fine`).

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
    "WIDENING_PHASES",
    "ThumbCandidate",
    "closure_residual",
    "coarse_to_fine",
    "grid_search",
    "more_label_batches",
    "palm_gap",
    "palm_reach",
    "score_key",
    "search_summary",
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
              half_width: float = 0.0, phase: str = "grid"):  # fmt: skip
    out = []
    snap = evaluator.needs_palm and half_width > 0
    for c in cands:
        if snap:
            c = snap_palm(evaluator.hand, evaluator.obj, pad, labels, c, half_width)
        T, q = thumb_candidate(evaluator.hand, pad, labels, c)
        out.append(evaluator(T, q, **c.meta(), phase=phase))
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
    return _evaluate(evaluator, pad, labels, cands, progress, phase="spread")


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


def _cell(e: Evaluation) -> tuple:
    """``(label, sign, pitch, flexion)`` of an evaluation (the pitch after the palm snap,
    within its grid cell)."""
    m = e.meta
    return (m["label"], m["sign"], m["pitch"], m["flexion"])


def _found(out: list[Evaluation]) -> bool:
    return any(e.scored and e.force_closure for e in out)


def closure_residual(e: Evaluation, evaluator: Evaluator) -> tuple[int, float]:
    """How far a candidate without a force-closure score is from one (smaller = nearer).

    A ``(tier, value)`` pair, compared lexicographically, because the misses have no common
    unit:

    0. scored but not force closure: ``-epsilon`` (the L1 epsilon is the signed distance of the
       origin from the boundary of the wrench-space hull, negative when outside; its negative
       is how far the hull is from containing the origin, in units of the unit-force wrench);
    1. ``palm_required`` (a power type whose palm does not touch): the palm's gap to the object
       (m, :func:`palm_gap`). Every other contact rule is met, so a small gap is a grasp that a
       small change of pitch or flexion turns into a power grasp; the gap is a distance query,
       it costs no evaluation;
    2. ``palm_forbidden`` / ``degenerate`` (the wrong contacts, or too few for a wrench space):
       ``-(number of contacts)``;
    3. anything else (``initial_collision``, ``no_contact``, ``support_collision``): ``inf``,
       never refined around (nothing measured says which way is nearer).
    """
    if e.scored:
        return (0, -e.epsilon) if not e.force_closure else (-1, -e.epsilon)
    if e.rejected == "palm_required":
        return (1, palm_gap(evaluator.hand, evaluator.obj, e.T_object_wrist, e.q))
    if e.rejected in ("palm_forbidden", "degenerate"):
        return (2, -float(len(e.contacts)))
    return (3, np.inf)


class _Lattice:
    """The fine grid of one coarse-to-fine search and which of its cells were evaluated."""

    def __init__(self, grid: SearchGrid, coarse: int, spread0: float):
        self.pitches, self.flexions = grid.pitches(), grid.flexions()
        self.step_p, self.step_f = grid.step, grid.flexion_step or grid.step
        self.coarse, self.spread0 = coarse, spread0
        self.seen: set = set()

    def take(self, keys) -> list[ThumbCandidate]:
        """Candidates of the cells in ``keys`` not evaluated yet (marked as seen)."""
        out = []
        for key in keys:
            if key not in self.seen:
                self.seen.add(key)
                out.append(ThumbCandidate(*key, self.spread0))
        return out

    def around(self, keys) -> list[ThumbCandidate]:
        """New cells within +- ``coarse`` fine steps of each cell of ``keys``."""
        k = self.coarse * (1 - 1e-9)
        cells = []
        for label, sign, pitch, flexion in keys:
            near_p = self.pitches[np.abs(self.pitches - pitch) <= k * self.step_p]
            near_f = self.flexions[np.abs(self.flexions - flexion) <= k * self.step_f]
            cells += [(label, sign, float(p), float(f)) for p in near_p for f in near_f]
        return self.take(cells)

    def parent(self, key) -> tuple:
        """The coarse cell nearest to a fine cell."""
        label, sign, pitch, flexion = key
        cp, cf = self.pitches[:: self.coarse], self.flexions[:: self.coarse]
        return (label, sign, float(cp[np.argmin(np.abs(cp - pitch))]),
                float(cf[np.argmin(np.abs(cf - flexion))]))  # fmt: skip


class _Run:
    """Evaluates candidates of one search, tagging each with its phase."""

    def __init__(self, evaluator, labels, progress):
        self.evaluator, self.labels, self.progress = evaluator, labels, progress
        self.pad = thumb_pad(evaluator.hand)

    def __call__(self, cands, half_width: float, phase: str) -> list[Evaluation]:
        return _evaluate(self.evaluator, self.pad, self.labels, cands, self.progress,
                         half_width, phase)  # fmt: skip


def _refine(run: _Run, lattice: _Lattice, out: list, key, top: int, rounds: int, phase: str,
            stop=None) -> list[Evaluation]:  # fmt: skip
    """Rounds of the fine neighbourhood of the ``top`` best evaluations by ``key`` (smaller =
    better; ``None`` = not eligible) until that set stops changing, nothing new is left or
    ``stop(new)`` is true."""
    new, top_cells = [], None
    half = lattice.step_p / 2
    if top < 1:
        return new
    for _ in range(rounds):
        ranked = sorted((k, i) for i, e in enumerate(out + new) if (k := key(e)) is not None)
        pool = out + new
        cells = []
        for _, i in ranked:
            c = _cell(pool[i])
            if c not in cells:
                cells.append(c)
            if len(cells) == top:
                break
        if not cells or cells == top_cells:
            break
        top_cells = cells
        fine = lattice.around(cells)
        if not fine:
            break
        got = run(fine, half, phase)
        new += got
        if stop is not None and stop(got):
            break
    return new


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
    widen: bool = True,
    more_labels: Iterable[Iterable[int]] = (),
    widen_budget: float | None = None,
    widen_chunk: int = 64,
    progress: Callable[[int], None] | None = None,
) -> list[Evaluation]:
    """Coarse grid (``coarse`` x the step) over all labels, then rounds of the fine grid within
    +- ``coarse`` steps of the ``refine_top`` best candidates so far, until the best set stops
    changing (at most ``max_rounds``); other parameters as :func:`grid_search`.

    Widening (``widen``): when that finds no scored force-closure candidate, the search does
    not give up. In order, until one phase finds force closure:

    1. ``near_miss``: rounds of the fine neighbourhood of the ``refine_top`` nearest misses by
       :func:`closure_residual` (scored but not force closure by ``-epsilon``, then power
       candidates whose palm missed by the palm gap, then wrong or too few contacts), until
       the set of nearest misses stops changing;
    2. ``more_labels``: for each batch of label ids of ``more_labels`` (labels the caller left
       out, e.g. beyond ``max_labels``), its coarse pass, then refinement and ``near_miss``
       rounds as above;
    3. ``grid_fallback``: the remaining cells of the full fine grid of every label tried, in
       chunks of ``widen_chunk`` ordered by the residual of their nearest coarse cell, until a
       chunk finds force closure or ``widen_budget`` evaluations are spent (default: as many
       as the first coarse pass; ``math.inf`` = the whole grid; 0 = no grid phase);

    and once force closure is found the usual refinement runs around the best scored
    candidates. Each evaluation's ``meta["phase"]`` says what produced it (``coarse``,
    ``refine``, ``near_miss``, ``more_labels``, ``grid_fallback``, ``spread``;
    :func:`grid_search` tags its candidates ``grid``). Every candidate is one
    evaluation; the residual's distance queries cost none. A search whose coarse pass and
    refinement find force closure is exactly the unwidened one.
    """
    ids = list(range(len(labels)) if label_ids is None else label_ids)
    spread0 = grid.stage1_spread if search_spread else 0.0
    s = _Search(_Run(evaluator, labels, progress), _Lattice(grid, coarse, spread0),
                _signs(both_directions), refine_top, max_rounds)  # fmt: skip
    s.coarse_pass(ids, "coarse")
    n_coarse = len(s.out)
    s.refine()
    if widen and not s.found:
        s.near_miss()
        for batch in more_labels:
            if s.found:
                break
            s.coarse_pass(list(batch), "more_labels")
            s.refine()
            if not s.found:
                s.near_miss()
        if not s.found:
            s.grid_fallback(n_coarse if widen_budget is None else widen_budget, widen_chunk)
        if s.found:
            s.refine()
    out = s.out
    if search_spread:
        out += spread_stage(evaluator, labels, out, grid, spread_top, progress)
    return out


class _Search:
    """The state of one :func:`coarse_to_fine` search: its evaluations so far, the lattice of
    evaluated cells, the labels tried and the residuals computed."""

    def __init__(self, run: _Run, lattice: _Lattice, signs, top: int, rounds: int):
        self.run, self.lattice, self.signs = run, lattice, signs
        self.top, self.rounds = top, rounds
        self.out: list[Evaluation] = []
        self.ids: list[int] = []
        self._residual: dict[int, tuple] = {}

    @property
    def found(self) -> bool:
        return _found(self.out)

    def coarse_pass(self, ids: list[int], phase: str) -> None:
        lat = self.lattice
        self.ids += [i for i in ids if i not in self.ids]
        ps, fs = lat.pitches[:: lat.coarse], lat.flexions[:: lat.coarse]
        cells = [
            (i, s, float(p), float(f)) for i in ids for s in self.signs for p in ps for f in fs
        ]
        self.out += self.run(lat.take(cells), lat.coarse * lat.step_p / 2, phase)

    def refine(self) -> None:
        def by_score(e):
            return tuple(-x for x in score_key(e)) if e.scored else None

        self.out += _refine(self.run, self.lattice, self.out, by_score, self.top, self.rounds,
                            "refine")  # fmt: skip

    def residual(self, e: Evaluation) -> tuple:
        if id(e) not in self._residual:
            self._residual[id(e)] = closure_residual(e, self.run.evaluator)
        return self._residual[id(e)]

    def near_miss(self) -> None:
        def key(e):
            r = self.residual(e)
            return None if r[0] >= 3 else r

        self.out += _refine(self.run, self.lattice, self.out, key, self.top, self.rounds,
                            "near_miss", stop=_found)  # fmt: skip

    def grid_fallback(self, budget: float, chunk: int) -> None:
        lat = self.lattice
        parent_rank: dict[tuple, tuple] = {}
        for e in self.out:  # the best residual seen in each coarse cell (refined ones included)
            c = lat.parent(_cell(e))
            parent_rank[c] = min(parent_rank.get(c, (9, np.inf)), self.residual(e))
        rest = [(i, s, float(p), float(f)) for i in self.ids for s in self.signs
                for p in lat.pitches for f in lat.flexions]  # fmt: skip
        rest = [c for c in rest if c not in lat.seen]
        rest.sort(key=lambda c: parent_rank.get(lat.parent(c), (9, np.inf)))
        spent = 0
        for k in range(0, len(rest), chunk):
            n = int(min(chunk, budget - spent))
            if n <= 0:
                break
            got = self.run(lat.take(rest[k : k + n]), lat.step_p / 2, "grid_fallback")
            self.out += got
            spent += len(got)
            if _found(got):
                break


def more_label_batches(labels, chosen: Iterable[int], size: int) -> list[list[int]]:
    """The labels not in ``chosen`` in batches of ``size``, for the ``more_labels`` widening of
    :func:`coarse_to_fine`: farthest-point order on the label positions (each next label is
    the one farthest from every label chosen or ordered so far), so each batch covers the parts
    of the surface the search has not tried yet. Deterministic."""
    P = np.asarray(labels.positions, float)
    tried = list(dict.fromkeys(int(i) for i in chosen))
    rest = [i for i in range(len(P)) if i not in set(tried)]
    if not rest or size < 1:
        return []
    if tried:
        d = np.min(np.linalg.norm(P[rest][:, None] - P[tried][None], axis=2), axis=1)
    else:
        d = np.full(len(rest), np.inf)
    order = []
    while rest:
        k = int(np.argmax(d))
        order.append(rest.pop(k))
        d = np.delete(d, k)
        if rest:
            d = np.minimum(d, np.linalg.norm(P[rest] - P[order[-1]], axis=1))
    return [order[i : i + size] for i in range(0, len(order), size)]


#: Phases of a widened :func:`coarse_to_fine` search, in the order they run.
WIDENING_PHASES = ("near_miss", "more_labels", "grid_fallback")


def search_summary(evals: list[Evaluation]) -> dict:
    """What a thumb search spent and found, with and without its widening.

    Returns
    -------
    dict
        ``evaluations`` (all), ``found`` (a scored force-closure candidate), ``first_found``
        (evaluations until the first one, -1 if none), ``best_epsilon`` (NaN if none),
        ``phases`` (evaluations per ``meta["phase"]``), and ``unwidened_evaluations`` /
        ``unwidened_found``: the same for the search without widening, which is the prefix of
        the evaluations before the first widening phase (widening only starts after the
        unwidened search ended without force closure; sphere types' spread stage aside).
    """
    phases: dict[str, int] = {}
    for e in evals:
        p = e.meta.get("phase", "")
        phases[p] = phases.get(p, 0) + 1
    fc = [k for k, e in enumerate(evals) if e.scored and e.force_closure]
    start = next(
        (k for k, e in enumerate(evals) if e.meta.get("phase") in WIDENING_PHASES), len(evals)
    )
    return dict(
        evaluations=len(evals),
        found=bool(fc),
        first_found=fc[0] + 1 if fc else -1,
        best_epsilon=max((evals[k].epsilon for k in fc), default=float("nan")),
        phases=phases,
        unwidened_evaluations=start,
        unwidened_found=bool(fc) and fc[0] < start,
    )
