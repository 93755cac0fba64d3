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
``session_transfer``
    Directional: train on all recordings of session A, test on all of session B, for every
    ordered pair (A, B) of sessions (2 sessions: 2 folds).
``repeated_kfold``
    Repeated stratified k-fold (5 x 2) for quick runs.

Every fold can be listed with the classes missing from its training part and the best
accuracy it allows (:func:`fold_table`): a test recording of a class the model never saw
cannot be recognised. :meth:`Protocol.label` names the protocol by the parameters it runs
with (a 5-fold x 3 run is called so, with its 15 folds).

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
    "CellNotEvaluable",
    "check_no_leakage",
    "evaluate",
    "fold_table",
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
    kind : {"leave_one_group_out", "directional", "repeated_stratified_kfold"}
        ``directional``: train on one group, test on another, every ordered pair.
    group_by : {"trajectory", "object", "subject", "session"} or None
        The group held out by ``leave_one_group_out`` (or paired by ``directional``).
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
        if self.kind not in KINDS:
            raise ValueError(
                f"Protocol {self.name!r}: kind must be one of {', '.join(KINDS)}; got "
                f"{self.kind!r}."
            )
        if self.kind in GROUPED and self.group_by is None:
            raise ValueError(f"Protocol {self.name!r}: {self.kind} needs group_by.")

    def label(self, n_folds: int | None = None) -> str:
        """What the protocol does, from its parameters (and the number of folds run)."""
        if self.kind == "leave_one_group_out":
            text = f"leave one {self.group_by} out"
        elif self.kind == "directional":
            text = f"train on one {self.group_by}, test on another (every ordered pair)"
        elif self.n_repeats == 1:
            text = f"stratified {self.n_splits}-fold"
        else:
            text = f"repeated stratified {self.n_splits}-fold x {self.n_repeats}"
        return text if n_folds is None else f"{text}, {n_folds} folds"

    def splits(
        self, tset: TrajectorySet, rng: np.random.Generator
    ) -> list[tuple[np.ndarray, np.ndarray]]:
        """Train/test index pairs over the trajectories of ``tset``.

        ``rng`` seeds the shuffling of the k-fold protocols (leave-one-group-out draws nothing).
        """
        index = np.arange(len(tset))
        if self.kind in GROUPED:
            groups = tset.groups(self.group_by)
            names = np.unique(groups)
            if len(names) < 2:
                raise ValueError(
                    f"protocol {self.name!r} holds out one {self.group_by} at a time, but the "
                    f"data have only {len(names)} {self.group_by}(s)."
                )
            if self.kind == "directional":
                return [
                    (index[groups == a], index[groups == b]) for a in names for b in names if a != b
                ]
            return list(LeaveOneGroupOut().split(index, tset.y, groups))
        seed = int(rng.integers(0, 2**31 - 1))
        splitter = RepeatedStratifiedKFold(
            n_splits=self.n_splits, n_repeats=self.n_repeats, random_state=seed
        )
        return list(splitter.split(index, tset.y))


#: Protocol kinds; the grouped ones need ``group_by``.
KINDS = ("leave_one_group_out", "directional", "repeated_stratified_kfold")
GROUPED = ("leave_one_group_out", "directional")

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
    "session_transfer": Protocol(
        "session_transfer",
        "directional",
        "session",
        description="train on one session, test on another (every ordered pair)",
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
    test set must be exactly one group, absent from training; for directional protocols
    train and test are one group each, different ones.
    """
    for fold, (train, test) in enumerate(splits):
        shared = np.intersect1d(tset.trajectory_ids[train], tset.trajectory_ids[test])
        if shared.size:
            raise AssertionError(f"{protocol.name} fold {fold}: trajectories {shared[:5]} leak.")
        if protocol.kind == "directional":
            groups = tset.groups(protocol.group_by)
            a, b = np.unique(groups[train]), np.unique(groups[test])
            if a.size != 1 or b.size != 1 or a[0] == b[0]:
                raise AssertionError(
                    f"{protocol.name} fold {fold}: trains on {protocol.group_by} {a} and tests "
                    f"on {b}; expected one each, different."
                )
        if protocol.kind == "leave_one_group_out":
            groups = tset.groups(protocol.group_by)
            held = np.unique(groups[test])
            if held.size != 1 or np.isin(held, groups[train]).any():
                raise AssertionError(
                    f"{protocol.name} fold {fold}: held-out {protocol.group_by} {held} also in "
                    "training (or more than one held out)."
                )


def _group_names(tset: TrajectorySet, protocol: Protocol, index: np.ndarray) -> str:
    if protocol.group_by in (None, "trajectory"):
        return f"{len(index)} recordings"
    names = np.unique(tset.groups(protocol.group_by)[index])
    return ", ".join(names) if len(names) <= 4 else f"{len(names)} {protocol.group_by}s"


def fold_table(
    tset: TrajectorySet, protocol: Protocol, splits: list[tuple[np.ndarray, np.ndarray]]
) -> pd.DataFrame:
    """Every fold: what it trains and tests on, the classes missing from training, the ceiling.

    A test recording whose class is absent from the training part cannot be recognised, so a
    fold allows at most ``max_accuracy = (n_test - n_test_unseen) / n_test``.

    Returns
    -------
    pandas.DataFrame
        Columns ``protocol``, ``fold``, ``train`` and ``test`` (groups), ``n_train``,
        ``n_test``, ``train_classes``, ``missing_classes`` (test classes not in training,
        ``;``-separated), ``n_test_unseen``, ``max_accuracy``. A last row ``fold = "all"``
        sums them (the ceiling of the protocol's overall accuracy).
    """
    rows = []
    for i, (train, test) in enumerate(splits):
        seen = np.unique(tset.y[train])
        missing = sorted(set(np.unique(tset.y[test])) - set(seen))
        unseen = int(np.isin(tset.y[test], missing).sum())
        rows.append(
            {
                "protocol": protocol.name,
                "fold": str(i),
                "train": _group_names(tset, protocol, train),
                "test": _group_names(tset, protocol, test),
                "n_train": len(train),
                "n_test": len(test),
                "train_classes": len(seen),
                "missing_classes": ";".join(missing),
                "n_test_unseen": unseen,
                "max_accuracy": (len(test) - unseen) / len(test) if len(test) else float("nan"),
            }
        )
    n_test = sum(r["n_test"] for r in rows)
    unseen = sum(r["n_test_unseen"] for r in rows)
    missing = sorted({c for r in rows for c in r["missing_classes"].split(";") if c})
    rows.append(
        {
            "protocol": protocol.name,
            "fold": "all",
            "train": "",
            "test": "",
            "n_train": sum(r["n_train"] for r in rows),
            "n_test": n_test,
            "train_classes": min((r["train_classes"] for r in rows), default=0),
            "missing_classes": ";".join(missing),
            "n_test_unseen": unseen,
            "max_accuracy": (n_test - unseen) / n_test if n_test else float("nan"),
        }
    )
    return pd.DataFrame(rows)


class CellNotEvaluable(ValueError):
    """A method cannot be fitted or applied on a fold of a protocol; the message says why."""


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
    notes : list of str
        What a step changed to fit a fold (e.g. an LDA dimension capped), ``"fold i: ..."``.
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
    notes: list = field(default_factory=list)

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
    """Fit a clone on ``train``, predict ``test``; (pred, dropped, est, notes, error)."""
    est = clone(estimator)
    try:
        est.fit(tset.X[train], tset.y[train])
        pred = est.predict(tset.X[test])
    except ValueError as err:  # e.g. a step that cannot fit this training part
        return None, None, None, [], f"{type(err).__name__}: {err}"
    steps = getattr(est, "named_steps", {})
    dropped = [steps[s].dropped() for s in ("prep", "screen") if s in steps]
    notes = sorted({step.note_ for step in steps.values() if getattr(step, "note_", "")})
    return pred, pd.concat(dropped) if dropped else None, (est if keep else None), notes, ""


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

    Raises
    ------
    CellNotEvaluable
        When the method cannot be fitted on a fold: names the protocol, method, fold, what
        the fold trains on and the error (the caller records it and goes on).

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
    preds, tests, folds, dropped, notes = [], [], [], [], []
    for i, ((train, test), (pred, drop, _est, fold_notes, error)) in enumerate(
        zip(splits, outputs, strict=True)
    ):
        if error:
            raise CellNotEvaluable(
                f"not evaluable: {method or 'method'} under {protocol.name}, fold {i} (trains on "
                f"{_group_names(tset, protocol, train)}, {len(np.unique(tset.y[train]))} "
                f"classes): {error}"
            )
        notes += [f"fold {i}: {n}" for n in fold_notes]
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
        notes=notes,
    )
