"""Cross-validation protocols and their scores (dissertation 6.4.1, Table 2, Fig. 43).

Protocols (:data:`PROTOCOLS`):

``known_objects``
    Leave one trajectory out: every recording is tested by a model trained on all others
    (the dissertation's protocol for known objects; N folds).
``known_objects_kfold``
    Stratified 10-fold over trajectories: the same question (objects and users are known)
    with 10 fits instead of N; the default of the quick sweep.
``unknown_objects``
    Leave one object out: all recordings of one object are tested by a model trained on the
    other objects.
``unknown_users``
    Leave one subject out.
``unknown_sessions``
    Leave one session out (recordings that carry a session).
``repeated_kfold``
    Repeated stratified k-fold (5 x 2) for quick runs.

Scores are overall and per grasp type, with Wilson score intervals (95 %). Each trajectory is
tested once per repeat; for repeated protocols the interval counts each trajectory once
(``n`` = number of distinct trajectories), so repeats never narrow it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from joblib import Parallel, delayed
from scipy.stats import norm
from sklearn.base import clone
from sklearn.model_selection import LeaveOneGroupOut, RepeatedStratifiedKFold

from taskgrasp.recognition.trajectories import TrajectorySet

__all__ = [
    "PROTOCOLS",
    "CVResult",
    "Protocol",
    "check_no_leakage",
    "evaluate",
    "wilson_interval",
]


def wilson_interval(k: float, n: float, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion ``k / n``.

    Returns ``(nan, nan)`` when ``n == 0`` (no test: no score).
    """
    if n <= 0:
        return float("nan"), float("nan")
    z = float(norm.ppf(0.5 + confidence / 2.0))
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return float(max(0.0, centre - half)), float(min(1.0, centre + half))


@dataclass(frozen=True)
class Protocol:
    """A cross-validation protocol.

    Parameters
    ----------
    name : str
    kind : {"leave_one_group_out", "repeated_stratified_kfold"}
    group_by : {"trajectory", "object", "subject", "session"} or None
        The group held out by ``leave_one_group_out``.
    n_splits, n_repeats : int
        For ``repeated_stratified_kfold``.
    description : str
    """

    name: str
    kind: str
    group_by: str | None = None
    n_splits: int = 10
    n_repeats: int = 1
    description: str = ""

    def __post_init__(self) -> None:
        if self.kind not in ("leave_one_group_out", "repeated_stratified_kfold"):
            raise ValueError(
                f"Protocol {self.name!r}: kind must be 'leave_one_group_out' or "
                f"'repeated_stratified_kfold'; got {self.kind!r}."
            )
        if self.kind == "leave_one_group_out" and self.group_by is None:
            raise ValueError(f"Protocol {self.name!r}: leave_one_group_out needs group_by.")

    def splits(
        self, tset: TrajectorySet, rng: np.random.Generator
    ) -> list[tuple[np.ndarray, np.ndarray]]:
        """Train/test index pairs over the trajectories of ``tset``.

        ``rng`` seeds the shuffling of the k-fold protocols (leave-one-group-out draws nothing).
        """
        index = np.arange(len(tset))
        if self.kind == "leave_one_group_out":
            groups = tset.groups(self.group_by)
            if len(np.unique(groups)) < 2:
                raise ValueError(
                    f"protocol {self.name!r} holds out one {self.group_by} at a time, but the "
                    f"data have only {len(np.unique(groups))} {self.group_by}(s)."
                )
            return list(LeaveOneGroupOut().split(index, tset.y, groups))
        seed = int(rng.integers(0, 2**31 - 1))
        splitter = RepeatedStratifiedKFold(
            n_splits=self.n_splits, n_repeats=self.n_repeats, random_state=seed
        )
        return list(splitter.split(index, tset.y))


#: The protocols by name.
PROTOCOLS: dict[str, Protocol] = {
    "known_objects": Protocol(
        "known_objects",
        "leave_one_group_out",
        "trajectory",
        description="leave one trajectory out (dissertation's known objects)",
    ),
    "known_objects_kfold": Protocol(
        "known_objects_kfold",
        "repeated_stratified_kfold",
        n_splits=10,
        n_repeats=1,
        description="stratified 10-fold over trajectories (known objects, quick)",
    ),
    "unknown_objects": Protocol(
        "unknown_objects", "leave_one_group_out", "object", description="leave one object out"
    ),
    "unknown_users": Protocol(
        "unknown_users", "leave_one_group_out", "subject", description="leave one subject out"
    ),
    "unknown_sessions": Protocol(
        "unknown_sessions", "leave_one_group_out", "session", description="leave one session out"
    ),
    "repeated_kfold": Protocol(
        "repeated_kfold",
        "repeated_stratified_kfold",
        n_splits=5,
        n_repeats=2,
        description="repeated stratified 5-fold x 2",
    ),
}


def check_no_leakage(
    tset: TrajectorySet, protocol: Protocol, splits: list[tuple[np.ndarray, np.ndarray]]
) -> None:
    """Raise AssertionError if a split shares a trajectory (or the held-out group) with training.

    Every split must have disjoint train and test trajectories; for leave-one-group-out the
    test set must be exactly one group, absent from training.
    """
    for fold, (train, test) in enumerate(splits):
        shared = np.intersect1d(tset.trajectory_ids[train], tset.trajectory_ids[test])
        if shared.size:
            raise AssertionError(f"{protocol.name} fold {fold}: trajectories {shared[:5]} leak.")
        if protocol.kind == "leave_one_group_out":
            groups = tset.groups(protocol.group_by)
            held = np.unique(groups[test])
            if held.size != 1 or np.isin(held, groups[train]).any():
                raise AssertionError(
                    f"{protocol.name} fold {fold}: held-out {protocol.group_by} {held} also in "
                    "training (or more than one held out)."
                )


@dataclass
class CVResult:
    """Predictions of one method under one protocol, and their scores.

    Attributes
    ----------
    y_true, y_pred : numpy.ndarray, shape (M,)
        One entry per test prediction (M = N for leave-one-group-out).
    test_index : numpy.ndarray of int, shape (M,)
        Trajectory tested.
    fold : numpy.ndarray of int, shape (M,)
    splits : list of (train, test) index arrays
    classes : numpy.ndarray
        Label order of confusion matrices and per-type tables.
    dropped : pandas.DataFrame
        Channels the preprocessing dropped, per fold (``fold``, ``channel``, ``reason``);
        empty without preprocessing.
    estimators : list
        Fitted estimators per fold when ``keep_estimators`` was set, else empty.
    seconds : float
        Wall time of the evaluation.
    """

    protocol: str
    method: str
    y_true: np.ndarray
    y_pred: np.ndarray
    test_index: np.ndarray
    fold: np.ndarray
    splits: list
    classes: np.ndarray
    dropped: pd.DataFrame
    estimators: list = field(default_factory=list)
    seconds: float = float("nan")

    @property
    def n_unique(self) -> int:
        return int(len(np.unique(self.test_index)))

    def accuracy(self) -> dict[str, float]:
        """``accuracy``, ``ci_low``, ``ci_high`` (Wilson 95 %), ``n`` (trajectories tested)."""
        acc = float(np.mean(self.y_true == self.y_pred)) if len(self.y_true) else float("nan")
        n = self.n_unique
        lo, hi = wilson_interval(acc * n, n) if n else (float("nan"), float("nan"))
        return {"accuracy": acc, "ci_low": lo, "ci_high": hi, "n": n}

    def per_type(self) -> pd.DataFrame:
        """Recognition rate per true class, with Wilson 95 % intervals (index: class)."""
        rows = []
        repeats = len(self.y_true) / max(self.n_unique, 1)
        for label in self.classes:
            mask = self.y_true == label
            n_pred = int(mask.sum())
            rate = float(np.mean(self.y_pred[mask] == label)) if n_pred else float("nan")
            n = n_pred / repeats
            lo, hi = wilson_interval(rate * n, n) if n_pred else (float("nan"), float("nan"))
            rows.append({"class": label, "n": n, "rate": rate, "ci_low": lo, "ci_high": hi})
        return pd.DataFrame(rows).set_index("class")

    def confusion(self) -> pd.DataFrame:
        """Counts, rows = true class, columns = predicted class (``classes`` order)."""
        index = {c: i for i, c in enumerate(self.classes)}
        m = np.zeros((len(self.classes), len(self.classes)), dtype=int)
        for t, p in zip(self.y_true, self.y_pred, strict=True):
            m[index[t], index[p]] += 1
        return pd.DataFrame(m, index=pd.Index(self.classes, name="true"), columns=self.classes)


def _run_fold(estimator, tset: TrajectorySet, train, test, keep: bool):
    est = clone(estimator)
    est.fit(tset.X[train], tset.y[train])
    pred = est.predict(tset.X[test])
    dropped = None
    steps = getattr(est, "named_steps", {})
    if "prep" in steps:
        dropped = steps["prep"].dropped()
    return pred, dropped, (est if keep else None)


def evaluate(
    estimator,
    tset: TrajectorySet,
    protocol: Protocol,
    rng: np.random.Generator,
    method: str = "",
    n_jobs: int = 1,
    keep_estimators: bool = False,
    splits: list | None = None,
) -> CVResult:
    """Cross-validate an unfitted estimator (cloned per fold) on a trajectory set.

    Every fold fits a fresh clone on the training trajectories only (so preprocessing and LPP
    see training folds only) and predicts the held-out ones.

    Parameters
    ----------
    estimator : sklearn estimator over trajectory object arrays
    tset : TrajectorySet
    protocol : Protocol
    rng : numpy.random.Generator
        Seeds the k-fold shuffles.
    method : str
        Name recorded in the result.
    n_jobs : int
        Folds in parallel (joblib processes).
    keep_estimators : bool
        Keep the fitted estimator of every fold (for inspection and tests).
    splits : list of (train, test), optional
        Precomputed splits (e.g. shared by several methods); default ``protocol.splits``.
    """
    start = time.perf_counter()
    if splits is None:
        splits = protocol.splits(tset, rng)
    check_no_leakage(tset, protocol, splits)
    outputs = Parallel(n_jobs=n_jobs)(
        delayed(_run_fold)(estimator, tset, train, test, keep_estimators) for train, test in splits
    )
    preds, tests, folds, dropped = [], [], [], []
    for i, ((_, test), (pred, drop, _est)) in enumerate(zip(splits, outputs, strict=True)):
        preds.append(np.asarray(pred))
        tests.append(test)
        folds.append(np.full(len(test), i))
        if drop is not None and len(drop):
            dropped.append(drop.assign(fold=i))
    test_index = np.concatenate(tests)
    return CVResult(
        protocol=protocol.name,
        method=method,
        y_true=tset.y[test_index],
        y_pred=np.concatenate(preds),
        test_index=test_index,
        fold=np.concatenate(folds),
        splits=splits,
        classes=np.unique(tset.y),
        dropped=(
            pd.concat(dropped, ignore_index=True)
            if dropped
            else pd.DataFrame(columns=["channel", "reason", "fold"])
        ),
        estimators=[o[2] for o in outputs] if keep_estimators else [],
        seconds=time.perf_counter() - start,
    )
