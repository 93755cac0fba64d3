"""The taskgrasp command: one clear line and a non-zero exit on user mistakes."""

from __future__ import annotations

import pytest

from taskgrasp import cli
from taskgrasp.data.manifest import Provenance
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
    victim = next((store.root and __import__("pathlib").Path(store.root)).rglob("file-000.parquet"))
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
