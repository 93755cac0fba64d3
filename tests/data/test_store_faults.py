"""Store faults (issue 17): each is one error line naming the path and the fix, a refused
action or a reported/cleaned leftover, and the versions already published still verify."""

from __future__ import annotations

import errno
import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import taskgrasp.data.store as store_module
from scripts.reliability_probe_store import ReadOnlyFilesystem
from taskgrasp.data import recipes
from taskgrasp.data.errors import (
    DatasetExistsError,
    DatasetFormatError,
    DatasetIntegrityError,
    DatasetStoreError,
)
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.recipes import DatasetRecipe
from taskgrasp.data.refs import DatasetRef, Version, check_name
from taskgrasp.data.store import DatasetStore, staging_owner

NAME = "glove_trajectories"
PROV = Provenance(generator="test", source="synthetic", config={"a": 1}, seed=3)


def write(store, table, version="1.0.0", **kw):
    return store.write(NAME, version, table, kind=NAME, provenance=PROV, card="# card", **kw)


@pytest.fixture
def store(tmp_path, glove_table):
    store = DatasetStore(tmp_path / "store")
    write(store, glove_table, "1.0.0")
    write(store, glove_table.slice(0, 100), "1.1.0")
    return store


def info_path(store, version="1.0.0") -> Path:
    return Path(store.root) / NAME / f"v{version}" / "meta" / "info.json"


def edit_info(store, change, version="1.0.0"):
    path = info_path(store, version)
    body = json.loads(path.read_text())
    change(body)
    path.write_text(json.dumps(body))


def assert_intact(store, glove_table, versions=("1.1.0",)):
    """No data lost: the untouched versions still verify and load their rows."""
    for version in versions:
        store.verify(f"{NAME}@{version}")
    if "1.0.0" in versions:
        assert store.load(f"{NAME}@1.0.0").equals(glove_table)


# -- integrity: provenance and counts under a checksum -------------------------------------


@pytest.mark.parametrize(
    "change",
    [
        lambda b: b["provenance"].update(source="recorded"),
        lambda b: b["provenance"].update(seed=4),
        lambda b: b["meta_files"][0].update(sha256="0" * 64),
    ],
    ids=["source-relabelled", "seed", "meta-sha"],
)
def test_edited_provenance_or_meta_sha_fails_verify_and_load_naming_info_json(
    store, glove_table, change
):
    edit_info(store, change)
    for action in (store.verify, store.load, store.manifest):
        with pytest.raises(DatasetIntegrityError, match="manifest_sha256") as err:
            action(f"{NAME}@1.0.0")
        assert err.value.path.endswith("v1.0.0/meta/info.json")
        assert "\n" not in str(err.value) and "restore it from a copy" in str(err.value)
    assert_intact(store, glove_table)


def test_edited_num_rows_is_caught_even_without_the_checksum(store, glove_table):
    edit_info(store, lambda b: b.update(num_rows=301))
    with pytest.raises(DatasetIntegrityError, match="manifest_sha256"):
        store.verify(f"{NAME}@1.0.0")

    def old_style(body):  # as written before manifest_sha256 existed
        del body["manifest_sha256"]

    edit_info(store, old_style)
    with pytest.warns(UserWarning, match="no manifest_sha256"):
        with pytest.raises(
            DatasetIntegrityError, match="num_rows is 301 but its data files hold 300"
        ):
            store.load(f"{NAME}@1.0.0")
    assert_intact(store, glove_table)


def test_same_rows_built_twice_keep_one_content_digest_but_not_one_manifest_checksum(
    tmp_path, glove_table
):
    a = write(DatasetStore(tmp_path / "a"), glove_table)
    b = DatasetStore(tmp_path / "b").write(
        NAME, "1.0.0", glove_table, kind=NAME, card="# card",
        provenance=Provenance(generator="test", source="synthetic", seed=9),
    )  # fmt: skip
    assert a.digest == b.digest  # provenance stays out of the content digest
    sums = [
        json.loads(p.read_text())["manifest_sha256"] for p in tmp_path.glob("*/*/*/meta/info.json")
    ]
    assert len(set(sums)) == 2


def test_info_json_that_is_not_an_object_is_one_line(store, glove_table):
    info_path(store).write_text("[]")
    with pytest.raises(DatasetFormatError, match=r"info.json holds a JSON array, not an object"):
        store.verify(f"{NAME}@1.0.0")
    assert_intact(store, glove_table)


# -- names ------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["abc\n", "abc ", "\nabc"])
def test_names_must_match_in_full(name, tmp_path, glove_table):
    with pytest.raises(ValueError, match="is not valid"):
        check_name(name)
    with pytest.raises(ValueError, match="is not valid"):
        DatasetStore(tmp_path).write(name, "1.0.0", glove_table, kind=NAME, provenance=PROV)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("text", ["1.0.0\n", "1.0.0 ", "v1.0.0x"])
def test_versions_must_match_in_full(text):
    with pytest.raises(ValueError, match="MAJOR.MINOR.PATCH"):
        Version.parse(text)


# -- I/O errors --------------------------------------------------------------------------


def test_root_that_is_a_file_is_one_line(tmp_path, glove_table):
    root = tmp_path / "a-file"
    root.write_text("x")
    store = DatasetStore(root)
    with pytest.raises(DatasetStoreError, match=r"a-file is a file, not a folder.*--root"):
        store.survey()
    with pytest.raises(DatasetStoreError, match=r"a-file is a file, not a folder.*--root"):
        write(store, glove_table)
    assert root.read_text() == "x"


def _toy_recipe(**changes):
    fields = dict(name=NAME, version="2.0.0", kind=NAME, builder="toy", source="synthetic", seed=1)
    return DatasetRecipe(**{**fields, **changes})


def test_read_only_store_fails_before_generating(store, glove_table, monkeypatch):
    generated = []

    def toy(params, rng):
        generated.append(1)
        return glove_table

    real = store.fs
    monkeypatch.setattr(store, "fs", ReadOnlyFilesystem(real))  # as a read-only mount
    with pytest.raises(
        DatasetStoreError, match=r"cannot write to .*glove_trajectories: Read-only"
    ) as err:
        recipes.build_dataset(store, _toy_recipe(), {"toy": toy})
    assert "point --root / TASKGRASP_DATASETS to a writable folder" in str(err.value)
    assert generated == []  # refused before the rows were made
    monkeypatch.undo()
    assert_intact(store, glove_table, ("1.0.0", "1.1.0"))


def test_disk_full_mid_write_is_one_line_and_leaves_nothing(store, glove_table, monkeypatch):
    real, calls = os.fsync, []

    def full(fd):
        calls.append(fd)
        if len(calls) == 2:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(fd)

    monkeypatch.setattr(store_module.os, "fsync", full)
    with pytest.raises(
        DatasetStoreError, match=r"No space left on device \(the disk is full"
    ) as err:
        write(store, glove_table, "2.0.0", rows_per_file=100)
    assert ".staging-v2.0.0" in str(err.value) and "\n" not in str(err.value)
    monkeypatch.undo()
    assert store.versions(NAME) == [Version(1, 0, 0), Version(1, 1, 0)]
    assert [p.name for p in (Path(store.root) / NAME).iterdir() if p.name.startswith(".")] == []
    assert_intact(store, glove_table, ("1.0.0", "1.1.0"))


def test_publish_race_lost_at_the_rename_is_already_exists(store, glove_table, monkeypatch):
    real, other = os.rename, DatasetStore(store.root)

    def race(src, dst):
        monkeypatch.setattr(store_module.os, "rename", real)
        write(other, glove_table.slice(0, 10), "3.0.0")  # the winner publishes first
        return real(src, dst)

    monkeypatch.setattr(store_module.os, "rename", race)  # after the check before renaming
    with pytest.raises(DatasetExistsError, match=r"already exists at .*v3.0.0: another writer"):
        write(store, glove_table, "3.0.0")
    assert store.load(f"{NAME}@3.0.0").num_rows == 10  # the winner's version is whole
    assert [p.name for p in (Path(store.root) / NAME).iterdir() if p.name.startswith(".")] == []
    assert_intact(store, glove_table, ("1.0.0", "1.1.0", "3.0.0"))


def test_files_and_folders_are_fsynced_before_the_publishing_rename(
    tmp_path, glove_table, monkeypatch
):
    events, real_fsync, real_rename = [], os.fsync, os.rename

    def fsync(fd):
        events.append(("fsync", os.readlink(f"/proc/self/fd/{fd}")))
        return real_fsync(fd)

    def rename(src, dst):
        events.append(("rename", dst))
        return real_rename(src, dst)

    monkeypatch.setattr(store_module.os, "fsync", fsync)
    monkeypatch.setattr(store_module.os, "rename", rename)
    write(DatasetStore(tmp_path), glove_table, rows_per_file=100)
    at = events.index(("rename", f"{tmp_path}/{NAME}/v1.0.0"))
    before = [Path(p) for kind, p in events[:at]]
    files = {p.name for p in before if p.suffix in (".parquet", ".json", ".md")}
    assert files == {
        "file-000.parquet",
        "file-001.parquet",
        "file-002.parquet",
        "info.json",
        "README.md",
    }
    assert {p.name for p in before if p.name in ("data", "meta", "chunk-000")} == {
        "data",
        "meta",
        "chunk-000",
    }
    assert events[at + 1] == ("fsync", f"{tmp_path}/{NAME}")  # the parent holds the new name


def test_s3_store_has_timeouts_and_an_unreachable_endpoint_is_one_line():
    store = DatasetStore("s3://bucket/prefix?endpoint_override=http://127.0.0.1:9&scheme=http")
    options = store.fs.__reduce__()[1][0]
    assert (options["connect_timeout"], options["request_timeout"]) == (3.0, 10.0)
    with pytest.raises(
        DatasetStoreError, match=r"cannot reach the store s3://bucket/prefix"
    ) as err:
        store.survey()
    assert "check the endpoint, the network and the credentials" in str(err.value)


def test_gs_store_has_a_retry_limit():
    store = DatasetStore("gs://bucket/prefix")
    assert store.fs.__reduce__()[1][0]["retry_time_limit"].total_seconds() == 3.0


def test_unbounded_uri_schemes_are_refused():
    with pytest.raises(DatasetStoreError, match="cannot bound the time"):
        DatasetStore("hdfs://namenode:8020/datasets")


# -- a listing that survives damage, leftovers, clean ------------------------------------


def test_survey_reports_every_kind_of_damage(store, glove_table, tmp_path):
    root = Path(store.root)
    write(store, glove_table.slice(0, 10), "1.2.0")
    write(store, glove_table.slice(0, 20), "1.3.0")
    write(store, glove_table.slice(0, 30), "1.4.0")
    info_path(store, "1.2.0").write_text("{not json")
    info_path(store, "1.3.0").write_text("[]")
    edit_info(store, lambda b: b["provenance"].update(source="recorded"), "1.4.0")
    shutil.copytree(root / NAME / "v1.1.0", root / NAME / "v1.5.0")  # copied under another name
    (root / "lost+found").mkdir()
    shutil.copytree(root / NAME / "v1.1.0", root / NAME / "v1.6.0")
    (root / NAME / "v1.6.0/meta/info.json").unlink()
    (root / NAME / ".staging-v1.7.0-0123456789ab").mkdir()  # written before owners were recorded
    entries = {e.label: e for e in store.survey()}
    states = {label: e.state for label, e in entries.items()}
    assert states == {
        f"{NAME}@1.0.0": "ok", f"{NAME}@1.1.0": "ok",
        f"{NAME}@1.2.0": "broken", f"{NAME}@1.3.0": "broken", f"{NAME}@1.4.0": "broken",
        f"{NAME}@1.5.0": "broken", f"{NAME}@1.6.0": "incomplete",
        f"{NAME}/.staging-v1.7.0-0123456789ab": "leftover", "lost+found": "foreign",
    }  # fmt: skip
    assert "is not valid JSON" in entries[f"{NAME}@1.2.0"].detail
    assert "JSON array, not an object" in entries[f"{NAME}@1.3.0"].detail
    assert "manifest_sha256" in entries[f"{NAME}@1.4.0"].detail
    assert "describes glove_trajectories@1.1.0" in entries[f"{NAME}@1.5.0"].detail
    assert store.names() == [NAME]  # lost+found no longer breaks the names
    assert_intact(store, glove_table, ("1.0.0", "1.1.0"))


def _staging(store, tag):
    folder = Path(store.root) / NAME / f".staging-v9.0.0-{tag}-0123456789ab"
    (folder / "data").mkdir(parents=True)
    (folder / "data" / "file-000.parquet").write_bytes(b"partial")
    return folder


def test_clean_removes_only_leftovers_no_live_writer_owns(store, glove_table):
    host = os.uname().nodename
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()  # fmt: skip
    gone = _staging(store, f"{host}-{dead}")
    live = _staging(store, f"{host}-{os.getpid()}")
    other = _staging(store, "other-host-1")
    assert staging_owner(gone.name) == (host, int(dead), False)
    assert staging_owner(live.name)[2] and staging_owner(other.name)[2]
    planned = {Path(e.path).name: action for e, action in store.clean()}
    assert planned[gone.name] == "would remove" and gone.exists()  # dry run by default
    done = {Path(e.path).name: action for e, action in store.clean(dry_run=False)}
    assert done == {
        gone.name: "removed",
        live.name: "kept (its writer may still run)",
        other.name: "kept (its writer may still run)",
    }
    assert not gone.exists() and live.exists() and other.exists()
    assert_intact(store, glove_table, ("1.0.0", "1.1.0"))


def test_sigterm_during_a_write_removes_the_staging_folder(tmp_path):
    script = textwrap.dedent(
        f"""
        import sys, time
        sys.path.insert(0, {str(Path(__file__).resolve().parents[2])!r})
        from tests._helpers import make_glove_table
        import taskgrasp.data.store as s
        from taskgrasp.data.manifest import Provenance
        real = s.DatasetStore._write_bytes
        def slow(self, *a, **k):
            entry = real(self, *a, **k)
            print("wrote", flush=True)
            for _ in range(600):  # short sleeps: a signal another thread takes is handled
                time.sleep(0.1)
            return entry
        s.DatasetStore._write_bytes = slow
        s.DatasetStore({str(tmp_path)!r}).write(
            "{NAME}", "1.0.0", make_glove_table(), kind="{NAME}",
            provenance=Provenance("test", "synthetic"), rows_per_file=50)
        """
    )
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline() == "wrote\n"
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=60) == -signal.SIGTERM  # the signal still ends the process
    assert list((tmp_path / NAME).iterdir()) == []  # the cleanup ran: no staging folder left


def test_sigterm_handler_is_restored_after_a_write(tmp_path, glove_table):
    before = signal.getsignal(signal.SIGTERM)
    write(DatasetStore(tmp_path), glove_table)
    assert signal.getsignal(signal.SIGTERM) is before


def test_toy_builder_roundtrip_through_a_recipe(tmp_path, glove_table):
    """The recipe path writes through the same checks (a sanity check of the helper)."""
    store = DatasetStore(tmp_path)
    manifest = recipes.build_dataset(store, _toy_recipe(), {"toy": lambda p, r: glove_table})
    assert store.verify(DatasetRef(NAME, Version(2, 0, 0))).digest == manifest.digest
