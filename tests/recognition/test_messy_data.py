"""A small recorded-style glove dataset built to be messy, through the full pipeline.

Messiness: irregular time stamps (frames dropped and jittered), gaps, single-reading dropouts
(NaN), recordings of different lengths, a saturated (stuck) sensor, a two-level sensor, and two
sessions whose ``index_mp`` sensor reads with an offset. The table carries a ``session`` column,
as imported recordings may. The pipeline: resampling to 100 Hz, GlovePreprocessor (drops the bad
channels, references each recording to its open hand, robust scaling), LPP, Hausdorff kNN.
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import pytest

from taskgrasp.data.schemas import GLOVE_N_SENSORS, GLOVE_SENSORS
from taskgrasp.recognition.classifiers import build_method
from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories
from taskgrasp.recognition.preprocessing import resample_set
from taskgrasp.recognition.protocols import PROTOCOLS, Protocol, evaluate
from taskgrasp.recognition.trajectories import trajectories_from_table

STUCK, SWITCH, OFFSET = "little_pip", "ring_little_abd", "index_mp"


def _messy_table(rng: np.random.Generator) -> tuple[pa.Table, pa.Table]:
    clean = generate_glove_trajectories(GloveSynthConfig(n_subjects=2, n_trials=4), rng)
    tset = trajectories_from_table(clean)
    rows = {k: [] for k in ("trajectory_id", "subject", "object", "grasp_type", "trial",
                            "frame", "time_s", "session")}  # fmt: skip
    sensors = []
    for i, (x, t) in enumerate(zip(tset.X, tset.times, strict=True)):
        trial = int(tset.trajectory_ids[i].rsplit("-t", 1)[1])
        session = "day1" if trial <= 2 else "day2"
        x = x.copy()
        start = int(rng.integers(0, 8))  # recordings start at different moments
        keep = np.flatnonzero(rng.random(len(x)) > 0.2)  # irregular sampling: 20 % missing
        keep = keep[keep >= start]
        if rng.random() < 0.5:  # a gap of 6 frames
            g = int(rng.integers(len(x) // 4, len(x) // 2))
            keep = keep[(keep < g) | (keep >= g + 6)]
        keep = np.unique(np.r_[start, keep, len(x) - 1])
        x, t = x[keep], t[keep] + rng.normal(0, 0.002, len(keep))
        t = np.maximum.accumulate(t) + np.arange(len(t)) * 1e-6  # still increasing
        t -= t[0]
        x[:, GLOVE_SENSORS.index(STUCK)] = np.where(rng.random(len(x)) < 0.97, 1.0, 0.99)
        switch_at = rng.integers(0, len(x))
        x[:, GLOVE_SENSORS.index(SWITCH)] = np.where(np.arange(len(x)) >= switch_at, 0.7, 0.3)
        if session == "day2":
            col = GLOVE_SENSORS.index(OFFSET)
            x[:, col] = np.clip(x[:, col] + 0.15, 0, 1)
        x[rng.random(x.shape) < 0.01] = np.nan  # dropouts
        n = len(x)
        for key, value in (("trajectory_id", tset.trajectory_ids[i]), ("subject", tset.subjects[i]),
                           ("object", tset.objects[i]), ("grasp_type", tset.y[i]),
                           ("trial", trial), ("session", session)):  # fmt: skip
            rows[key].extend([value] * n)
        rows["frame"].extend(range(n))
        rows["time_s"].extend(t.tolist())
        sensors.append(x.astype(np.float32))
    flat = np.concatenate(sensors).ravel()
    table = pa.table(
        {
            **{k: pa.array(v) for k, v in rows.items() if k not in ("trial", "frame", "time_s")},
            "trial": pa.array(rows["trial"], pa.int16()),
            "frame": pa.array(rows["frame"], pa.int32()),
            "time_s": pa.array(rows["time_s"], pa.float64()),
            "sensors": pa.FixedSizeListArray.from_arrays(pa.array(flat), GLOVE_N_SENSORS),
        }
    )
    return table, clean


@pytest.fixture(scope="module")
def messy():
    table, clean = _messy_table(np.random.default_rng(11))
    tset = resample_set(trajectories_from_table(table), rate_hz=100.0)
    return tset, trajectories_from_table(clean)


def _pipeline(tset):
    return build_method(
        "lpp_hausdorff",
        preprocess={"reference": "start", "channel_names": tset.channels},
        frame_stride=2,
    )


def test_messy_recordings_load_with_sessions_and_varied_lengths(messy):
    tset, clean = messy
    assert set(tset.sessions) == {"day1", "day2"}
    lengths = np.array([len(x) for x in tset.X])
    assert lengths.min() < lengths.max()
    for t in tset.times[:5]:
        np.testing.assert_allclose(np.diff(t), 0.01)
    assert sum(np.isnan(x).sum() for x in tset.X) == 0  # resampling bridged the dropouts


@pytest.mark.parametrize("protocol", ["unknown_sessions", "kfold"])
def test_full_pipeline_classifies_messy_data_and_reports_what_it_dropped(messy, protocol):
    tset, clean = messy
    prot = (
        PROTOCOLS["unknown_sessions"]
        if protocol == "unknown_sessions"
        else Protocol("kfold", "repeated_stratified_kfold", n_splits=4)
    )
    result = evaluate(_pipeline(tset), tset, prot, np.random.default_rng(0))
    acc = result.accuracy()["accuracy"]
    reasons = result.dropped.drop_duplicates("channel").set_index("channel")["reason"]
    assert sorted(reasons.index) == sorted([STUCK, SWITCH])
    assert "stuck at the limit 1" in reasons[STUCK]
    assert "levels cover" in reasons[SWITCH]  # resampling adds a few in-between readings
    # the same pipeline on the clean recordings (no messiness, no sessions) for comparison
    clean_prot = Protocol("kfold", "repeated_stratified_kfold", n_splits=4)
    clean_acc = evaluate(_pipeline(clean), clean, clean_prot, np.random.default_rng(0)).accuracy()[
        "accuracy"
    ]
    print(f"{protocol}: messy {acc:.3f}, clean {clean_acc:.3f}, chance {1 / 12:.3f}")
    # observed: unknown_sessions 0.878, 4-fold 0.864 on the messy set; clean 4-fold 0.897
    assert acc > 0.75
    assert acc > clean_acc - 0.1


def test_without_preprocessing_the_messy_data_classify_worse(messy):
    tset, _ = messy
    prot = Protocol("kfold", "repeated_stratified_kfold", n_splits=4)
    raw = evaluate(
        build_method("lpp_hausdorff", frame_stride=2), tset, prot, np.random.default_rng(0)
    ).accuracy()["accuracy"]
    prepped = evaluate(_pipeline(tset), tset, prot, np.random.default_rng(0)).accuracy()
    print(f"messy without preprocessing {raw:.3f}, with {prepped['accuracy']:.3f}")
    # observed: 0.505 without vs 0.864 with preprocessing
    assert raw < prepped["accuracy"] - 0.1
