"""Tests of the glove CSV importer, on CSV fixtures written into tmp_path."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.compute as pc
import pytest

from taskgrasp.data.glove_layout import GloveLayout, glove_recordings_schema
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.schemas import GLOVE_SENSORS, GLOVE_TRAJECTORIES
from taskgrasp.data.store import DatasetStore
from taskgrasp.recognition.glove_import import (
    GloveCsvOptions,
    GloveImportError,
    import_glove_csv,
)
from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories
from taskgrasp.recognition.hausdorff import pairwise_trajectory_distances
from taskgrasp.recognition.recorded_fixture import (
    PINNED,
    SENSORS,
    STUCK,
    SWITCH,
    FixtureConfig,
    write_recorded_like,
)

PATTERN = r"(?P<subject>s\d+)_(?P<object>\w+)_t(?P<trial>\d+)\.csv"
RAW_12BIT = GloveCsvOptions(raw_range=(0, 4095), filename_pattern=PATTERN)


def _raw(n: int, seed: int) -> np.ndarray:
    """Raw 12-bit readings, shape (n, 14)."""
    return np.random.default_rng(seed).integers(0, 4096, size=(n, 14))


def _write(path: Path, frame: pd.DataFrame) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    frame.to_csv(path, index=False)
    return path


def _sensors(table: pa.Table) -> np.ndarray:
    return table.column("sensors").combine_chunks().flatten().to_numpy().reshape(-1, 14)


def _rows(table: pa.Table, trajectory_id: str) -> pa.Table:
    return table.filter(pa.compute.equal(table.column("trajectory_id"), trajectory_id))


def _good_folder(root: Path) -> dict[str, np.ndarray]:
    raws = {
        "small_wrap/s01_screwdriver_t01": _raw(30, 1),
        "small_wrap/s02_screwdriver_t03": _raw(25, 2),
        "tripod/s01_pen_t02": _raw(40, 3),
    }
    for rel, raw in raws.items():
        _write(root / f"{rel}.csv", pd.DataFrame(raw, columns=GLOVE_SENSORS))
    return raws


# ---------------------------------------------------------------------------- layouts


def test_folder_layout_with_raw_12_bit_values(tmp_path):
    raws = _good_folder(tmp_path)
    result = import_glove_csv(tmp_path, RAW_12BIT)
    table = result.table
    assert table.schema.equals(GLOVE_TRAJECTORIES)
    assert result.skipped == []
    assert [p.relative_to(tmp_path).as_posix() for p in result.imported] == [
        "small_wrap/s01_screwdriver_t01.csv",
        "small_wrap/s02_screwdriver_t03.csv",
        "tripod/s01_pen_t02.csv",
    ]
    assert table.num_rows == 30 + 25 + 40
    assert table.column("trajectory_id").to_pylist() == sorted(
        table.column("trajectory_id").to_pylist()
    )
    for traj_id, raw in raws.items():
        rows = _rows(table, traj_id)
        np.testing.assert_allclose(_sensors(rows), raw / 4095, atol=1e-7)
        np.testing.assert_array_equal(rows.column("frame").to_numpy(), np.arange(len(raw)))
        np.testing.assert_allclose(rows.column("time_s").to_numpy(), np.arange(len(raw)) / 100)
    first = _rows(table, "small_wrap/s02_screwdriver_t03").slice(0, 1).to_pylist()[0]
    assert (first["subject"], first["object"], first["grasp_type"], first["trial"]) == (
        "s02",
        "screwdriver",
        "small_wrap",
        3,
    )
    assert set(table.column("grasp_type").to_pylist()) == {"small_wrap", "tripod"}


def test_column_layout_with_metadata_columns(tmp_path):
    rng = np.random.default_rng(4)
    for k, (grasp, obj) in enumerate([("power_sphere", "apple"), ("lateral_pinch", "key")]):
        values = rng.uniform(0, 1, size=(12, 14))
        frame = pd.DataFrame(values, columns=GLOVE_SENSORS)
        frame.insert(0, "grasp", grasp)
        frame.insert(1, "who", "p7")
        frame.insert(2, "thing", obj)
        frame["rep"] = k + 1
        _write(tmp_path / f"rec{k}.csv", frame)
    options = GloveCsvOptions(
        label_from="column",
        label_column="grasp",
        subject_column="who",
        object_column="thing",
        trial_column="rep",
    )
    table = import_glove_csv(tmp_path, options).table
    rows = table.to_pylist()
    assert {
        (r["trajectory_id"], r["grasp_type"], r["subject"], r["object"], r["trial"]) for r in rows
    } == {("rec0", "power_sphere", "p7", "apple", 1), ("rec1", "lateral_pinch", "p7", "key", 2)}
    assert table.num_rows == 24


def test_label_from_filename_pattern_and_defaults(tmp_path):
    _write(tmp_path / "tripod__a.csv", pd.DataFrame(_raw(5, 0) / 4095, columns=GLOVE_SENSORS))
    _write(tmp_path / "tripod__b.csv", pd.DataFrame(_raw(5, 1) / 4095, columns=GLOVE_SENSORS))
    options = GloveCsvOptions(
        label_from="filename", filename_pattern=r"(?P<grasp_type>\w+?)__\w\.csv"
    )
    table = import_glove_csv(tmp_path, options).table
    rows = table.to_pylist()
    assert {r["grasp_type"] for r in rows} == {"tripod"}
    assert {r["subject"] for r in rows} == {"unknown"} and {r["object"] for r in rows} == {
        "unknown"
    }
    # recordings without a trial number are numbered 1, 2 in read order
    trials = {r["trajectory_id"]: r["trial"] for r in rows}
    assert trials == {"tripod__a": 1, "tripod__b": 2}


def test_irregular_time_stamps_are_resampled_to_100_hz(tmp_path):
    rng = np.random.default_rng(11)
    steps_ms = rng.uniform(3.0, 17.0, size=120)
    steps_ms[60] = 85.0  # a gap
    t_ms = 1234.0 + np.r_[0.0, np.cumsum(steps_ms)]
    t_s = (t_ms - t_ms[0]) / 1000.0
    slope = np.linspace(0.1, 0.5, 14)  # 1/s
    intercept = np.linspace(0.05, 0.25, 14)
    values = intercept + slope * t_s[:, None]  # an analytic ramp: exact under linear interp.
    frame = pd.DataFrame(values * 1000.0, columns=GLOVE_SENSORS)
    frame.insert(0, "t_ms", t_ms)
    _write(tmp_path / "medium_wrap" / "ramp.csv", frame)
    options = GloveCsvOptions(time_column="t_ms", time_scale_s=0.001, raw_range=(0, 1000))
    table = import_glove_csv(tmp_path, options).table
    time_s = table.column("time_s").to_numpy()
    n_expected = int(np.floor(t_s[-1] * 100 + 1e-9)) + 1
    assert len(time_s) == n_expected
    np.testing.assert_allclose(time_s, np.arange(n_expected) / 100.0, rtol=0, atol=1e-12)
    expected = intercept + slope * time_s[:, None]
    np.testing.assert_allclose(_sensors(table), expected, atol=2e-7)
    with pytest.raises(GloveImportError, match=r"gap of 0\.085 s"):
        import_glove_csv(
            tmp_path,
            GloveCsvOptions(
                time_column="t_ms", time_scale_s=0.001, raw_range=(0, 1000), max_gap_s=0.05
            ),
        )


def test_files_without_time_use_input_rate(tmp_path):
    t = np.arange(11) / 50.0
    ramp = 0.1 + 0.5 * t[:, None] * np.ones(14)
    _write(tmp_path / "tripod" / "a.csv", pd.DataFrame(ramp, columns=GLOVE_SENSORS))
    table = import_glove_csv(tmp_path, GloveCsvOptions(input_rate_hz=50.0, rate_hz=100.0)).table
    assert table.num_rows == 21
    np.testing.assert_allclose(_sensors(table)[:, 3], 0.1 + 0.5 * np.arange(21) / 100, atol=1e-7)
    kept = import_glove_csv(tmp_path, GloveCsvOptions(input_rate_hz=50.0, rate_hz=None)).table
    assert kept.num_rows == 11
    np.testing.assert_allclose(kept.column("time_s").to_numpy(), t)


# ---------------------------------------------------------------------------- sensor columns


def test_sensor_columns_by_name_in_glove_order(tmp_path):
    raw = _raw(8, 5)
    names = [f"ch{k:02d}" for k in range(14)]
    frame = pd.DataFrame(raw, columns=names)[names[::-1]]  # file order reversed
    frame.insert(0, "comment", "x")
    _write(tmp_path / "tripod" / "a.csv", frame)
    options = GloveCsvOptions(raw_range=(0, 4095), sensor_columns=names)
    assert options.sensor_columns == tuple(names)
    table = import_glove_csv(tmp_path, options).table
    np.testing.assert_allclose(_sensors(table), raw / 4095, atol=1e-7)


def test_sensor_columns_by_index(tmp_path):
    raw = _raw(8, 6)
    frame = pd.DataFrame(raw, columns=[f"c{k}" for k in range(14)])
    frame.insert(0, "timestamp", np.arange(8) * 0.01)
    frame.insert(5, "junk", 7)
    _write(tmp_path / "tripod" / "a.csv", frame)
    positions = [1, 2, 3, 4] + list(range(6, 16))  # skip timestamp (0) and junk (5)
    options = GloveCsvOptions(raw_range=(0, 4095), sensor_columns=positions)
    np.testing.assert_allclose(
        _sensors(import_glove_csv(tmp_path, options).table), raw / 4095, atol=1e-7
    )


def test_default_sensor_columns_are_matched_by_glove_name(tmp_path):
    raw = _raw(6, 7)
    shuffled = list(np.random.default_rng(0).permutation(GLOVE_SENSORS))
    frame = pd.DataFrame(raw, columns=GLOVE_SENSORS)[shuffled]
    _write(tmp_path / "tripod" / "a.csv", frame)
    table = import_glove_csv(tmp_path, GloveCsvOptions(raw_range=(0, 4095))).table
    np.testing.assert_allclose(_sensors(table), raw / 4095, atol=1e-7)


# ---------------------------------------------------------------------------- bad files


def _header() -> str:
    return ",".join(GLOVE_SENSORS)


def _row(value: str = "100") -> str:
    return ",".join([value] * 14)


BAD_FILES = {
    "empty": ("", "is empty"),
    "header_only": (_header() + "\n", "no data rows"),
    "too_few_columns": (
        ",".join(GLOVE_SENSORS[:13]) + ("\n" + ",".join(["1"] * 13)) * 2,
        "but the first file has",
    ),
    "ragged_row": (
        _header() + "\n" + _row() + "\n" + _row() + ",5\n",
        "different number of fields",
    ),
    "nan_value": (
        _header() + "\n" + _row() + "\n" + _row().replace("100", "NaN", 1) + "\n",
        "missing value",
    ),
    "non_numeric": (
        _header() + "\n" + _row() + "\n" + _row().replace("100", "abc", 1) + "\n",
        "non-numeric",
    ),
    "out_of_range": (
        _header() + "\n" + _row() + "\n" + _row("5000") + "\n",
        "outside the raw range",
    ),
    "one_frame": (_header() + "\n" + _row() + "\n", "at least 2 frames"),
}


@pytest.mark.parametrize("kind", sorted(BAD_FILES))
def test_each_bad_file_kind_is_skipped_with_its_name(tmp_path, kind):
    _good_folder(tmp_path)
    text, expected = BAD_FILES[kind]
    bad = tmp_path / "small_wrap" / f"s03_pen_t01_{kind}.csv"
    bad.write_text(text)
    options = GloveCsvOptions(raw_range=(0, 4095), on_error="skip")
    result = import_glove_csv(tmp_path, options)
    assert len(result.imported) == 3
    assert [p for p, _ in result.skipped] == [bad]
    reason = result.skipped[0][1]
    assert f"small_wrap/s03_pen_t01_{kind}.csv" in reason
    assert expected in reason, reason
    assert "s03_pen_t01" not in "".join(result.table.column("trajectory_id").to_pylist())


def test_undecodable_and_label_and_time_problems_are_skipped(tmp_path):
    _good_folder(tmp_path)
    (tmp_path / "tripod" / "binary.csv").write_bytes(b"\xff\xfe\x00\x81\x9c" * 50)
    _write(tmp_path / "smallwrap" / "typo.csv", pd.DataFrame(_raw(4, 0), columns=GLOVE_SENSORS))
    _write(tmp_path / "top_level.csv", pd.DataFrame(_raw(4, 0), columns=GLOVE_SENSORS))
    back = pd.DataFrame(_raw(4, 0), columns=GLOVE_SENSORS)
    back.insert(0, "t", [0.0, 0.01, 0.03, 0.02])
    _write(tmp_path / "tripod" / "backwards.csv", back)
    timed = pd.DataFrame(_raw(4, 0), columns=GLOVE_SENSORS)
    timed.insert(0, "t", [0.0, 0.01, 0.02, 0.03])
    _write(tmp_path / "tripod" / "timed.csv", timed)
    options = GloveCsvOptions(
        raw_range=(0, 4095), time_column="t", on_error="skip", time_resets="refuse"
    )
    # the good files have no "t" column: they are skipped too, naming the missing column
    result = import_glove_csv(tmp_path, GloveCsvOptions(raw_range=(0, 4095), on_error="skip"))
    reasons = dict((p.name, r) for p, r in result.skipped)
    assert "binary.csv" in reasons["binary.csv"] and "UTF-8" in reasons["binary.csv"]
    assert "did you mean 'small_wrap'" in reasons["typo.csv"]
    assert "class sub-folder" in reasons["top_level.csv"]
    with_time = import_glove_csv(tmp_path, options)
    assert [p.name for p in with_time.imported] == ["timed.csv"]
    reasons = dict((p.name, r) for p, r in with_time.skipped)
    assert "resets or goes back" in reasons["backwards.csv"]
    assert "--time-resets continue (one clock) or split" in reasons["backwards.csv"]
    assert "data row 4" in reasons["backwards.csv"]
    assert "no column 't'" in reasons["s01_pen_t02.csv"]


def test_reject_mode_raises_naming_the_file(tmp_path):
    _good_folder(tmp_path)
    bad = tmp_path / "tripod" / "s09_coin_t01.csv"
    bad.write_text(_header() + "\n" + _row() + "\n" + _row("4096") + "\n")
    with pytest.raises(GloveImportError, match=re.escape("s09_coin_t01.csv")) as info:
        import_glove_csv(tmp_path, GloveCsvOptions(raw_range=(0, 4095), on_error="reject"))
    assert info.value.path == bad
    assert "outside the raw range (0, 4095)" in str(info.value)
    assert "--on-error skip" not in str(info.value)  # a value problem: the fix is the range
    assert "--raw-range" in str(info.value) and "(a problem of this file)" in str(info.value)
    assert isinstance(info.value, ValueError)


def test_nothing_imported_is_an_error(tmp_path):
    (tmp_path / "tripod").mkdir()
    (tmp_path / "tripod" / "a.csv").write_text("")
    with pytest.raises(GloveImportError, match="no glove file .* could be imported"):
        import_glove_csv(tmp_path, GloveCsvOptions(on_error="skip"))
    with pytest.raises(GloveImportError, match="no files matching"):
        import_glove_csv(tmp_path / "tripod", GloveCsvOptions(file_glob="*.tsv"))
    with pytest.raises(GloveImportError, match="does not exist"):
        import_glove_csv(tmp_path / "missing", GloveCsvOptions())


# ---------------------------------------------------------------- whole-import properties


def test_import_is_deterministic_and_writes_nothing(tmp_path):
    _good_folder(tmp_path)
    before = sorted((p, p.stat().st_mtime_ns) for p in tmp_path.rglob("*"))
    a = import_glove_csv(tmp_path, RAW_12BIT)
    b = import_glove_csv(tmp_path, RAW_12BIT)
    assert a.table.equals(b.table)
    assert sorted((p, p.stat().st_mtime_ns) for p in tmp_path.rglob("*")) == before


def test_round_trip_of_synthetic_data_through_raw_csv(tmp_path):
    config = GloveSynthConfig(n_subjects=2, n_trials=2, objects=("screwdriver", "coin"))
    synthetic = generate_glove_trajectories(config, np.random.default_rng(1))
    frame = synthetic.to_pandas()
    for traj_id, rows in frame.groupby("trajectory_id"):
        subject, obj, grasp, trial = traj_id.split("-")
        raw = np.rint(np.stack(rows["sensors"].to_numpy()).astype(float) * 4095).astype(int)
        _write(
            tmp_path / grasp / f"{subject}_{obj}_{trial}.csv",
            pd.DataFrame(raw, columns=GLOVE_SENSORS),
        )
    imported = import_glove_csv(tmp_path, RAW_12BIT).table
    assert imported.num_rows == synthetic.num_rows
    for name in ("subject", "object", "grasp_type", "trial", "frame", "time_s"):
        a = sorted(
            zip(
                synthetic.column("subject").to_pylist(),
                synthetic.column(name).to_pylist(),
                strict=True,
            )
        )
        b = sorted(
            zip(
                imported.column("subject").to_pylist(),
                imported.column(name).to_pylist(),
                strict=True,
            )
        )
        assert a == b, name
    # identical sensor values (12-bit grid survives the raw round trip)
    synth_sorted = synthetic.sort_by(
        [
            ("subject", "ascending"),
            ("object", "ascending"),
            ("grasp_type", "ascending"),
            ("trial", "ascending"),
            ("frame", "ascending"),
        ]
    )
    imp_sorted = imported.sort_by(
        [
            ("subject", "ascending"),
            ("object", "ascending"),
            ("grasp_type", "ascending"),
            ("trial", "ascending"),
            ("frame", "ascending"),
        ]
    )
    np.testing.assert_array_equal(_sensors(synth_sorted), _sensors(imp_sorted))


# ---------------------------------------------------------------------------- options


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"label_from": "path"}, "--label-from"),
        ({"on_error": "ignore"}, "--on-error"),
        ({"label_kind": "tool"}, "--label-kind: must be one of grasp_type, object"),
        ({"time_resets": "wrap"}, "--time-resets"),
        ({"sensor_columns": ["a"] * 3}, "--sensor-columns: lists a column twice"),
        ({"imu_columns": ["a", "b", "c"]}, "four columns (w, x, y, z) per IMU"),
        ({"columns": ["a", "b", "a"]}, "--columns: names ['a'] more than once"),
        ({"session_from": "folder:x"}, "--session-from: folder:K"),
        ({"session_from": "path:x"}, "--session-from: must be folder:K"),
        ({"sensor_columns": list(range(13)) + ["x"]}, "not a mix"),
        ({"sensor_columns": [0] * 14}, "twice"),
        ({"sensor_columns": list(range(-1, 13))}, "int >= 0"),
        ({"raw_range": (4095, 0)}, "--raw-range: must be LO HI with LO < HI"),
        ({"rate_hz": 0}, "--rate-hz"),
        ({"time_scale_s": -1.0}, "--time-scale-s"),
        ({"label_from": "filename"}, "--filename-pattern: is needed"),
        ({"label_from": "filename", "filename_pattern": r"(?P<subject>\w+)\.csv"}, "grasp_type"),
        ({"filename_pattern": r"(?P<subject>\w+"}, "not a valid regular expression"),
        ({"filename_pattern": r"(?P<hand>\w+)\.csv"}, "unknown named groups"),
        ({"allowed_grasp_types": ()}, "--allowed-grasp-types"),
    ],
)
def test_options_reject_bad_values(kwargs, needle):
    with pytest.raises(ValueError, match=re.escape(needle)):
        GloveCsvOptions(**kwargs)


def test_allowed_grasp_types_restrict_labels(tmp_path):
    _good_folder(tmp_path)
    options = GloveCsvOptions(raw_range=(0, 4095), allowed_grasp_types=["tripod"], on_error="skip")
    result = import_glove_csv(tmp_path, options)
    assert set(result.table.column("grasp_type").to_pylist()) == {"tripod"}
    assert len(result.skipped) == 2
    assert all("'small_wrap' (from its folder name)" in r for _, r in result.skipped)


# ------------------------------------------------------- recorded data (issue 16 obstacles)


NAMES3 = ("bend_a", "bend_b", "press_c")


def _headerless(path: Path, rows: np.ndarray, sep: str = ",", fmt: str = "{:g}") -> Path:
    """Write ``rows`` (n, k) as a header-less text file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(sep.join(fmt.format(v) for v in row) + "\n" for row in rows))
    return path


def _recorded_rows(n: int, seed: int, t0: float = 0.0) -> np.ndarray:
    """counter, time (s, 10 ms), 3 raw sensors 0..1000, one IMU quaternion: shape (n, 9)."""
    rng = np.random.default_rng(seed)
    counter = 4680 + np.arange(n)
    t = t0 + np.arange(n) * 0.01
    raw = rng.integers(0, 1001, size=(n, 3))
    half = np.linspace(0.1, 0.4, n)[:, None]
    quat = np.hstack([np.cos(half), np.sin(half) * np.array([0.6, 0.0, 0.8])])
    return np.column_stack([counter, t, raw, quat])


RECORDED = GloveCsvOptions(
    has_header=False,
    columns=("counter", "time", *NAMES3, "imu_qw", "imu_qx", "imu_qy", "imu_qz"),
    imu_columns=("imu_qw", "imu_qx", "imu_qy", "imu_qz"),
    label_kind="object",
    raw_range=(0, 1000),
    rate_hz=None,
)


def test_obstacle1_default_glob_finds_txt_and_the_error_names_the_flag(tmp_path):
    _headerless(tmp_path / "mug" / "a.txt", _recorded_rows(5, 0))
    _headerless(tmp_path / "pen" / "b.csv", _recorded_rows(6, 1))
    result = import_glove_csv(tmp_path, RECORDED)
    assert [p.name for p in result.imported] == ["a.txt", "b.csv"]
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "c.dat").write_text("1,2\n")
    with pytest.raises(GloveImportError) as info:
        import_glove_csv(tmp_path / "other", RECORDED)
    assert "--file-glob" in str(info.value) and "file_glob" not in str(info.value)
    only_dat = import_glove_csv(
        tmp_path, GloveCsvOptions(**{**vars(RECORDED), "file_glob": "**/*.txt"})
    )
    assert [p.name for p in only_dat.imported] == ["a.txt"]


def test_obstacle2_object_labels_and_the_unknown_label_error(tmp_path):
    _headerless(tmp_path / "mug" / "a.txt", _recorded_rows(5, 0))
    grasp = GloveCsvOptions(**{**vars(RECORDED), "label_kind": "grasp_type"})
    with pytest.raises(GloveImportError) as info:
        import_glove_csv(tmp_path, grasp)
    message = str(info.value)
    assert "'mug'" in message and "--label-kind object" in message
    assert "--allowed-grasp-types" in message and "on_error" not in message
    assert "an option that affects all files" in message
    table = import_glove_csv(tmp_path, RECORDED).table
    assert set(table.column("object").to_pylist()) == {"mug"}
    assert set(table.column("grasp_type").to_pylist()) == {""}
    allowed = GloveCsvOptions(**{**vars(grasp), "allowed_grasp_types": ("mug",)})
    assert set(import_glove_csv(tmp_path, allowed).table.column("grasp_type").to_pylist()) == {
        "mug"
    }


def test_obstacle3_headerless_files_keep_every_line_and_their_time(tmp_path):
    rows = _recorded_rows(40, 2, t0=12.5)
    _headerless(tmp_path / "mug" / "a.txt", rows)
    # without --no-header: refused, saying the file seems to have no header
    header = GloveCsvOptions(label_kind="object", raw_range=(0, 1000))
    with pytest.raises(GloveImportError) as info:
        import_glove_csv(tmp_path, header)
    assert "seems to have no header" in str(info.value)
    assert "--no-header --columns" in str(info.value) and "'4680,12.5," in str(info.value)
    # named fields: all 40 lines are frames, the time stamps are the file's (from 12.5 s)
    table = import_glove_csv(tmp_path, RECORDED).table
    assert table.num_rows == 40
    np.testing.assert_allclose(table.column("time_s").to_numpy(), rows[:, 1] - 12.5, atol=1e-9)
    np.testing.assert_allclose(_sensors_d(table, 3), rows[:, 2:5] / 1000, atol=1e-7)
    # positions for everything, time included; the counter (position 0) is not a sensor
    by_position = GloveCsvOptions(
        has_header=False, time_column=1, sensor_columns=(2, 3, 4), label_kind="object",
        raw_range=(0, 1000), rate_hz=None,
    )  # fmt: skip
    positional = import_glove_csv(tmp_path, by_position)
    assert positional.layout.sensors == ("col2", "col3", "col4")
    np.testing.assert_array_equal(_sensors_d(positional.table, 3), _sensors_d(table, 3))
    np.testing.assert_array_equal(positional.table.column("time_s"), table.column("time_s"))
    # resampled to 50 Hz from the file's own clock: 0.39 s -> 20 frames at 0.02 s
    at_50 = import_glove_csv(tmp_path, GloveCsvOptions(**{**vars(RECORDED), "rate_hz": 50.0}))
    np.testing.assert_allclose(at_50.table.column("time_s").to_numpy(), np.arange(20) / 50)
    # --no-header on a file that has a header is refused too
    _write(tmp_path / "pen" / "h.csv", pd.DataFrame(rows[:, :5], columns=["c", "t", *NAMES3]))
    with pytest.raises(GloveImportError, match="looks like a header .* drop --no-header"):
        import_glove_csv(tmp_path, RECORDED)


def test_obstacle3_wrong_column_count_names_the_flag(tmp_path):
    _headerless(tmp_path / "mug" / "a.txt", _recorded_rows(5, 0))
    short = GloveCsvOptions(**{**vars(RECORDED), "columns": RECORDED.columns[:-1],
                               "imu_columns": None})  # fmt: skip
    with pytest.raises(GloveImportError, match=r"has 9 fields per line .* --columns names 8"):
        import_glove_csv(tmp_path, short)


def _sensors_d(table: pa.Table, d: int) -> np.ndarray:
    return table.column("sensors").combine_chunks().flatten().to_numpy().reshape(-1, d)


def test_obstacle4_any_sensor_count_keeps_the_users_names_and_imu(tmp_path):
    rows = _recorded_rows(30, 3)
    _headerless(tmp_path / "mug" / "a.txt", rows, fmt="{:.6f}")
    result = import_glove_csv(tmp_path, RECORDED)
    assert result.kind == "glove_recordings"
    assert result.layout == GloveLayout(sensors=NAMES3, imu=("imu",), label_kind="object")
    assert GloveLayout.from_schema(result.table.schema) == result.layout
    imu = result.table.column("imu").combine_chunks().flatten().to_numpy().reshape(-1, 4)
    written = np.array([[float(f"{v:.6f}") for v in row] for row in rows[:, 5:]])
    np.testing.assert_array_equal(imu, written.astype(np.float32))  # as recorded, not scaled
    # one sensor, named by a header, is a dataset too
    one = tmp_path / "one"
    _write(one / "pen" / "a.csv", pd.DataFrame({"Time (s)": rows[:, 1], "Palm Arch": rows[:, 2]}))
    single = import_glove_csv(one, GloveCsvOptions(label_kind="object", raw_range=(0, 1000),
                                                   time_column="Time (s)"))  # fmt: skip
    assert single.layout.sensors == ("palm_arch",)
    np.testing.assert_allclose(_sensors_d(single.table, 1)[:, 0], rows[:, 2] / 1000, atol=1e-7)


def test_obstacle5_sessions_from_file_names_folders_or_columns(tmp_path):
    for name in ("20240312_101500.txt", "20240319_090000.txt"):
        _headerless(tmp_path / "mug" / name, _recorded_rows(6, len(name)))
    by_name = GloveCsvOptions(**{**vars(RECORDED), "session_from": r"filename:(?P<session>\d{8})_"})
    table = import_glove_csv(tmp_path, by_name).table
    sessions = dict(zip(table.column("trajectory_id").to_pylist(),
                        table.column("session").to_pylist(), strict=True))  # fmt: skip
    assert sessions == {"mug/20240312_101500": "20240312", "mug/20240319_090000": "20240319"}
    assert set(table.column("subject").to_pylist()) == {"unknown"}
    subject = GloveCsvOptions(**{**vars(by_name), "subject_from": "value:p01"})
    assert set(import_glove_csv(tmp_path, subject).table.column("subject").to_pylist()) == {"p01"}
    default = import_glove_csv(
        tmp_path, GloveCsvOptions(**{**vars(RECORDED), "default_session": "s1"})
    )
    assert set(default.table.column("session").to_pylist()) == {"s1"}
    nested = tmp_path / "nested"
    _headerless(nested / "day1" / "mug" / "a.txt", _recorded_rows(6, 0))
    _headerless(nested / "day2" / "mug" / "a.txt", _recorded_rows(6, 1))
    folder = import_glove_csv(
        nested, GloveCsvOptions(**{**vars(RECORDED), "session_from": "folder:0"})
    )
    assert sorted(set(folder.table.column("session").to_pylist())) == ["day1", "day2"]
    assert set(folder.table.column("object").to_pylist()) == {"mug"}
    with pytest.raises(GloveImportError, match=r"--session-from folder:3 does not exist"):
        import_glove_csv(nested, GloveCsvOptions(**{**vars(RECORDED), "session_from": "folder:3"}))


def test_delimiters_are_detected_per_file(tmp_path):
    rows = _recorded_rows(12, 4)
    for name, sep in (("comma", ","), ("comma_space", ", "), ("tab", "\t"), ("spaces", "   ")):
        _headerless(tmp_path / "mug" / f"{name}.txt", rows, sep=sep, fmt="{:.6f}")
    result = import_glove_csv(tmp_path, RECORDED)
    assert sorted(r.delimiter for r in result.reports) == sorted([",", ",", "\t", r"\s+"])
    sensors = _sensors_d(result.table, 3).reshape(4, 12, 3)
    for k in range(1, 4):
        np.testing.assert_array_equal(sensors[k], sensors[0])
    forced = GloveCsvOptions(**{**vars(RECORDED), "delimiter": "tab", "on_error": "skip"})
    assert [p.name for p in import_glove_csv(tmp_path, forced).imported] == ["tab.txt"]


def test_time_units_resets_and_gaps(tmp_path):
    rows = _recorded_rows(20, 5)
    rows[:, 1] *= 1000.0  # ms
    gap = np.delete(rows, range(8, 13), axis=0)  # 5 packets lost: a 60 ms step
    _headerless(tmp_path / "mug" / "gap.txt", gap)
    reset = np.vstack([rows[:10], rows[:10]])  # the clock restarts mid-file
    _headerless(tmp_path / "pen" / "reset.txt", reset)
    ms = {**vars(RECORDED), "time_scale_s": 0.001}
    with pytest.raises(
        GloveImportError, match=r"reset\.txt.* resets or goes back.*--time-resets continue"
    ):
        import_glove_csv(tmp_path, GloveCsvOptions(**{**ms, "time_resets": "refuse"}))
    # the default continues the clock: one trajectory, one repaired stamp, 10 ms steps
    kept = import_glove_csv(tmp_path, GloveCsvOptions(**ms))
    report = {r.path.name: r for r in kept.reports}
    assert (report["reset.txt"].runs, report["reset.txt"].clock_repairs) == (1, 1)
    assert report["gap.txt"].clock_repairs == 0
    reset_rows = kept.table.filter(pc.equal(kept.table["trajectory_id"], "pen/reset"))
    np.testing.assert_allclose(np.diff(reset_rows["time_s"].to_numpy()), 0.01, atol=1e-9)
    assert reset_rows.num_rows == 20
    result = import_glove_csv(tmp_path, GloveCsvOptions(**{**ms, "time_resets": "split"}))
    ids = sorted(set(result.table.column("trajectory_id").to_pylist()))
    assert ids == ["mug/gap", "pen/reset#run1", "pen/reset#run2"]
    assert result.table.num_rows == 15 + 20  # every line is a frame (--keep-rate)
    report = {r.path.name: r for r in result.reports}
    assert (report["gap.txt"].gaps, report["gap.txt"].lost_packets) == (1, 5)
    assert report["gap.txt"].longest_gap_s == pytest.approx(0.06)
    assert (report["reset.txt"].runs, report["reset.txt"].gaps) == (2, 0)
    # resampled at 100 Hz, the gap is interpolated: 0.19 s -> 20 frames
    _headerless(tmp_path / "gap_only" / "mug" / "gap.txt", gap)
    resampled = import_glove_csv(tmp_path / "gap_only", GloveCsvOptions(**{**ms, "rate_hz": 100.0}))
    assert resampled.table.num_rows == 20
    with pytest.raises(GloveImportError, match=r"gap of 0\.06 s, longer than --max-gap-s 0\.05"):
        import_glove_csv(tmp_path, GloveCsvOptions(**{**ms, "time_resets": "split",
                                                      "max_gap_s": 0.05}))  # fmt: skip


def test_layout_survives_the_store_round_trip(tmp_path):
    layout = GloveLayout(sensors=NAMES3, groups={"bend": ("bend_a", "bend_b")}, imu=("hand",),
                         label_kind="object")  # fmt: skip
    _headerless(tmp_path / "rec" / "mug" / "a.txt", _recorded_rows(8, 6))
    options = GloveCsvOptions(**{**vars(RECORDED), "sensor_groups": {"bend": ("bend_a", "bend_b")},
                                 "imu_names": ("hand",)})  # fmt: skip
    result = import_glove_csv(tmp_path / "rec", options)
    assert result.layout == layout and result.schema.equals(glove_recordings_schema(layout))
    store = DatasetStore(tmp_path / "store")
    store.write("rec", "1.0.0", result.table, kind=result.kind, schema=result.schema,
                provenance=Provenance("test", "synthetic"))  # fmt: skip
    assert GloveLayout.from_schema(store.load("rec@1.0.0").schema) == layout
    assert GloveLayout.from_schema(store.load("rec", columns=["sensors"]).schema) == layout
    assert GloveLayout.from_schema(store.verify("rec@1.0.0").schema) == layout
    assert store.load("rec").equals(result.table)


def _knn_accuracy(D: np.ndarray, train: np.ndarray, test: np.ndarray, y: np.ndarray) -> float:
    """5-NN (majority, ties to the alphabetically first label) accuracy on ``test``."""
    sub = D[np.ix_(test, train)].copy()
    if np.array_equal(train, test):
        np.fill_diagonal(sub, np.inf)  # leave-one-out
    near = y[train][np.argsort(sub, axis=1, kind="stable")[:, :5]]
    votes = [max(sorted(set(row)), key=list(row).count) for row in near]
    return float(np.mean(np.array(votes) == y[test]))


def test_recorded_fixture_separates_classes_once_the_broken_channels_are_dropped(tmp_path):
    """Raw Hausdorff 5-NN on the SYNTHETIC fixture (96 files, seed 7): the classes separate
    well without the pinned, stuck and switch channels (leave-one-out 0.958, across sessions
    0.938 / 0.979), and the session-pinned channel ruins training on one session and testing
    on the other with all 23 channels (0.25 / 0.17)."""
    fixture = write_recorded_like(tmp_path, np.random.default_rng(7), FixtureConfig(8))
    options = GloveCsvOptions(
        has_header=False, columns=fixture.columns, imu_columns=fixture.imu_columns,
        label_kind="object", raw_range=(0, 1000), session_from=r"filename:(?P<session>\d{8})_",
    )  # fmt: skip
    frame = import_glove_csv(tmp_path, options).table.to_pandas()
    groups = list(frame.groupby("trajectory_id"))
    trajectories = [np.stack(rows["sensors"]).astype(float) for _, rows in groups]
    y = np.array([rows["object"].iloc[0] for _, rows in groups])
    session = np.array([rows["session"].iloc[0] for _, rows in groups])
    assert len(trajectories) == 96 and sorted(set(session)) == ["20240312", "20240319"]
    keep = [i for i, s in enumerate(SENSORS) if s not in (PINNED, STUCK, SWITCH)]
    every = np.ones(len(y), bool)
    a, b = session == "20240312", session == "20240319"
    screened = pairwise_trajectory_distances([x[:, keep] for x in trajectories])
    assert _knn_accuracy(screened, every, every, y) >= 0.9
    assert _knn_accuracy(screened, a, b, y) >= 0.85 and _knn_accuracy(screened, b, a, y) >= 0.85
    raw = pairwise_trajectory_distances(trajectories)
    assert _knn_accuracy(raw, a, b, y) <= 0.5 and _knn_accuracy(raw, b, a, y) <= 0.5


def test_trailing_separator_bom_and_crlf_add_no_field(tmp_path):
    rows = _recorded_rows(6, 8)
    text = "".join(", ".join(f"{v:g}" for v in row) + ", \r\n" for row in rows)
    (tmp_path / "mug").mkdir()
    (tmp_path / "mug" / "a.txt").write_bytes(b"\xef\xbb\xbf" + text.encode())
    table = import_glove_csv(tmp_path, RECORDED).table
    assert table.num_rows == 6
    np.testing.assert_allclose(_sensors_d(table, 3), rows[:, 2:5] / 1000, atol=1e-7)


def test_quaternion_sign_flips_are_aligned_before_resampling(tmp_path):
    rows = _recorded_rows(20, 9)
    rows[10:, 5:] *= -1.0  # the same rotations, the other sign: a naive mean would pass 0
    _headerless(tmp_path / "mug" / "a.txt", rows, fmt="{:.9f}")
    kept = import_glove_csv(tmp_path, RECORDED).table
    imu_kept = kept.column("imu").combine_chunks().flatten().to_numpy().reshape(-1, 4)
    np.testing.assert_allclose(imu_kept, rows[:, 5:], atol=1e-7)  # as recorded
    at_200 = import_glove_csv(tmp_path, GloveCsvOptions(**{**vars(RECORDED), "rate_hz": 200.0}))
    q = at_200.table.column("imu").combine_chunks().flatten().to_numpy().reshape(-1, 4)
    assert len(q) == 39
    np.testing.assert_allclose(q[::2], rows[:, 5:] * np.where(np.arange(20) < 10, 1, -1)[:, None],
                               atol=1e-6)  # fmt: skip
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-3)  # no collapse to 0


def test_a_cut_off_last_line_is_dropped_and_reported_but_a_hole_elsewhere_is_refused(tmp_path):
    rows = _recorded_rows(12, 3)
    path = _headerless(tmp_path / "rec" / "mug" / "stopped.txt", rows)
    with path.open("a") as out:
        out.write("4692,0.12,517,3")  # the recorder stopped while writing this line
    result = import_glove_csv(tmp_path / "rec", RECORDED)
    (report,) = result.reports
    assert report.truncated_last_line and report.lines == 12 and result.table.num_rows == 12
    np.testing.assert_allclose(
        np.stack(result.table["sensors"].to_numpy(zero_copy_only=False))[-1], rows[-1, 2:5] / 1000
    )
    holed = rows.astype(object)
    holed[5, 3] = ""
    _headerless(tmp_path / "hole" / "mug" / "hole.txt", holed, fmt="{}")
    with pytest.raises(GloveImportError, match=r"hole\.txt.*missing value.*data row 6"):
        import_glove_csv(tmp_path / "hole", RECORDED)
