"""`taskgrasp datasets ...` on damaged, full, read-only or foreign stores: one line each."""

from __future__ import annotations

import errno
import json
import os
import shutil
from pathlib import Path

import pytest

from scripts.reliability_probe_store import ReadOnlyStore
from taskgrasp import cli
from taskgrasp.data import recipes
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.store import DatasetStore

NAME = "glove_trajectories"


@pytest.fixture
def store(tmp_path, glove_table):
    store = DatasetStore(tmp_path / "store")
    for version, rows in (("1.0.0", 300), ("1.1.0", 100)):
        store.write(NAME, version, glove_table.slice(0, rows), kind=NAME, card="# card",
                    provenance=Provenance("test", "synthetic"))  # fmt: skip
    return store


def run(root, *argv):
    return cli.main(["--root", str(root), *argv])


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.startswith("taskgrasp: error")]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def assert_intact(store):
    for version in ("1.0.0", "1.1.0"):
        store.verify(f"{NAME}@{version}")


def edit_info(store, version, change):
    path = Path(store.root) / NAME / f"v{version}" / "meta" / "info.json"
    body = json.loads(path.read_text())
    change(body)
    path.write_text(json.dumps(body))


@pytest.mark.parametrize(
    "change",
    [lambda b: b["provenance"].update(source="recorded"), lambda b: b.update(num_rows=299)],
    ids=["source", "num_rows"],
)
def test_relabelled_provenance_or_count_fails_verify_naming_info_json(store, capsys, change):
    edit_info(store, "1.0.0", change)
    assert run(store.root, "datasets", "verify", f"{NAME}@1.0.0") == cli.EXIT_FAILED
    err = capsys.readouterr().err
    assert "verify FAILED" in err and "v1.0.0/meta/info.json" in err and "Traceback" not in err
    assert run(store.root, "datasets", "show", f"{NAME}@1.0.0") == cli.EXIT_USAGE
    assert "v1.0.0/meta/info.json" in one_line_error(capsys)
    assert run(store.root, "datasets", "verify", f"{NAME}@1.1.0") == 0


def test_build_refuses_a_provenance_override(tmp_path, capsys):
    argv = ("datasets", "build", "glove_trajectories", "source=recorded", "--version", "6.0.5")
    assert run(tmp_path, *argv) == cli.EXIT_USAGE
    line = one_line_error(capsys)
    assert "'source' cannot be overridden" in line and "params.* or seed" in line
    assert not tmp_path.exists() or list(tmp_path.iterdir()) == []


def test_build_names_an_unknown_param(tmp_path, capsys):
    assert run(tmp_path, "datasets", "build", "glove_trajectories", "params.bogus=1") == 2
    line = one_line_error(capsys)
    assert "unknown params ['bogus']" in line and "n_trials" in line and "TypeError" not in line


def test_list_survives_damage_with_broken_rows_and_warnings(store, capsys, glove_table):
    root = Path(store.root)
    for version in ("1.2.0", "1.3.0", "1.4.0"):
        shutil.copytree(root / NAME / "v1.1.0", root / NAME / f"v{version}")
    (root / NAME / "v1.2.0/meta/info.json").write_text("{oops")
    (root / NAME / "v1.3.0/meta/info.json").write_text("[]")
    (root / NAME / "v1.4.0/meta/info.json").unlink()
    (root / "lost+found").mkdir()
    (root / NAME / ".staging-v2.0.0-0123456789ab").mkdir()
    assert run(root, "datasets", "list") == 0
    captured = capsys.readouterr()
    out, err = captured.out, captured.err
    assert f"{NAME}@1.0.0" in out and f"{NAME}@1.1.0" in out
    assert f"{NAME}@1.2.0  BROKEN:" in out and "is not valid JSON" in out
    assert f"{NAME}@1.3.0  BROKEN:" in out and "JSON array, not an object" in out
    assert "lost+found: foreign: not a dataset name; skipped" in err
    assert "v1.4.0: incomplete: no meta/info.json" in err
    assert ".staging-v2.0.0-0123456789ab: leftover" in err and "datasets clean --yes" in err
    assert "Traceback" not in err
    assert_intact(store)


def test_clean_is_a_dry_run_without_yes(store, capsys):
    leftover = Path(store.root) / NAME / ".staging-v2.0.0-0123456789ab"
    (leftover / "data").mkdir(parents=True)
    assert run(store.root, "datasets", "clean") == 0
    out = capsys.readouterr().out
    assert f"would remove: {leftover}" in out and "--yes" in out and leftover.exists()
    assert run(store.root, "datasets", "clean", "--yes") == 0
    assert f"removed: {leftover}" in capsys.readouterr().out and not leftover.exists()
    assert run(store.root, "datasets", "clean") == 0
    assert "no leftovers" in capsys.readouterr().out
    assert_intact(store)


def test_root_that_is_a_file_is_one_line(tmp_path, capsys):
    root = tmp_path / "file"
    root.write_text("x")
    for argv in (("datasets", "list"), ("datasets", "build", "object_set")):
        assert run(root, *argv) == cli.EXIT_USAGE
        line = one_line_error(capsys)
        assert f"{root} is a file, not a folder" in line and "--root" in line


def test_read_only_store_fails_before_generating(store, capsys, monkeypatch):
    def never(*args):
        raise AssertionError("generated rows for a store it cannot write")

    monkeypatch.setattr(recipes, "generate_table", never)
    monkeypatch.setattr(cli, "DatasetStore", ReadOnlyStore)
    assert run(store.root, "datasets", "build", "object_set") == cli.EXIT_USAGE
    line = one_line_error(capsys)
    assert "cannot write to" in line and "object_set: Read-only file system" in line
    assert "writable folder" in line
    assert_intact(store)


def test_disk_full_during_a_build_is_one_line_and_the_store_stays_usable(
    store, capsys, monkeypatch
):
    real = os.fsync

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    assert run(store.root, "datasets", "build", "object_set") == cli.EXIT_USAGE
    line = one_line_error(capsys)
    assert "No space left on device" in line and "the disk is full" in line
    monkeypatch.setattr(os, "fsync", real)
    assert not any(p.name.startswith(".") for p in (Path(store.root) / "object_set").iterdir())
    assert_intact(store)
    assert run(store.root, "datasets", "build", "object_set") == 0  # usable once space is back


def test_bad_name_with_a_newline_is_refused(store, capsys, tmp_path):
    csv = tmp_path / "ft.csv"
    csv.write_text("time,fx,fy,fz,tx,ty,tz\n0,0,0,0,0,0,0\n0.01,0,0,0,0,0,0\n")
    assert run(store.root, "datasets", "import-ft", str(csv), "--name", "abc\n") == 2
    assert "dataset name 'abc\\n' is not valid" in one_line_error(capsys)
    assert not (Path(store.root) / "abc\n").exists()
