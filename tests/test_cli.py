"""The taskgrasp command: one clear line and a non-zero exit on user mistakes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from taskgrasp import cli
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.schemas import GLOVE_SENSORS
from taskgrasp.data.store import DatasetStore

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
