"""Tests of the synthetic glove-trajectory generator: schema, determinism, plausibility."""

from __future__ import annotations

import re
from collections import Counter

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pytest

from taskgrasp.data.schemas import GLOVE_SENSORS, GLOVE_TRAJECTORIES, GRASP_TYPES
from taskgrasp.recognition.glove_synth import (
    FINGER_GROUPS,
    GLOVE_OBJECTS,
    GRASP_MOTIONS,
    OPEN_POSTURE,
    GloveSynthConfig,
    closing_motion,
    final_posture,
    generate_glove_trajectories,
    minimum_jerk,
)

FLEX = [i for i, name in enumerate(GLOVE_SENSORS) if not name.endswith("_abd")]
ABD = [i for i, name in enumerate(GLOVE_SENSORS) if name.endswith("_abd")]
WRAPS = ("large_wrap", "medium_wrap", "small_wrap", "adducted_thumb")
PRECISION = (
    "precision_sphere",
    "tripod",
    "four_finger_thumb",
    "three_finger_thumb",
    "two_finger_thumb",
    "one_finger_thumb",
)


@pytest.fixture(scope="module")
def table() -> pa.Table:
    return generate_glove_trajectories(GloveSynthConfig(), np.random.default_rng(20240611))


def _sensors(table: pa.Table) -> np.ndarray:
    return table.column("sensors").combine_chunks().flatten().to_numpy().reshape(-1, 14)


def _per_trajectory(table: pa.Table) -> dict[str, dict]:
    """trajectory id -> labels, time (n,) and sensors (n, 14); relies on the sorted rows."""
    ids = table.column("trajectory_id").to_numpy(zero_copy_only=False)
    starts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]])
    stops = np.r_[starts[1:], len(ids)]
    sensors = _sensors(table)
    time_s = table.column("time_s").to_numpy()
    cols = {c: table.column(c).to_numpy(zero_copy_only=False) for c in ("subject", "object")}
    grasp = table.column("grasp_type").to_numpy(zero_copy_only=False)
    out = {}
    for a, b in zip(starts, stops, strict=True):
        out[ids[a]] = {
            "grasp_type": grasp[a],
            "subject": cols["subject"][a],
            "object": cols["object"][a],
            "time_s": time_s[a:b],
            "sensors": sensors[a:b].astype(float),
        }
    return out


@pytest.fixture(scope="module")
def trajectories(table: pa.Table) -> dict[str, dict]:
    return _per_trajectory(table)


# ---------------------------------------------------------------------------- objects and model


def test_object_list_covers_every_grasp_type_with_three_objects():
    assert len(GLOVE_OBJECTS) == 18
    names = [o.name for o in GLOVE_OBJECTS]
    assert len(set(names)) == 18
    assert all("-" not in n and n == n.lower() for n in names)
    counts = Counter(t for o in GLOVE_OBJECTS for t in o.grasp_types)
    assert set(counts) == set(GRASP_TYPES)
    assert min(counts.values()) >= 3, counts
    for obj in GLOVE_OBJECTS:
        assert 2 <= len(obj.grasp_types) <= 3
        assert len(set(obj.grasp_types)) == len(obj.grasp_types)
        assert 0.005 <= obj.size_m <= 0.2
    by_name = {o.name: o for o in GLOVE_OBJECTS}
    assert set(by_name["screwdriver"].grasp_types) == {"small_wrap", "adducted_thumb"}
    assert "small_wrap" in by_name["dry_erase_marker"].grasp_types
    # leave-one-object-out never removes a class from the training objects
    for left_out in GLOVE_OBJECTS:
        rest = Counter(t for o in GLOVE_OBJECTS if o is not left_out for t in o.grasp_types)
        assert all(rest[t] >= 2 for t in GRASP_TYPES)


def test_motion_models_are_complete_and_timings_fit_the_closing_phase():
    assert set(GRASP_MOTIONS) == set(GRASP_TYPES)
    for motion in GRASP_MOTIONS.values():
        assert len(motion.final) == 14
        assert set(motion.timing) == set(FINGER_GROUPS)
        for onset, duration in motion.timing.values():
            assert 0 <= onset and duration > 0 and onset + duration <= 1 + 1e-12
    grouped = sorted(i for idx in FINGER_GROUPS.values() for i in idx)
    assert grouped == list(range(14))


def test_minimum_jerk_profile():
    u = np.array([-1.0, 0.0, 0.25, 0.5, 0.75, 1.0, 2.0])
    np.testing.assert_allclose(minimum_jerk(u), [0, 0, 0.103515625, 0.5, 0.896484375, 1, 1])
    h = 1e-6  # zero velocity at both ends
    assert minimum_jerk(h) / h < 1e-9
    assert (1 - minimum_jerk(1 - h)) / h < 1e-9


def test_bigger_objects_reduce_wrap_flexion_and_widen_sphere_abduction():
    small = final_posture("medium_wrap", 0.030)
    large = final_posture("medium_wrap", 0.060)
    assert np.all(large[FLEX] < small[FLEX])
    assert np.mean(small[FLEX] - large[FLEX]) == pytest.approx(4.0 * 0.03, abs=1e-9)
    sphere_small = final_posture("power_sphere", 0.05)
    sphere_large = final_posture("power_sphere", 0.09)
    assert np.all(sphere_large[ABD] > sphere_small[ABD])
    pinch_small = final_posture("four_finger_thumb", 0.02)
    pinch_large = final_posture("four_finger_thumb", 0.07)
    assert (
        pinch_large[GLOVE_SENSORS.index("index_pip")]
        < pinch_small[GLOVE_SENSORS.index("index_pip")]
    )
    # a bigger hand sees a relatively smaller object: more flexion
    assert np.all(
        final_posture("small_wrap", 0.03, hand_scale=1.15)[FLEX]
        > final_posture("small_wrap", 0.03, hand_scale=0.85)[FLEX]
    )


def test_lateral_pinch_and_small_wrap_end_alike_but_move_differently():
    size = 0.02
    phase = np.linspace(0.0, 1.0, 41)
    pinch = closing_motion("lateral_pinch", size, phase)
    wrap = closing_motion("small_wrap", size, phase)
    np.testing.assert_allclose(pinch[0], OPEN_POSTURE)
    np.testing.assert_allclose(wrap[0], OPEN_POSTURE)
    final_distance = np.linalg.norm(pinch[-1] - wrap[-1])
    mid_distance = np.linalg.norm(pinch[20] - wrap[20])
    assert final_distance < 0.2
    assert mid_distance > 0.8
    assert mid_distance > 5 * final_distance
    # the pinch curls the fingers first and closes the thumb last
    index = GLOVE_SENSORS.index("index_pip")
    thumb = GLOVE_SENSORS.index("thumb_mp")
    progress = (pinch - pinch[0]) / (pinch[-1] - pinch[0])
    assert progress[20, index] > 0.9 and progress[20, thumb] < 0.05
    wrap_progress = (wrap - wrap[0]) / (wrap[-1] - wrap[0])
    assert abs(wrap_progress[20, index] - wrap_progress[20, thumb]) < 0.05


def test_lateral_pinch_and_small_wrap_in_the_generated_data(trajectories):
    grid = np.linspace(0.0, 1.0, 21)

    def mean_normalised(grasp_type: str) -> np.ndarray:
        curves = []
        for tr in trajectories.values():
            if tr["grasp_type"] == grasp_type:
                x = np.linspace(0.0, 1.0, len(tr["time_s"]))
                s = tr["sensors"]
                curves.append(np.column_stack([np.interp(grid, x, s[:, j]) for j in range(14)]))
        return np.mean(curves, axis=0)

    distance = np.linalg.norm(
        mean_normalised("lateral_pinch") - mean_normalised("small_wrap"), axis=1
    )
    assert distance[-1] < 0.25
    assert distance[8:12].max() > 3 * distance[-1]


# ---------------------------------------------------------------------------- table contract


def test_table_has_exact_schema_ids_and_order(table, trajectories):
    assert table.schema.equals(GLOVE_TRAJECTORIES)
    config = GloveSynthConfig()
    n_pairs = sum(len(o.grasp_types) for o in GLOVE_OBJECTS)
    assert len(trajectories) == config.n_subjects * n_pairs * config.n_trials
    pattern = re.compile(r"(s\d\d)-([a-z_]+)-([a-z_]+)-t(\d\d)")
    ids = table.column("trajectory_id").to_pylist()
    frames = table.column("frame").to_numpy()
    assert ids == sorted(ids)
    for traj_id, tr in trajectories.items():
        subject, obj, grasp_type, trial = pattern.fullmatch(traj_id).groups()
        assert (tr["subject"], tr["object"], tr["grasp_type"]) == (subject, obj, grasp_type)
        assert 1 <= int(trial) <= config.n_trials
    assert set(pc.unique(table.column("subject")).to_pylist()) == {"s01", "s02", "s03", "s04"}
    # frames restart at 0 for each trajectory and increase by 1; time = frame / rate
    starts = np.flatnonzero(np.r_[True, np.array(ids[1:]) != np.array(ids[:-1])])
    assert np.all(frames[starts] == 0)
    steps = np.diff(frames)
    steps[starts[1:] - 1] = 1
    assert np.all(steps == 1)
    np.testing.assert_allclose(table.column("time_s").to_numpy(), frames / 100.0)
    trials = pc.unique(table.column("trial")).to_pylist()
    assert sorted(trials) == [1, 2, 3, 4, 5]


def test_same_seed_same_table_other_seed_other_table():
    config = GloveSynthConfig(n_subjects=2, n_trials=2, objects=("screwdriver", "key"))
    a = generate_glove_trajectories(config, np.random.default_rng(7))
    b = generate_glove_trajectories(config, np.random.default_rng(7))
    c = generate_glove_trajectories(config, np.random.default_rng(8))
    assert a.equals(b)
    assert not a.equals(c)


def test_objects_filter_and_sizes():
    config = GloveSynthConfig(n_subjects=1, n_trials=3, objects=["tennis_ball", "pen"])
    assert config.objects == ("tennis_ball", "pen")
    t = generate_glove_trajectories(config, np.random.default_rng(0))
    assert set(pc.unique(t.column("object")).to_pylist()) == {"tennis_ball", "pen"}
    assert len(pc.unique(t.column("trajectory_id"))) == (2 + 3) * 3
    assert set(pc.unique(t.column("grasp_type")).to_pylist()) == {
        "power_sphere",
        "precision_sphere",
        "tripod",
        "two_finger_thumb",
        "one_finger_thumb",
    }


def test_rate_and_quantisation_options():
    config = GloveSynthConfig(
        n_subjects=1, n_trials=1, objects=("coin",), rate_hz=50.0, quantisation_bits=8
    )
    t = generate_glove_trajectories(config, np.random.default_rng(3))
    steps = np.diff(t.column("time_s").to_numpy())
    assert np.allclose(steps[steps > 0], 0.02)
    scaled = _sensors(t).astype(float) * 255
    assert np.max(np.abs(scaled - np.round(scaled))) < 1e-3


# ---------------------------------------------------------------------------- plausibility


def test_values_are_in_range_and_on_the_12_bit_grid(table):
    values = _sensors(table).astype(float)
    assert values.min() >= 0.0 and values.max() <= 1.0
    scaled = values * 4095
    assert np.max(np.abs(scaled - np.round(scaled))) < 1e-3
    assert len(np.unique(np.round(scaled))) > 1000  # not a handful of levels


def test_durations_are_human_like(trajectories):
    durations = np.array([tr["time_s"][-1] for tr in trajectories.values()])
    assert durations.min() >= 0.5 and durations.max() <= 3.0
    assert 0.9 <= np.median(durations) <= 2.0
    assert durations.std() > 0.1  # timing varies between trials and subjects


def test_starts_open_and_holds_the_grasp_at_the_end():
    config = GloveSynthConfig(n_subjects=2, n_trials=2, noise_std=0.0, quantisation_bits=None)
    trs = _per_trajectory(generate_glove_trajectories(config, np.random.default_rng(5)))
    for tr in trs.values():
        s = tr["sensors"]
        assert s[0, FLEX].mean() < 0.25
        np.testing.assert_array_equal(s[0], s[5])  # still-open lead-in (>= 0.1 s)
        np.testing.assert_array_equal(s[-1], s[-10])  # final hold (>= 0.15 s)


def test_start_is_open_with_noise(trajectories):
    first = np.array([tr["sensors"][0, FLEX].mean() for tr in trajectories.values()])
    assert first.max() < 0.25
    closed = np.array([tr["sensors"][-1, FLEX].mean() for tr in trajectories.values()])
    assert np.all(closed > first)


def _final_by_type(trajectories) -> dict[str, np.ndarray]:
    finals: dict[str, list] = {t: [] for t in GRASP_TYPES}
    for tr in trajectories.values():
        finals[tr["grasp_type"]].append(tr["sensors"][-1])
    return {t: np.array(v) for t, v in finals.items()}


def test_final_postures_differ_by_type(trajectories):
    finals = _final_by_type(trajectories)
    flexion = {t: finals[t][:, FLEX].mean() for t in GRASP_TYPES}
    assert min(flexion[t] for t in ("medium_wrap", "small_wrap")) > max(
        flexion[t] for t in PRECISION
    )
    assert np.mean([flexion[t] for t in WRAPS]) > np.mean([flexion[t] for t in PRECISION]) + 0.1
    abduction = {t: finals[t][:, ABD].mean() for t in GRASP_TYPES}
    assert abduction["power_sphere"] > abduction["adducted_thumb"] + 0.3
    assert abduction["precision_sphere"] > abduction["small_wrap"] + 0.2
    thumb_abd = GLOVE_SENSORS.index("thumb_index_abd")
    assert finals["adducted_thumb"][:, thumb_abd].mean() < 0.2
    index_pip = GLOVE_SENSORS.index("index_pip")
    assert finals["small_wrap"][:, index_pip].mean() > finals["tripod"][:, index_pip].mean() + 0.3


def _subject_spread(table: pa.Table) -> tuple[float, float]:
    """Between-subject std of the mean final posture of (object, type) pairs, and the
    within-subject (trial-to-trial) std, averaged over sensors and pairs."""
    groups: dict[tuple[str, str], dict[str, list]] = {}
    for tr in _per_trajectory(table).values():
        key = (tr["object"], tr["grasp_type"])
        groups.setdefault(key, {}).setdefault(tr["subject"], []).append(tr["sensors"][-1])
    between, within = [], []
    for by_subject in groups.values():
        finals = [np.array(v) for v in by_subject.values()]
        between.append(np.std([f.mean(axis=0) for f in finals], axis=0).mean())
        within.append(np.mean([f.std(axis=0).mean() for f in finals]))
    return float(np.mean(between)), float(np.mean(within))


def test_subjects_differ_through_calibration_and_hand_size(table):
    between, within = _subject_spread(table)
    assert between > 0.05
    assert between > 1.5 * within
    same_hands = GloveSynthConfig(
        calibration_gain_std=0.0, calibration_offset_std=0.0, hand_size_std=0.0
    )
    between_same, _ = _subject_spread(
        generate_glove_trajectories(same_hands, np.random.default_rng(20240611))
    )
    assert between_same < 0.6 * between


# ---------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"n_subjects": 0}, "n_subjects"),
        ({"n_subjects": 100}, "n_subjects"),
        ({"n_trials": 2.5}, "n_trials"),
        ({"rate_hz": 0.0}, "rate_hz"),
        ({"rate_hz": float("nan")}, "rate_hz"),
        ({"noise_std": -0.1}, "noise_std"),
        ({"quantisation_bits": 0}, "quantisation_bits"),
        ({"quantisation_bits": 12.0}, "quantisation_bits"),
        ({"objects": ()}, "objects"),
        ({"objects": ("screwdriver", "spaceship")}, "spaceship"),
        ({"objects": ("pen", "pen")}, "more than once"),
        ({"objects": "pen"}, "objects"),
        ({"closing_duration_s": -1.0}, "closing_duration_s"),
        ({"calibration_gain_std": float("inf")}, "calibration_gain_std"),
    ],
)
def test_config_rejects_bad_fields(kwargs, field):
    with pytest.raises(ValueError, match=re.escape(field)):
        GloveSynthConfig(**kwargs)


def test_generator_checks_argument_types():
    with pytest.raises(TypeError, match="Generator"):
        generate_glove_trajectories(GloveSynthConfig(), 42)
    with pytest.raises(ValueError, match="grasp_type 'fist'"):
        final_posture("fist", 0.03)
