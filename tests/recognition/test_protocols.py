"""Cross-validation protocols: no leakage, training-fold-only fitting, Wilson intervals."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import binomtest
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.pipeline import Pipeline

from taskgrasp.recognition.classifiers import TrajectoryKNNClassifier, build_method
from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories
from taskgrasp.recognition.protocols import (
    PROTOCOLS,
    Protocol,
    check_no_leakage,
    evaluate,
    wilson_interval,
)
from taskgrasp.recognition.trajectories import TrajectorySet, trajectories_from_table

OBJECTS = ("screwdriver", "water_bottle", "tennis_ball", "key", "pen", "hammer", "soda_can")


@pytest.fixture(scope="module")
def tset() -> TrajectorySet:
    config = GloveSynthConfig(n_subjects=3, n_trials=2, objects=OBJECTS)
    table = generate_glove_trajectories(config, np.random.default_rng(7))
    base = trajectories_from_table(table)
    # two recording sessions per subject (trials 1 and 2), as recorded data may carry
    trial = np.array([int(t.rsplit("-t", 1)[1]) for t in base.trajectory_ids])
    sessions = np.array([f"{s}-day{t}" for s, t in zip(base.subjects, trial, strict=True)])
    return TrajectorySet(
        X=base.X,
        y=base.y,
        trajectory_ids=base.trajectory_ids,
        subjects=base.subjects,
        objects=base.objects,
        sessions=sessions,
        times=base.times,
        channels=base.channels,
    )


class Spy(TransformerMixin, BaseEstimator):
    """Identity transformer that records the trajectories it was fitted on (by array id)."""

    def fit(self, X, y=None):
        self.seen_ = {id(t) for t in X}
        return self

    def transform(self, X):
        return X


@pytest.mark.parametrize(
    "name",
    ["known_objects", "known_objects_kfold", "unknown_objects", "unknown_users",
     "unknown_sessions", "repeated_kfold"],
)  # fmt: skip
@pytest.mark.filterwarnings("ignore:The least populated class:UserWarning")  # 6 per class
def test_protocol_splits_never_leak(tset, name):
    protocol = PROTOCOLS[name]
    splits = protocol.splits(tset, np.random.default_rng(0))
    check_no_leakage(tset, protocol, splits)
    tested = np.concatenate([test for _, test in splits])
    repeats = protocol.n_repeats if protocol.kind == "repeated_stratified_kfold" else 1
    assert np.array_equal(np.sort(tested), np.sort(np.tile(np.arange(len(tset)), repeats)))
    for train, test in splits:
        assert np.intersect1d(train, test).size == 0
        assert len(train) + len(test) == len(tset)
        if protocol.kind == "leave_one_group_out":
            groups = tset.groups(protocol.group_by)
            assert len(np.unique(groups[test])) == 1
            assert not np.isin(groups[test], groups[train]).any()


def test_leakage_check_catches_a_leaking_split(tset):
    protocol = PROTOCOLS["unknown_objects"]
    train, test = protocol.splits(tset, np.random.default_rng(0))[0]
    leaky = [(np.r_[train, test[:1]], test)]
    with pytest.raises(AssertionError, match="leak"):
        check_no_leakage(tset, protocol, leaky)


@pytest.mark.parametrize("name", ["unknown_objects", "unknown_users", "unknown_sessions"])
def test_preprocessing_and_lpp_are_fitted_on_training_folds_only(tset, name):
    pipe = build_method("lpp_hausdorff", preprocess=True, frame_stride=2)
    pipe.steps.insert(0, ("spy", Spy()))
    result = evaluate(pipe, tset, PROTOCOLS[name], np.random.default_rng(0), keep_estimators=True)
    index_of = {id(t): i for i, t in enumerate(tset.X)}
    for (train, test), est in zip(result.splits, result.estimators, strict=True):
        seen = {index_of[i] for i in est.named_steps["spy"].seen_}
        assert seen == set(train.tolist())
        # the preprocessor's medians are those of the training frames only
        frames = np.concatenate(list(tset.X[train]))
        np.testing.assert_allclose(est.named_steps["prep"].center_, np.median(frames, axis=0))
        # LPP saw every other frame of exactly the training trajectories
        expected = sum(len(t[::2]) for t in tset.X[train])
        assert est.named_steps["lpp"].n_frames_fit_ == expected
        assert not np.isin(test, list(seen)).any()


def test_wilson_interval_matches_scipy():
    for k, n in [(0, 10), (10, 10), (50, 100), (85, 100), (7, 13)]:
        ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
        assert wilson_interval(k, n) == pytest.approx((ci.low, ci.high), abs=1e-12)
    assert wilson_interval(0, 10)[1] == pytest.approx(0.2775, abs=1e-4)  # textbook value
    lo, hi = wilson_interval(0, 0)
    assert np.isnan(lo) and np.isnan(hi)


def test_scores_overall_and_per_type(tset):
    pipe = Pipeline([("knn", TrajectoryKNNClassifier(n_neighbors=3))])
    result = evaluate(pipe, tset, PROTOCOLS["unknown_users"], np.random.default_rng(0))
    acc = result.accuracy()
    correct = int(np.sum(result.y_true == result.y_pred))
    assert acc["n"] == len(tset)
    assert acc["accuracy"] == correct / len(tset)
    assert (acc["ci_low"], acc["ci_high"]) == pytest.approx(wilson_interval(correct, len(tset)))
    per_type = result.per_type()
    for label, row in per_type.iterrows():
        mask = result.y_true == label
        assert row["n"] == mask.sum()
        assert row["rate"] == np.mean(result.y_pred[mask] == label)
    confusion = result.confusion()
    assert confusion.to_numpy().sum() == len(tset)
    assert np.trace(confusion.to_numpy()) == correct


def test_repeated_protocol_counts_each_trajectory_once_in_the_interval(tset):
    protocol = Protocol("r", "repeated_stratified_kfold", n_splits=3, n_repeats=3)
    result = evaluate(build_method("lda_final_pose"), tset, protocol, np.random.default_rng(1))
    assert len(result.y_true) == 3 * len(tset)
    assert result.accuracy()["n"] == len(tset)
    assert result.per_type()["n"].sum() == pytest.approx(len(tset))


def test_protocol_errors_name_the_problem(tset):
    no_sessions = TrajectorySet(
        X=tset.X, y=tset.y, trajectory_ids=tset.trajectory_ids, subjects=tset.subjects,
        objects=tset.objects,
    )  # fmt: skip
    with pytest.raises(ValueError, match="carry no session"):
        PROTOCOLS["unknown_sessions"].splits(no_sessions, np.random.default_rng(0))
    with pytest.raises(ValueError, match="kind must be"):
        Protocol("x", "bootstrap")
