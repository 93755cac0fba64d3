"""Re-scoring the planner's finalists with a finer friction cone (issue #13 item 6).

The planner scores every candidate with 8-edge friction pyramids (dissertation 6.4.2). The
pyramid is inscribed in the circular cone and its orientation about the normal is arbitrary,
which moves epsilon by a few per cent: as much as the gap between some candidates. Scoring all
candidates with a finer pyramid costs ~5x (16 edges) to ~200x (32 edges) more hull time, so
:func:`rescore_finalists` re-scores only the best few by the planner's own ranking and ranks
them again.

With ``m`` a multiple of the planner's pyramid and the same ``phase`` the finer pyramid contains
the coarser one at every contact, so every re-scored GWS contains the planner's: epsilon, volume
and Q(G, k0) can only grow and k_min only shrink. A finalist therefore never falls below a
non-finalist it beat, and the re-ranked finalists followed by the other candidates in the
planner's order is a consistent ranking.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .evaluate import Evaluation, TaskWrenches, score_contacts
from .select import rank as rank_grasps
from .thumb import PlanningInputError

__all__ = ["FINALIST_RANKINGS", "rank_changes", "rescore", "rescore_finalists"]

#: Rankings :func:`rescore_finalists` can redo (the others need the motion effort).
FINALIST_RANKINGS = ("epsilon", "coverage")


def rescore(
    evaluation: Evaluation,
    char_length: float,
    *,
    m: int = 16,
    mu: float = 0.9,
    task: TaskWrenches | None = None,
    phase: float = 0.0,
) -> Evaluation:
    """A copy of one scored evaluation with its scores recomputed on another friction cone.

    Parameters
    ----------
    evaluation : Evaluation
        A scored candidate (``rejected is None``); it is not modified.
    char_length : float
        Torque scale of the wrenches, m (the object's ``characteristic_length``, as the
        :class:`~taskgrasp.planning.evaluate.Evaluator` uses).
    m : int
        Friction-pyramid edges per contact, >= 3.
    mu : float
        Coulomb friction coefficient.
    task : TaskWrenches, optional
        Recomputes the coverage ``Q(G, k0)`` and ``k_min`` (NaN without a task, as the
        Evaluator does).
    phase : float
        Pyramid orientation about each normal, rad (:mod:`taskgrasp.wrench.cones`).

    Returns
    -------
    Evaluation
        A new object: same pose, joints and contacts; ``epsilon``, ``volume``,
        ``force_closure``, ``coverage``, ``k_min`` of the new cone; ``meta["cone"]`` records
        ``m``, ``mu``, ``phase`` and the scores it had before (``epsilon_before``,
        ``coverage_before``, ``k_min_before``). ``rejected="degenerate"`` if the new GWS is
        degenerate (scores NaN).
    """
    if not evaluation.scored:
        raise PlanningInputError(
            f"rescore: evaluation {evaluation.index} was rejected ({evaluation.rejected}) and "
            "has no score; pass scored candidates only (e.scored and e.force_closure)."
        )
    cone = dict(m=int(m), mu=float(mu), phase=float(phase), epsilon_before=evaluation.epsilon,
                coverage_before=evaluation.coverage, k_min_before=evaluation.k_min)  # fmt: skip
    meta = {**evaluation.meta, "cone": cone}
    nan = float("nan")
    fresh = dataclasses.replace(evaluation, epsilon=nan, volume=nan, coverage=nan, k_min=nan,
                                force_closure=False, meta=meta)  # fmt: skip
    return score_contacts(fresh, char_length, task, mu=mu, m=m, phase=phase)


def rescore_finalists(
    evaluations,
    obj,
    *,
    top: int = 10,
    m: int = 16,
    mu: float = 0.9,
    task: TaskWrenches | None = None,
    rank: str | None = None,
    phase: float = 0.0,
) -> list[Evaluation]:
    """The ``top`` best force-closure candidates, re-scored with a finer cone and re-ranked.

    Parameters
    ----------
    evaluations : list of Evaluation
        The planner's candidates (e.g. ``PlanResult.evaluations``); only the scored
        force-closure ones are ranked, as :func:`taskgrasp.planning.plan` ranks. Not modified.
    obj : ObjectModel
        The planned object (its ``characteristic_length`` scales the torques).
    top : int
        Finalists taken by the planner's own ranking (``rank``) of the given scores.
    m, mu, phase
        Friction cone of the re-scoring (:func:`rescore`).
    task : TaskWrenches, optional
        The plan's task wrenches (``PlanResult.task_wrenches``); required by
        ``rank="coverage"``.
    rank : {"epsilon", "coverage"}, optional
        Ranking used both to pick and to re-rank the finalists (default: coverage with a
        task, else epsilon; :func:`taskgrasp.planning.select.rank`).

    Returns
    -------
    list of Evaluation
        ``min(top, n_force_closure)`` new evaluations (:func:`rescore`), best first under the
        finer cone; ``meta["cone"]["rank_before"]`` is each one's place in the planner's
        ranking. Finalists that lose force closure (possible only when ``m`` is not a multiple
        of the planner's pyramid or the phase differs) follow the others, in their order.
    """
    rank = rank or ("coverage" if task is not None else "epsilon")
    if rank not in FINALIST_RANKINGS:
        raise PlanningInputError(
            f"rescore_finalists: rank={rank!r} cannot be redone here; expected one of "
            f"{', '.join(FINALIST_RANKINGS)} (weighted/serial need the motion effort)."
        )
    if rank == "coverage" and task is None:
        raise PlanningInputError("rescore_finalists: rank='coverage' needs task=TaskWrenches")
    if int(top) < 1:
        raise PlanningInputError(f"rescore_finalists: top must be >= 1; found {top}")
    char_length = getattr(obj, "characteristic_length", None)
    if char_length is None:
        raise PlanningInputError(
            f"rescore_finalists: obj must be an ObjectModel (with characteristic_length); "
            f"found {type(obj).__name__}"
        )
    good = [e for e in evaluations if e.scored and e.force_closure]
    if not good:
        return []
    finalists = [good[i] for i in rank_grasps(good, rank)[: int(top)]]
    new = []
    for place, e in enumerate(finalists):
        r = rescore(e, char_length, m=m, mu=mu, task=task, phase=phase)
        r.meta["cone"]["rank_before"] = place
        new.append(r)
    closed = [e for e in new if e.scored and e.force_closure]
    lost = [e for e in new if not (e.scored and e.force_closure)]
    order = rank_grasps(closed, rank) if closed else []
    return [closed[i] for i in order] + lost


def rank_changes(finalists: list[Evaluation]) -> np.ndarray:
    """Planner places (``meta["cone"]["rank_before"]``) of re-ranked finalists, best first:
    ``arange(len)`` when the finer cone changed nothing."""
    return np.array([e.meta["cone"]["rank_before"] for e in finalists], int)
