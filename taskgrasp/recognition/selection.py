"""Model selection over the recognition pipeline's choices, with nested cross-validation.

A *candidate* is a named point of the sweep: a method of
:data:`~taskgrasp.recognition.classifiers.METHODS` and its parameters (preprocessing on/off,
LPP on/off and its dimension, the graph's k and t, Hausdorff vs mean distance, raw vs projected
space). Nested CV: for each outer fold, every candidate is scored by an inner cross-validation
on the outer training trajectories only (grouped like the outer protocol, so an inner test
object is never in its inner training); the best is refitted on the outer training set and
scored on the outer test fold. The nested score is therefore never tuned on its own test data.
Every candidate's plain (outer) score is reported beside it, so the dissertation's
configuration, one named candidate, is always shown.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from joblib import Parallel, delayed
from sklearn.base import clone
from sklearn.model_selection import GroupKFold, StratifiedKFold

from taskgrasp.recognition.classifiers import build_method
from taskgrasp.recognition.protocols import Protocol, wilson_interval
from taskgrasp.recognition.trajectories import TrajectorySet

__all__ = ["Candidate", "NestedCVResult", "nested_cv"]


@dataclass(frozen=True)
class Candidate:
    """One point of the sweep: ``name``, ``method`` (a METHODS key) and its ``params``."""

    name: str
    method: str
    params: dict

    def build(self):
        return build_method(self.method, **self.params)


@dataclass
class NestedCVResult:
    """Outcome of :func:`nested_cv`.

    Attributes
    ----------
    folds : pandas.DataFrame
        Per outer fold: ``fold``, ``chosen`` candidate, its ``inner_score``, ``outer_correct``,
        ``outer_n``.
    candidates : pandas.DataFrame
        Per candidate: plain outer accuracy with Wilson 95 % interval, mean inner score, and
        how often it was chosen.
    nested_accuracy : float
    nested_ci : (float, float)
    """

    folds: pd.DataFrame
    candidates: pd.DataFrame
    nested_accuracy: float
    nested_ci: tuple[float, float]


def _inner_splits(tset: TrajectorySet, group_by: str | None, n_splits: int, seed: int):
    """Inner folds: grouped like the outer protocol; stratified when one group is left.

    A directional outer fold trains on one session, so its inner folds cannot hold a session
    out: they are stratified over its recordings (at most as many folds as the smallest
    class has recordings, at least 2).
    """
    index = np.arange(len(tset))
    groups = None if group_by in (None, "trajectory") else tset.groups(group_by)
    if groups is None or len(np.unique(groups)) < 2:
        smallest = int(np.unique(tset.y, return_counts=True)[1].min())
        n = max(2, min(n_splits, smallest))
        return list(StratifiedKFold(n, shuffle=True, random_state=seed).split(index, tset.y))
    n = min(n_splits, len(np.unique(groups)))
    return list(GroupKFold(n_splits=n).split(index, tset.y, groups))


def _score(estimator, tset: TrajectorySet, train, test) -> tuple[int, int]:
    """Correct predictions and tests of ``estimator`` fitted on ``train``; (0, n) when it
    cannot be fitted there (a candidate that cannot fit a fold scores nothing on it)."""
    try:
        est = clone(estimator).fit(tset.X[train], tset.y[train])
        return int(np.sum(est.predict(tset.X[test]) == tset.y[test])), len(test)
    except ValueError:
        return 0, len(test)


def _outer_fold(tset, candidates, train, test, group_by, inner_splits, inner_seed):
    """Inner scores of every candidate on ``train``, and each one's outer correct count."""
    inner_set = tset.subset(train)
    splits = _inner_splits(inner_set, group_by, inner_splits, inner_seed)
    scores, outer_correct = {}, {}
    for cand in candidates:
        est = cand.build()
        results = [_score(est, inner_set, a, b) for a, b in splits]
        scores[cand.name] = sum(r[0] for r in results) / sum(r[1] for r in results)
        # the candidate refitted on the whole outer training set, scored on the outer test
        outer_correct[cand.name], _ = _score(est, tset, train, test)
    return scores, outer_correct


def nested_cv(
    tset: TrajectorySet,
    candidates: list[Candidate],
    outer: Protocol,
    rng: np.random.Generator,
    inner_splits: int = 3,
    n_jobs: int = 1,
) -> NestedCVResult:
    """Nested cross-validation of ``candidates`` under the ``outer`` protocol.

    Parameters
    ----------
    tset : TrajectorySet
    candidates : list of Candidate
        Names must be unique.
    outer : Protocol
        Outer splits (e.g. leave one object out).
    rng : numpy.random.Generator
        Seeds the outer k-fold shuffle (if any) and the inner splits.
    inner_splits : int
        Inner folds, grouped by ``outer.group_by`` (GroupKFold) or stratified.
    n_jobs : int
        Outer folds in parallel (joblib processes).
    """
    names = [c.name for c in candidates]
    if len(set(names)) != len(names) or not names:
        raise ValueError(f"candidate names must be unique and non-empty; got {names}.")
    outer_splits = outer.splits(tset, rng)
    inner_seed = int(rng.integers(0, 2**31 - 1))
    outputs = Parallel(n_jobs=n_jobs)(
        delayed(_outer_fold)(
            tset, candidates, train, test, outer.group_by, inner_splits, inner_seed
        )  # fmt: skip
        for train, test in outer_splits
    )
    fold_rows = []
    plain = {c.name: [0, 0] for c in candidates}
    inner_scores = {c.name: [] for c in candidates}
    chosen_count = dict.fromkeys(names, 0)
    for f, ((_, test), (scores, outer_correct)) in enumerate(
        zip(outer_splits, outputs, strict=True)
    ):
        for name in names:
            inner_scores[name].append(scores[name])
            plain[name][0] += outer_correct[name]
            plain[name][1] += len(test)
        best = max(names, key=lambda k: (scores[k], -names.index(k)))  # first best on ties
        chosen_count[best] += 1
        fold_rows.append(
            {
                "fold": f,
                "chosen": best,
                "inner_score": scores[best],
                "outer_correct": outer_correct[best],
                "outer_n": len(test),
            }
        )
    folds = pd.DataFrame(fold_rows)
    total_correct, total_n = int(folds["outer_correct"].sum()), int(folds["outer_n"].sum())
    rows = []
    for cand in candidates:
        correct, n = plain[cand.name]
        lo, hi = wilson_interval(correct, n)
        rows.append(
            {
                "candidate": cand.name,
                "method": cand.method,
                "params": repr(cand.params),
                "outer_accuracy": correct / n,
                "ci_low": lo,
                "ci_high": hi,
                "mean_inner_score": float(np.mean(inner_scores[cand.name])),
                "times_chosen": chosen_count[cand.name],
            }
        )
    return NestedCVResult(
        folds=folds,
        candidates=pd.DataFrame(rows),
        nested_accuracy=total_correct / total_n,
        nested_ci=wilson_interval(total_correct, total_n),
    )
