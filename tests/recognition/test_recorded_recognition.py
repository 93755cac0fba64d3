"""Recognition on recorded-like glove tables (issue 16, items 3-5; obstacles 6 and 7).

The tables come from :mod:`tests.recognition.recorded_tables` (23 channels, 2 sessions,
6 object classes, constructed constant / stuck / two-level / session-pinned channels).
"""

from __future__ import annotations

import numpy as np
import pytest
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.preprocessing import MinMaxScaler, StandardScaler

from taskgrasp.data.schemas import GLOVE_SENSORS
from taskgrasp.recognition.classifiers import CappedLDA, build_method
from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories
from taskgrasp.recognition.protocols import (
    PROTOCOLS,
    CellNotEvaluable,
    Protocol,
    check_no_leakage,
    evaluate,
    fold_table,
)
from taskgrasp.recognition.screening import ChannelScreen, screen_channels, screening_lines
from taskgrasp.recognition.selection import Candidate, nested_cv
from taskgrasp.recognition.trajectories import TrajectorySet, trajectories_from_table
from tests.recognition.recorded_tables import (
    CONSTANT,
    OBJECTS,
    PINNED,
    SENSORS,
    STUCK,
    TWO_LEVEL,
    recorded_like_table,
)


@pytest.fixture(scope="module")
def table():
    return recorded_like_table(np.random.default_rng(0))


@pytest.fixture(scope="module")
def tset(table):
    return trajectories_from_table(table)


def _hand_set(labels_by_session: dict[str, list[str]]) -> TrajectorySet:
    """Tiny set: one 3-frame, 2-channel recording per label, sessions as given."""
    y, sessions = [], []
    for session, labels in labels_by_session.items():
        y += labels
        sessions += [session] * len(labels)
    rng = np.random.default_rng(1)
    X = np.empty(len(y), dtype=object)
    for i in range(len(y)):
        X[i] = rng.random((3, 2))
    ids = np.array([f"r{i:02d}" for i in range(len(y))])
    return TrajectorySet(X=X, y=np.array(y), trajectory_ids=ids, subjects=np.array(["u"] * len(y)),
                         objects=np.array(y), sessions=np.array(sessions))  # fmt: skip


# ---- the layout flows from the schema -------------------------------------------------------


def test_trajectories_read_names_labels_and_sessions_from_the_layout(tset):
    assert tset.channels == SENSORS and len(tset.channels) == 23
    assert tset.label_kind == "object"
    assert sorted(np.unique(tset.y)) == sorted(OBJECTS)  # the class is the object column
    assert sorted(np.unique(tset.sessions)) == ["s1", "s2"]
    assert len(tset) == 2 * 6 * 6 and tset.X[0].shape == (30, 23)


def test_synthetic_table_keeps_the_14_sensor_names():
    table = generate_glove_trajectories(
        GloveSynthConfig(n_subjects=1, n_trials=1), np.random.default_rng(0)
    )
    tset = trajectories_from_table(table)
    assert tset.channels == GLOVE_SENSORS and tset.label_kind == "grasp_type"
    assert tset.sessions is None


# ---- item 3: screening ----------------------------------------------------------------------


def test_screen_channels_flags_each_constructed_channel_with_its_reason(table, tset):
    report = screen_channels(table).set_index("channel")
    flagged = report[report["flag"] != ""]
    assert flagged["flag"].to_dict() == {
        PINNED: "session_confounded",
        TWO_LEVEL: "two_level",
        CONSTANT: "constant",
        STUCK: "stuck",
    }
    assert report.loc[CONSTANT, "reason"] == "constant at 0.5"
    col = SENSORS.index(PINNED)
    s2 = np.concatenate(
        [x[:, col] for x, s in zip(tset.X, tset.sessions, strict=True) if s == "s2"]
    )
    spread = np.percentile(s2, 99) - np.percentile(s2, 1)
    assert report.loc[PINNED, "reason"] == (
        f"constant in session s1 (36 recordings at 1), varying in s2 (1-99% range {spread:.3g})"
    )
    stuck = np.concatenate([x[:, SENSORS.index(STUCK)] for x in tset.X])
    stuck_spread = np.percentile(stuck, 99) - np.percentile(stuck, 1)
    assert report.loc[STUCK, "range_p01_p99"] == pytest.approx(stuck_spread)
    assert report.loc[STUCK, "reason"] == f"1-99% range {stuck_spread:.3g} < 0.01"
    assert report.loc[TWO_LEVEL, "reason"] == (
        "its 2 most common values cover 100.0% of readings (2 distinct values)"
    )
    assert report.loc[PINNED, "group"] == "" and report.loc[STUCK, "group"] == "abduction"
    assert report.loc[CONSTANT, "pinned_recordings"] == 72
    lines = screening_lines(screen_channels(table))
    assert lines[0].startswith("palm_arch: session_confounded: constant in session s1")
    assert len(lines) == 4
    assert screening_lines(screen_channels(table).iloc[:3]) == ["no channel flagged (3 channels)"]


def test_screen_without_sessions_finds_the_pinned_channel_by_its_recordings(tset):
    report = screen_channels(tset.X, tset.channels, labels=tset.y).set_index("channel")
    assert report.loc[PINNED, "flag"] == "session_confounded"
    assert report.loc[PINNED, "reason"].startswith(
        "constant at 1 in 36 of 72 recordings (6 classes), varying in the others"
    )
    # the same pinned recordings within one class only: class information, kept
    one_class = tset.subset(np.flatnonzero((tset.sessions == "s2") | (tset.y == "mug")))
    report = screen_channels(one_class.X, one_class.channels, labels=one_class.y)
    assert report.set_index("channel").loc[PINNED, "flag"] == ""


def test_channel_screen_fits_on_training_recordings_only_and_scales_like_sklearn(tset):
    s1, s2 = np.flatnonzero(tset.sessions == "s1"), np.flatnonzero(tset.sessions == "s2")
    screen = ChannelScreen(channel_names=tset.channels).fit(tset.X[s1], tset.y[s1])
    # trained on s1 alone the pinned channel is constant there; on s2 alone it varies
    assert screen.report_.set_index("channel").loc[PINNED, "flag"] == "constant"
    kept_s2 = ChannelScreen(channel_names=tset.channels).fit(tset.X[s2], tset.y[s2])
    assert PINNED not in set(kept_s2.dropped()["channel"])
    kept = [c for c in range(23) if SENSORS[c] not in (PINNED, TWO_LEVEL, CONSTANT, STUCK)]
    np.testing.assert_array_equal(screen.kept_, kept)
    frames = np.concatenate([x[:, kept] for x in tset.X[s1]])
    expected = MinMaxScaler().fit(frames).transform(tset.X[s2[0]][:, kept])
    np.testing.assert_allclose(screen.transform(tset.X[s2[:1]])[0], expected)
    standard = ChannelScreen(scaling="standard", screen=False).fit(tset.X[s1])
    expected = StandardScaler().fit(np.concatenate(list(tset.X[s1]))).transform(tset.X[s2[0]])
    np.testing.assert_allclose(standard.transform(tset.X[s2[:1]])[0], expected)
    with pytest.raises(ValueError, match="scaling must be"):
        ChannelScreen(scaling="robust").fit(tset.X)


# ---- item 4: protocols ----------------------------------------------------------------------


def test_fold_table_hand_computed_ceiling_for_a_fold_missing_classes():
    # s1: a, b, c, d ; s2: a a b e e f g  -> trained on s1, e, f, g are never seen
    tset = _hand_set({"s1": ["a", "b", "c", "d"], "s2": ["a", "a", "b", "e", "e", "f", "g"]})
    protocol = PROTOCOLS["unknown_sessions"]
    splits = protocol.splits(tset, np.random.default_rng(0))
    folds = fold_table(tset, protocol, splits).set_index("fold")
    assert folds.loc["1", "train"] == "s1" and folds.loc["1", "test"] == "s2"
    assert folds.loc["1", "missing_classes"] == "e;f;g"
    assert folds.loc["1", "max_accuracy"] == pytest.approx(3 / 7)  # 4 of 7 never seen
    assert folds.loc["0", "missing_classes"] == "c;d"  # trained on s2, tested on s1
    assert folds.loc["0", "max_accuracy"] == pytest.approx(2 / 4)
    assert folds.loc["all", "max_accuracy"] == pytest.approx((2 + 3) / 11)


def test_directional_protocol_lists_every_ordered_pair_of_sessions():
    tset = _hand_set({"s1": ["a", "b"], "s2": ["a", "b"], "s3": ["a", "b"]})
    protocol = PROTOCOLS["session_transfer"]
    splits = protocol.splits(tset, np.random.default_rng(0))
    check_no_leakage(tset, protocol, splits)
    pairs = [(tset.sessions[a][0], tset.sessions[b][0]) for a, b in splits]
    assert pairs == [("s1", "s2"), ("s1", "s3"), ("s2", "s1"), ("s2", "s3"),
                     ("s3", "s1"), ("s3", "s2")]  # fmt: skip
    assert all(len(np.unique(tset.sessions[a])) == 1 for a, _ in splits)
    assert protocol.label(len(splits)) == (
        "train on one session, test on another (every ordered pair), 6 folds"
    )


def test_protocol_label_counts_the_folds_it_runs():
    p = Protocol("repeated_kfold", "repeated_stratified_kfold", n_splits=5, n_repeats=3)
    assert p.label(15) == "repeated stratified 5-fold x 3, 15 folds"
    assert PROTOCOLS["known_objects_kfold"].label(10) == "stratified 10-fold, 10 folds"


def test_capped_lda_on_a_three_class_training_fold_matches_sklearn_lda_2():
    rng = np.random.default_rng(3)
    X = rng.normal(size=(30, 6)) + np.repeat(np.eye(6)[:3] * 3, 10, axis=0)
    y = np.repeat(["a", "b", "c"], 10)
    lda = CappedLDA(n_components=3).fit(X, y)
    assert lda.n_components_used_ == 2 and lda.n_components == 3
    assert lda.note_ == (
        "LDA dimension capped at 2 (asked 3): the training part has 3 classes and 6 features"
    )
    reference = LinearDiscriminantAnalysis(n_components=2).fit(X, y)
    np.testing.assert_allclose(lda.transform(X), reference.transform(X))
    with pytest.raises(ValueError, match="n_components"):  # what obstacle 6 hit
        LinearDiscriminantAnalysis(n_components=3).fit(X, y)


def test_lda_cell_on_a_session_with_three_classes_is_capped_with_a_note(tset):
    three = tset.subset(np.flatnonzero((tset.sessions == "s2") | np.isin(tset.y, OBJECTS[:3])))
    res = evaluate(build_method("lda_final_pose_knn"), three, PROTOCOLS["session_transfer"],
                   np.random.default_rng(0), method="lda")  # fmt: skip
    # trained on s1 (3 classes): capped; trained on s2 (6 classes): not
    assert res.notes == [
        "fold 0: LDA dimension capped at 2 (asked 3): the training part has 3 classes and "
        "23 features"
    ]
    folds = fold_table(three, PROTOCOLS["session_transfer"], res.splits).set_index("fold")
    assert folds.loc["0", "max_accuracy"] == pytest.approx(0.5)  # 18 of 36 s2 tests unseen
    correct0 = np.sum((res.y_true == res.y_pred)[res.fold == 0])
    assert correct0 <= 18


def test_a_fold_that_cannot_be_fitted_names_protocol_method_and_fold(tset):
    one_class_s1 = tset.subset(np.flatnonzero((tset.sessions == "s2") | (tset.y == "mug")))
    with pytest.raises(CellNotEvaluable) as err:
        evaluate(build_method("lda_final_pose_knn"), one_class_s1,
                 PROTOCOLS["session_transfer"], np.random.default_rng(0),
                 method="lda_final_pose_knn")  # fmt: skip
    assert str(err.value) == (
        "not evaluable: lda_final_pose_knn under session_transfer, fold 0 (trains on s1, 1 "
        "classes): ValueError: LDA needs at least 2 classes in the training part; it holds 1"
    )


# ---- item 5: selection ----------------------------------------------------------------------


def test_selection_picks_screening_when_a_pinned_channel_spoils_the_raw_pipeline():
    # close classes: the loose-contact channel of s2 swamps the raw Hausdorff distance
    tset = trajectories_from_table(
        recorded_like_table(np.random.default_rng(5), n_per_class=5, separation=0.2)
    )
    candidates = [
        Candidate("raw_hausdorff", "raw_hausdorff", {}),
        Candidate("screen_raw_hausdorff", "raw_hausdorff", {"screen": True}),
    ]
    result = nested_cv(tset, candidates, PROTOCOLS["known_objects_kfold"],
                       np.random.default_rng(0))  # fmt: skip
    table = result.candidates.set_index("candidate")
    assert table.loc["screen_raw_hausdorff", "times_chosen"] == 10
    assert table.loc["screen_raw_hausdorff", "outer_accuracy"] >= 0.9
    assert table.loc["raw_hausdorff", "outer_accuracy"] <= 0.6
    assert result.nested_accuracy == table.loc["screen_raw_hausdorff", "outer_accuracy"]


def test_selection_under_session_transfer_has_one_session_inside():
    tset = trajectories_from_table(recorded_like_table(np.random.default_rng(2), n_per_class=4))
    candidates = [Candidate("final_pose_knn", "final_pose_knn", {"screen": True}),
                  Candidate("raw", "raw_hausdorff", {"screen": True})]  # fmt: skip
    result = nested_cv(tset, candidates, PROTOCOLS["session_transfer"], np.random.default_rng(0))
    assert len(result.folds) == 2 and result.folds["outer_n"].tolist() == [24, 24]
