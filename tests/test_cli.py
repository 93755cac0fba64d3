"""The taskgrasp command: one clear line and a non-zero exit on user mistakes."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np
import pytest

from taskgrasp import cli
from taskgrasp.data.glove_layout import GloveLayout
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.schemas import GLOVE_SENSORS
from taskgrasp.data.store import DatasetStore
from taskgrasp.recognition.recorded_fixture import (
    PINNED,
    SENSOR_GROUPS,
    SENSORS,
    STUCK,
    SWITCH,
    FixtureConfig,
    write_recorded_like,
)

NAME = "glove_trajectories"


@pytest.fixture
def store(tmp_path, glove_table):
    store = DatasetStore(tmp_path / "store")
    store.write(
        NAME,
        "1.0.0",
        glove_table,
        kind=NAME,
        provenance=Provenance("test", "synthetic"),
        card="# card",
    )
    return store


def run(store, *argv):
    return cli.main(["--root", store.root, *argv])


def test_list_show_verify(store, capsys):
    assert run(store, "datasets", "list") == 0
    out = capsys.readouterr().out
    assert f"{NAME}@1.0.0" in out and "synthetic" in out and "300" in out
    assert run(store, "datasets", "show", NAME) == 0
    out = capsys.readouterr().out
    assert "source: synthetic" in out and "SYNTHETIC" in out
    assert "fixed_size_list<item: float>[14]" in out
    # distinct counts of the text columns: 6 trajectories, 2 subjects, 2 grasp types
    assert any(
        line.split()[:1] == ["trajectory_id"] and line.split()[-1] == "6"
        for line in out.splitlines()
    )
    assert run(store, "datasets", "verify", f"{NAME}@1.0.0") == 0
    assert "OK" in capsys.readouterr().out


def test_verify_names_the_damaged_file_and_fails(store, capsys):
    victim = next(Path(store.root).rglob("file-000.parquet"))
    raw = bytearray(victim.read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    victim.write_bytes(bytes(raw))
    assert run(store, "datasets", "verify", f"{NAME}@1.0.0") == cli.EXIT_FAILED
    err = capsys.readouterr().err
    assert "file-000.parquet" in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["datasets", "show", "nope"], "taskgrasp datasets build nope"),
        (["datasets", "show", f"{NAME}@9.9.9"], "versions of glove_trajectories there: 1.0.0"),
        (["datasets", "show", "Bad Name"], "not valid"),
        (["datasets", "build", "no_such_recipe"], "recipes in conf/dataset/"),
        (["datasets", "build", NAME, "--version", "1.0"], "MAJOR.MINOR.PATCH"),
        (["datasets", "build", NAME, "params.n_trials=3", "bogus=1"], "unknown keys ['bogus']"),
        (["run", "no_such_experiment"], "experiments: benchmark_datasets"),
    ],
)
def test_user_mistakes_give_one_line(store, capsys, argv, expected):
    assert run(store, *argv) == cli.EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert expected in err and len(err.splitlines()) == 1 and err.startswith("taskgrasp: error:")


def test_build_refuses_existing_version_and_exist_ok_checks_recipe(store, capsys):
    assert run(store, "datasets", "build", NAME) == cli.EXIT_USAGE
    assert "immutable" in capsys.readouterr().err
    # exist-ok verifies, but the stored version came from another generator: refused
    assert run(store, "datasets", "build", NAME, "--exist-ok") == cli.EXIT_USAGE
    assert "another recipe" in capsys.readouterr().err
    assert DatasetStore(store.root).verify(f"{NAME}@1.0.0").num_rows == 300


def _recordings(root: Path) -> None:
    """Two good 12-bit recordings in grasp-type folders and one file with a NaN."""
    rng = np.random.default_rng(5)
    header = ",".join(GLOVE_SENSORS)
    for rel in (
        "small_wrap/s01_screwdriver_t01.csv",
        "tripod/s02_pen_t02.csv",
        "tripod/s02_pen_t03.csv",
    ):
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        rows = rng.integers(0, 4096, size=(20, 14)).astype(str)
        if rel.endswith("t03.csv"):
            rows[5, 3] = "nan"
        path.write_text(header + "\n" + "\n".join(",".join(r) for r in rows) + "\n")


def test_import_glove_skip_and_reject(tmp_path, capsys):
    _recordings(tmp_path / "rec")
    store = DatasetStore(tmp_path / "store")
    common = [
        "--root",
        store.root,
        "datasets",
        "import-glove",
        str(tmp_path / "rec"),
        "--name",
        "my_glove",
        "--raw-range",
        "0",
        "4095",
        "--filename-pattern",
        r"(?P<subject>s\d+)_(?P<object>\w+)_t(?P<trial>\d+)\.csv",
    ]
    assert cli.main([*common, "--on-error", "reject"]) == cli.EXIT_USAGE
    err = capsys.readouterr().err
    assert "s02_pen_t03.csv" in err and len(err.strip().splitlines()) == 1
    assert store.versions("my_glove") == []  # nothing half-written
    assert cli.main([*common, "--on-error", "skip", "--licence", "CC-BY-4.0"]) == 0
    captured = capsys.readouterr()
    assert "skipped" in captured.err and "s02_pen_t03.csv" in captured.err
    assert "imported 2 files (1 skipped) as my_glove@1.0.0 (kind glove_trajectories" in captured.out
    assert "): 40 frames" in captured.out
    manifest = store.verify("my_glove@1.0.0")
    assert manifest.provenance.source == "recorded"
    assert manifest.provenance.licence == "CC-BY-4.0"
    table = store.load("my_glove")
    assert sorted(set(table["grasp_type"].to_pylist())) == ["small_wrap", "tripod"]
    assert sorted(set(table["subject"].to_pylist())) == ["s01", "s02"]
    assert cli.main([*common, "--on-error", "skip"]) == cli.EXIT_USAGE
    assert "already exists" in capsys.readouterr().err


# ---------------------------------------------------- recorded-like fixture (issue 16)

SMALL = FixtureConfig(n_per_class_session=3)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """The SYNTHETIC recorded-like fixture, 36 files, imported resampled and as recorded."""
    root = tmp_path_factory.mktemp("recorded")
    fixture = write_recorded_like(root / "rec", np.random.default_rng(7), SMALL)
    store = DatasetStore(root / "store")
    outputs = []
    for argv in (fixture.import_argv("fx"), [*fixture.import_argv("fx", "1.0.1"), "--keep-rate"]):
        buffer = io.StringIO()
        with contextlib.redirect_stdout(buffer):
            assert cli.main(["--root", store.root, *argv]) == 0
        outputs.append(buffer.getvalue())
    return fixture, store, outputs


def _per_trajectory(table) -> dict[str, dict]:
    frame = table.to_pandas()
    return {tid: rows for tid, rows in frame.groupby("trajectory_id")}


def test_recorded_fixture_imports_every_file_line_and_session(recorded):
    fixture, store, outputs = recorded
    assert len(fixture.files) == 36 and "imported 36 files (0 skipped)" in outputs[0]
    manifest = store.verify("fx@1.0.0")
    assert manifest.kind == "glove_recordings" and manifest.provenance.source == "synthetic"
    card = (Path(store.root) / "fx" / "v1.0.0" / "meta" / "README.md").read_text()
    assert "SYNTHETIC" in card
    layout = GloveLayout.from_schema(store.load("fx@1.0.0").schema)
    assert layout.sensors == SENSORS and len(SENSORS) == 23
    assert layout.groups == SENSOR_GROUPS and layout.imu == ("hand", "forearm")
    assert layout.label_kind == "object"
    kept = _per_trajectory(store.load("fx@1.0.1"))
    assert sum(len(rows) for rows in kept.values()) == sum(fixture.lines.values())
    for path in fixture.files:
        rows = kept[path.relative_to(fixture.folder).with_suffix("").as_posix()]
        written = np.loadtxt(path, delimiter=",")  # counter, time, 23 sensors, 8 IMU
        assert len(rows) == fixture.lines[path] == len(written)  # no line eaten
        assert set(rows["session"]) == {fixture.sessions[path]}
        assert set(rows["object"]) == {fixture.labels[path]} and set(rows["grasp_type"]) == {""}
        np.testing.assert_allclose(rows["time_s"], written[:, 1] - written[0, 1], atol=1e-9)
        np.testing.assert_array_equal(np.stack(rows["imu"]), written[:, 25:].astype(np.float32))
        np.testing.assert_allclose(np.stack(rows["sensors"]), written[:, 2:25] / 1000, atol=1e-7)
    assert sorted({s for s in fixture.sessions.values()}) == ["20240312", "20240319"]


def test_import_prints_and_records_the_channel_screening(recorded):
    _, store, outputs = recorded
    lines = [x for x in outputs[0].splitlines() if x.startswith("screening: ")]
    flags = {x.split(": ")[1]: x.split(": ")[2] for x in lines}
    assert flags == {SWITCH: "two_level", PINNED: "session_confounded", STUCK: "stuck"}
    card = (Path(store.root) / "fx" / "v1.0.0" / "meta" / "README.md").read_text()
    assert all(x.removeprefix("screening: ") in card for x in lines)


def test_show_prints_the_gloves_own_channels(recorded, capsys):
    _, store, _ = recorded
    assert cli.main(["--root", store.root, "datasets", "show", "fx@1.0.0"]) == 0
    out = capsys.readouterr().out
    assert f"labels: object  sensors (23): {', '.join(SENSORS)}" in out
    assert "IMUs (2, quaternion w x y z each): hand, forearm" in out
    assert "fixed_size_list<item: float>[23]" in out and "little_mp" in out


def test_recorded_fixture_resampled_with_gaps_reported(recorded):
    fixture, store, outputs = recorded
    resampled = _per_trajectory(store.load("fx@1.0.0"))
    card = (Path(store.root) / "fx" / "v1.0.0" / "meta" / "README.md").read_text()
    with_gaps = [p for p in fixture.files if fixture.gaps[p]]
    assert 0 < len(with_gaps) < len(fixture.files)
    for path in fixture.files:
        rel = path.relative_to(fixture.folder)
        rows = resampled[rel.with_suffix("").as_posix()]
        span = np.loadtxt(path, delimiter=",", usecols=1)
        assert len(rows) == int(np.floor((span[-1] - span[0]) * 100 + 1e-9)) + 1
        np.testing.assert_allclose(np.diff(rows["time_s"]), 0.01, atol=1e-12)
        listed = f"{rel.as_posix()}: {fixture.lines[path]} lines, 1 gaps"
        assert (listed in card) == bool(fixture.gaps[path])
        if fixture.gaps[path]:
            assert f"{fixture.gaps[path]} lost packets" in card.split(listed)[1].splitlines()[0]
    assert len(with_gaps) <= 10  # listed one line per file (a summary line above 10)
    assert outputs[0].count("gaps: ") == len(with_gaps)


def test_recorded_fixture_channels(recorded):
    fixture, store, _ = recorded
    table = store.load("fx@1.0.1").to_pandas()
    sensors = np.stack(table["sensors"])
    first = (table["session"] == "20240312").to_numpy()
    pinned = sensors[:, SENSORS.index(PINNED)]
    assert (pinned[first] == 1.0).all() and pinned[~first].std() > 0.05  # session-confounded
    stuck = sensors[:, SENSORS.index(STUCK)]
    assert stuck.max() - stuck.min() <= 0.002
    assert set(np.unique(sensors[:, SENSORS.index(SWITCH)])) == {0.0, 1.0}
    delimiters = {p.read_text().split("\n")[0].count(", ") > 0 for p in fixture.files}
    assert delimiters == {True, False}  # "," and ", " files


def test_recorded_fixture_is_deterministic(tmp_path):
    a = write_recorded_like(tmp_path / "a", np.random.default_rng(3), FixtureConfig(2))
    b = write_recorded_like(tmp_path / "b", np.random.default_rng(3), FixtureConfig(2))
    assert [p.read_bytes() for p in a.files] == [p.read_bytes() for p in b.files]
    assert [p.relative_to(a.folder) for p in a.files] == [p.relative_to(b.folder) for p in b.files]


OPTION = "(an option that affects all files)"
THIS_FILE = "(a problem of this file)"


@pytest.mark.parametrize(
    "change, expected, scope",
    [
        ({"--file-glob": "**/*.dat"}, "no files matching --file-glob '**/*.dat'", OPTION),
        ({"--label-kind": "grasp_type"}, "--label-kind object", OPTION),
        ({"--no-header": None, "--columns": None}, "seems to have no header", OPTION),
        ({"--columns": "counter,time"}, "--columns names 2", OPTION),
        ({"--session-from": "date"}, "--session-from: must be folder:K", "(an option for all"),
        ({"--raw-range": None}, "--raw-range LO HI", OPTION),
        ({"--max-gap-s": "0.01"}, "longer than --max-gap-s 0.01", THIS_FILE),
    ],
)
def test_import_glove_obstacles_give_one_line_naming_the_flag(
    recorded, tmp_path, capsys, change, expected, scope
):
    fixture, _, _ = recorded
    argv, k = list(fixture.import_argv("bad")), 0
    while k < len(argv):
        if argv[k] in change:
            takes_value = argv[k] not in ("--no-header", "--raw-range")
            width = 3 if argv[k] == "--raw-range" else 1 + takes_value
            del argv[k : k + width]
            continue
        k += 1
    for option, value in change.items():
        if value is not None:
            argv += [option, value]
    assert cli.main(["--root", str(tmp_path / "store"), *argv]) == cli.EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert err.startswith("taskgrasp: error:") and len(err.splitlines()) == 1, err
    assert expected in err, err
    assert scope in err, err
