"""The dataset store: immutability, atomic publication, verification, digests, schemas."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.fs as pafs
import pytest

from taskgrasp.data.errors import (
    DatasetExistsError,
    DatasetFormatError,
    DatasetIntegrityError,
    DatasetNotFoundError,
    DatasetSchemaError,
    UnverifiedManifestWarning,
)
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.refs import DatasetRef, Version
from taskgrasp.data.schemas import GLOVE_TRAJECTORIES
from taskgrasp.data.store import DatasetStore

PROV = Provenance(generator="test", source="synthetic", config={"a": 1}, seed=3)
NAME = "glove_trajectories"


def write(store, table, version="1.0.0", **kw):
    return store.write(NAME, version, table, kind=NAME, provenance=PROV, **kw)


def test_round_trip_and_layout(tmp_path, glove_table):
    store = DatasetStore(tmp_path)
    manifest = write(store, glove_table, card="# card\n", rows_per_file=120)
    root = tmp_path / NAME / "v1.0.0"
    files = sorted(p.relative_to(root).as_posix() for p in root.rglob("*") if p.is_file())
    assert files == [
        "data/chunk-000/file-000.parquet",
        "data/chunk-000/file-001.parquet",
        "data/chunk-000/file-002.parquet",
        "meta/README.md",
        "meta/info.json",
    ]
    assert [f.rows for f in manifest.data_files] == [120, 120, 60]
    info = json.loads((root / "meta/info.json").read_text())
    assert info["num_rows"] == 300
    assert info["provenance"]["source"] == "synthetic"
    assert info["provenance"]["created_at"]
    assert {"name": "sensors", "type": "fixed_size_list<item: float>[14]", "nullable": False} in (
        info["schema"]["fields"]
    )
    loaded = store.load(f"{NAME}@1.0.0")
    assert loaded.equals(glove_table)
    assert loaded.schema.field("sensors").type.list_size == 14
    assert store.names() == [NAME] and store.versions(NAME) == [Version(1, 0, 0)]


def test_digest_stable_across_rebuilds_and_sensitive_to_content(tmp_path, glove_table):
    a = write(DatasetStore(tmp_path / "a"), glove_table)
    b = write(DatasetStore(tmp_path / "b"), glove_table)
    assert a.digest == b.digest
    changed = glove_table.set_column(6, "time_s", pa.array(glove_table["time_s"].to_numpy() + 1e-9))
    c = write(DatasetStore(tmp_path / "c"), changed)
    assert c.digest != a.digest


def test_second_build_is_refused_and_leaves_version_intact(tmp_path, glove_table):
    store = DatasetStore(tmp_path)
    first = write(store, glove_table)
    before = {p: p.read_bytes() for p in (tmp_path / NAME).rglob("*") if p.is_file()}
    with pytest.raises(DatasetExistsError, match="immutable"):
        write(store, glove_table.slice(0, 10))
    after = {p: p.read_bytes() for p in (tmp_path / NAME).rglob("*") if p.is_file()}
    assert before == after
    assert store.verify(f"{NAME}@1.0.0").digest == first.digest


@pytest.mark.parametrize("offset", [0.3, 0.7])
def test_flipped_byte_fails_verify_and_load_naming_the_file(tmp_path, glove_table, offset):
    store = DatasetStore(tmp_path)
    write(store, glove_table, rows_per_file=100)
    victim = tmp_path / NAME / "v1.0.0/data/chunk-000/file-001.parquet"
    raw = bytearray(victim.read_bytes())
    raw[int(len(raw) * offset)] ^= 0x01
    victim.write_bytes(bytes(raw))
    for action in (store.verify, store.load):
        with pytest.raises(DatasetIntegrityError) as err:
            action(f"{NAME}@1.0.0")
        assert err.value.path.endswith("file-001.parquet")
        assert "file-001.parquet" in str(err.value)


def test_truncated_and_stray_files_are_named(tmp_path, glove_table):
    store = DatasetStore(tmp_path)
    write(store, glove_table, card="card")
    root = tmp_path / NAME / "v1.0.0"
    (root / "data/chunk-000/extra.parquet").write_bytes(b"x")
    with pytest.raises(DatasetIntegrityError, match="extra.parquet"):
        store.verify(NAME)
    (root / "data/chunk-000/extra.parquet").unlink()
    (root / "meta/README.md").write_text("edited card")
    with pytest.raises(DatasetIntegrityError, match="README.md"):
        store.verify(NAME)


def test_wrong_vector_length_and_types_are_rejected(tmp_path, glove_table):
    store = DatasetStore(tmp_path)
    short = pa.FixedSizeListArray.from_arrays(pa.array(np.zeros(300 * 13, np.float32)), 13)
    bad = glove_table.set_column(7, "sensors", short)
    with pytest.raises(DatasetSchemaError, match=r"sensors.*\[13\].*expected.*\[14\]"):
        write(store, bad)
    variable = glove_table.set_column(
        7, "sensors", pa.array(glove_table["sensors"].to_pylist(), pa.list_(pa.float32()))
    )
    with pytest.raises(DatasetSchemaError, match="sensors"):
        write(store, variable)
    with pytest.raises(DatasetSchemaError, match=r"'trial' \(int16\) is missing"):
        write(store, glove_table.drop_columns(["trial"]))
    assert store.versions(NAME) == []
    assert not (tmp_path / NAME).exists()


def test_other_format_version_is_refused(tmp_path, glove_table):
    store = DatasetStore(tmp_path)
    write(store, glove_table)
    root = tmp_path / NAME / "v1.0.0"
    info = json.loads((root / "meta/info.json").read_text())
    info["format_version"] = 99
    (root / "meta/info.json").write_text(json.dumps(info))
    with pytest.raises(DatasetFormatError, match="format 99.*reads format 1"):
        store.load(NAME)


def test_failure_mid_write_leaves_no_partial_version(tmp_path, glove_table, monkeypatch):
    store = DatasetStore(tmp_path)
    import taskgrasp.data.store as store_module

    calls = {"n": 0}
    real = store_module.pq.write_table

    def failing(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 2:
            raise OSError("disk full (simulated)")
        return real(*args, **kwargs)

    monkeypatch.setattr(store_module.pq, "write_table", failing)
    with pytest.raises(OSError, match="simulated"):
        write(store, glove_table, rows_per_file=100)
    assert store.versions(NAME) == []
    assert list((tmp_path / NAME).iterdir()) == []
    monkeypatch.undo()
    write(store, glove_table, rows_per_file=100)
    assert store.load(NAME).equals(glove_table)


def test_killed_process_mid_write_leaves_no_partial_version(tmp_path):
    """A hard crash (no cleanup runs) leaves only an ignored staging folder."""
    script = textwrap.dedent(
        f"""
        import os, sys
        sys.path.insert(0, {str(Path(__file__).resolve().parents[2])!r})
        from tests._helpers import make_glove_table
        import taskgrasp.data.store as s
        from taskgrasp.data.manifest import Provenance
        real = s.pq.write_table
        n = [0]
        def crash(*a, **k):
            n[0] += 1
            if n[0] == 3:
                os._exit(9)
            return real(*a, **k)
        s.pq.write_table = crash
        s.DatasetStore({str(tmp_path)!r}).write(
            "{NAME}", "1.0.0", make_glove_table(), kind="{NAME}",
            provenance=Provenance("test", "synthetic"), rows_per_file=50)
        """
    )
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert proc.returncode == 9, proc.stderr
    leftovers = [p.name for p in (tmp_path / NAME).iterdir()]
    assert len(leftovers) == 1 and leftovers[0].startswith(".staging-v1.0.0-")
    store = DatasetStore(tmp_path)
    assert store.versions(NAME) == [] and store.names() == []
    with pytest.raises(DatasetNotFoundError, match="taskgrasp datasets build"):
        store.load(NAME)


def test_latest_version_and_refs(tmp_path, glove_table):
    store = DatasetStore(tmp_path)
    write(store, glove_table, "1.0.0")
    write(store, glove_table.slice(0, 50), "1.10.0")
    write(store, glove_table.slice(0, 100), "1.2.0")
    assert store.resolve(NAME) == DatasetRef(NAME, Version(1, 10, 0))
    assert store.load(NAME).num_rows == 50
    with pytest.raises(DatasetNotFoundError, match="1.0.0, 1.2.0, 1.10.0"):
        store.load(f"{NAME}@2.0.0")
    for bad in ("Glove", "glove@1.0", "glove@"):
        with pytest.raises(ValueError):
            DatasetRef.parse(bad)


def test_pyarrow_filesystem_uri_and_wrapped_filesystem(tmp_path, glove_table):
    uri_store = DatasetStore(tmp_path.as_uri())
    write(uri_store, glove_table)
    assert DatasetStore(tmp_path).verify(NAME).num_rows == 300
    sub = pafs.SubTreeFileSystem(str(tmp_path), pafs.LocalFileSystem())
    sub_store = DatasetStore("store2", filesystem=sub)
    write(sub_store, glove_table)
    assert sub_store.load(NAME).equals(glove_table)
    assert (tmp_path / "store2" / NAME / "v1.0.0" / "meta" / "info.json").is_file()


def test_provenance_rejects_unknown_source():
    with pytest.raises(ValueError, match="synthetic, simulated, recorded, imported"):
        Provenance(generator="x", source="real")


def test_hand_edited_manifest_digest_is_detected(tmp_path, glove_table):
    store = DatasetStore(tmp_path)
    write(store, glove_table)
    info_path = tmp_path / NAME / "v1.0.0/meta/info.json"
    info = json.loads(info_path.read_text())
    info["data_files"][0]["rows"] = 299
    info_path.write_text(json.dumps(info))
    with pytest.raises(DatasetIntegrityError, match="info.json fails its manifest_sha256"):
        store.load(NAME)
    # a manifest without the checksum (written before it existed): the content digest still
    # catches an edited file list, and a warning says the rest is unchecked
    del info["manifest_sha256"]
    info["num_rows"] = 299
    info_path.write_text(json.dumps(info))
    with pytest.warns(UnverifiedManifestWarning, match="no manifest_sha256"):
        with pytest.raises(DatasetIntegrityError, match="content digest"):
            store.load(NAME)


def test_schema_registry_contract():
    assert GLOVE_TRAJECTORIES.field("sensors").type == pa.list_(pa.float32(), 14)


def test_in_place_writes_on_non_local_filesystems(tmp_path, glove_table, monkeypatch):
    """Without an atomic rename (object stores) a failed write leaves nothing, and a leftover
    folder without info.json is not a version and blocks a rewrite with a clear message."""
    import taskgrasp.data.store as store_module

    sub = pafs.SubTreeFileSystem(str(tmp_path), pafs.LocalFileSystem())
    store = DatasetStore("remote", filesystem=sub)
    real = store_module.pq.write_table
    calls = {"n": 0}

    def failing(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 2:
            raise OSError("connection reset (simulated)")
        return real(*args, **kwargs)

    monkeypatch.setattr(store_module.pq, "write_table", failing)
    with pytest.raises(OSError, match="simulated"):
        write(store, glove_table, rows_per_file=100)
    assert not (tmp_path / "remote" / NAME / "v1.0.0").exists()
    monkeypatch.undo()
    leftover = tmp_path / "remote" / NAME / "v1.0.0" / "data"
    leftover.mkdir(parents=True)  # as after a crash that no cleanup followed
    assert store.versions(NAME) == []
    with pytest.raises(DatasetExistsError, match="unfinished write"):
        write(store, glove_table)
    leftover.rmdir()
    leftover.parent.rmdir()
    write(store, glove_table)
    assert store.verify(NAME).num_rows == 300
