"""Glove preprocessing: bad-channel detection with reasons, training-only statistics, dropouts,
resampling, and LPP accuracy unchanged by an added stuck and an added two-level channel."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.recognition.classifiers import build_method
from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories
from taskgrasp.recognition.preprocessing import (
    GlovePreprocessor,
    fill_dropouts,
    resample_trajectory,
)
from taskgrasp.recognition.protocols import Protocol, evaluate
from taskgrasp.recognition.trajectories import (
    TrajectorySet,
    as_trajectory_array,
    trajectories_from_table,
)


def _good_channels(rng, n_traj=20, n=80, d=3):
    s = np.linspace(0, 1, n)[:, None]
    return [
        np.clip(0.1 + s * rng.uniform(0.3, 0.9, d) + rng.normal(0, 0.01, (n, d)), 0, 1)
        for _ in range(n_traj)
    ]


def _with(trajs, column_fn):
    return as_trajectory_array([np.column_stack([t, column_fn(i, len(t))]) for i, t in
                                enumerate(trajs)])  # fmt: skip


@pytest.mark.parametrize(
    ("column_fn", "reason"),
    [
        (lambda i, n: np.full(n, 0.42), "constant at 0.42"),
        (lambda i, n: np.ones(n), "constant at 1"),
        (lambda i, n: np.where(np.arange(n) < 2, 0.97, 1.0), "stuck at the limit 1"),
        (lambda i, n: 0.5 + 0.001 * np.sin(np.arange(n) + i), "near-constant"),
        (lambda i, n: np.where(np.arange(n) > (10 + i), 0.8, 0.2), "only 2 levels"),
        (lambda i, n: np.full(n, np.nan), "no finite readings"),
    ],
)
def test_bad_channels_are_dropped_with_a_reason(column_fn, reason):
    trajs = _with(_good_channels(np.random.default_rng(0)), column_fn)
    prep = GlovePreprocessor(channel_names=["a", "b", "c", "bad"]).fit(trajs)
    assert prep.kept_.tolist() == [0, 1, 2]
    dropped = prep.dropped()
    assert dropped["channel"].tolist() == ["bad"]
    assert reason in dropped["reason"].iloc[0]
    assert prep.report_["kept"].tolist() == [True, True, True, False]
    out = prep.transform(trajs)
    assert out[0].shape == (80, 3)


def test_good_glove_channels_are_all_kept():
    table = generate_glove_trajectories(
        GloveSynthConfig(n_subjects=1, n_trials=1), np.random.default_rng(0)
    )
    tset = trajectories_from_table(table)
    prep = GlovePreprocessor(channel_names=tset.channels).fit(tset.X)
    assert prep.dropped().empty
    assert len(prep.kept_) == 14


def test_statistics_come_from_the_fitting_trajectories_only():
    rng = np.random.default_rng(1)
    trajs = as_trajectory_array(_good_channels(rng, n_traj=10))
    shifted = as_trajectory_array([t + 0.3 for t in _good_channels(rng, n_traj=10)])
    prep = GlovePreprocessor().fit(trajs)
    frames = np.concatenate(list(trajs))
    q25, q50, q75 = np.percentile(frames, [25, 50, 75], axis=0)
    np.testing.assert_allclose(prep.center_, q50)
    np.testing.assert_allclose(prep.scale_, q75 - q25)
    out = prep.transform(shifted)  # transforming other data never refits
    np.testing.assert_allclose(prep.center_, q50)
    np.testing.assert_allclose(out[0], (shifted[0] - q50) / (q75 - q25))


def test_reference_removes_a_per_recording_offset():
    rng = np.random.default_rng(2)
    trajs = _good_channels(rng, n_traj=4)
    offset = as_trajectory_array([t + 0.2 for t in trajs])
    prep = GlovePreprocessor(reference="start", scaling="none").fit(as_trajectory_array(trajs))
    a, b = prep.transform(as_trajectory_array(trajs)), prep.transform(offset)
    for x, z in zip(a, b, strict=True):
        np.testing.assert_allclose(x, z, atol=1e-12)


def test_fill_dropouts_interpolates_linearly():
    v = np.column_stack([np.arange(6.0), np.arange(6.0) * 2])
    v[2, 0] = np.nan
    v[0, 1] = np.nan
    v[5, 1] = np.inf
    out = fill_dropouts(v)
    assert out[2, 0] == 2.0
    assert out[0, 1] == 2.0 and out[5, 1] == 8.0


def test_resample_irregular_time_stamps_is_exact_for_linear_signals():
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(0, 1.0, 60))
    t = np.r_[0.0, t, 1.0]
    values = np.column_stack([2 * t + 1, -t])
    values[10, 0] = np.nan  # a dropout
    grid, out = resample_trajectory(t, values, 100.0)
    assert grid[0] == 0 and len(grid) == 101
    np.testing.assert_allclose(out[:, 0], 2 * grid + 1, atol=1e-12)
    np.testing.assert_allclose(out[:, 1], -grid, atol=1e-12)
    with pytest.raises(ValueError, match="max_gap_s"):
        resample_trajectory(t, values, 100.0, max_gap_s=0.001)


def _add_bad_channels(tset: TrajectorySet, rng: np.random.Generator) -> TrajectorySet:
    """Append a stuck (saturated) channel and a two-level switch channel to every recording."""
    X = []
    for t in tset.X:
        n = len(t)
        stuck = np.ones(n)  # saturated: reads the upper limit except a short glitch
        stuck[: max(1, n // 20)] = rng.uniform(0.9, 1.0)
        switch = np.where(np.arange(n) >= rng.integers(0, n), 0.85, 0.15)
        X.append(np.column_stack([t, stuck, switch]))
    return TrajectorySet(
        X=as_trajectory_array(X), y=tset.y, trajectory_ids=tset.trajectory_ids,
        subjects=tset.subjects, objects=tset.objects, channels=(*tset.channels, "stuck", "switch"),
    )  # fmt: skip


def test_added_stuck_and_two_level_channels_leave_lpp_accuracy_unchanged():
    config = GloveSynthConfig(n_subjects=2, n_trials=2)
    clean = trajectories_from_table(generate_glove_trajectories(config, np.random.default_rng(5)))
    messy = _add_bad_channels(clean, np.random.default_rng(6))
    protocol = Protocol("kfold", "repeated_stratified_kfold", n_splits=4, n_repeats=1)

    def run(tset, preprocess):
        if preprocess:
            preprocess = {"channel_names": tset.channels}
        pipe = build_method("lpp_hausdorff", preprocess=preprocess, frame_stride=2)
        return evaluate(pipe, tset, protocol, np.random.default_rng(0))

    with_prep_clean = run(clean, True)
    with_prep_messy = run(messy, True)
    no_prep_messy = run(messy, False)
    acc_clean = with_prep_clean.accuracy()["accuracy"]
    acc_messy = with_prep_messy.accuracy()["accuracy"]
    acc_raw = no_prep_messy.accuracy()["accuracy"]
    # preprocessing removes both channels, so the predictions are identical
    np.testing.assert_array_equal(with_prep_clean.y_pred, with_prep_messy.y_pred)
    assert acc_messy == acc_clean
    reasons = with_prep_messy.dropped.drop_duplicates("channel").set_index("channel")["reason"]
    assert sorted(reasons.index) == ["stuck", "switch"]
    assert "stuck at the limit 1" in reasons["stuck"]
    assert "only 2 levels" in reasons["switch"]
    assert (with_prep_messy.dropped.groupby("fold").size() == 2).all()  # every fold says so
    # without preprocessing the two-level channel takes over the projection (observed:
    # accuracy 0.495 without vs 0.837 with preprocessing on this set)
    print(
        f"accuracy clean+prep {acc_clean:.3f}, messy+prep {acc_messy:.3f}, messy raw {acc_raw:.3f}"
    )
    assert acc_raw < acc_clean - 0.1
