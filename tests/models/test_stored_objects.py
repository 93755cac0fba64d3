"""Stored objects: import -> store -> load round trip, digests, immutable versions, library
names refused, resolve_object's three kinds of spec, bad mass and paths."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
import trimesh

from taskgrasp.data.errors import DatasetIntegrityError
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.schemas import OBJECT_SET
from taskgrasp.data.store import DatasetStore
from taskgrasp.models.objects import (
    InertiaMismatchWarning,
    MassValueError,
    MeshFormatError,
    ObjectNameError,
    UnknownObjectError,
    get_object,
    import_object,
    import_urdf,
    load_stored_object,
    resolve_object,
    store_object,
    stored,
    stored_objects,
)
from taskgrasp.models.objects.stored import KIND, object_table


def l_block() -> trimesh.Trimesh:
    """An L of two 60 x 20 x 20 mm bars (hull excess 60 %: decomposed on import)."""
    a = trimesh.creation.box((0.06, 0.02, 0.02))
    b = trimesh.creation.box(
        (0.02, 0.06, 0.02), transform=trimesh.transformations.translation_matrix((-0.02, 0.02, 0))
    )
    return trimesh.boolean.union([a, b], engine="manifold")


@pytest.fixture(scope="module")
def l_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("l") / "l_part.obj"
    l_block().export(path)
    return path


@pytest.fixture(scope="module")
def l_obj(l_file):
    return import_object(l_file, mass=0.05, licence="CC0-1.0")


def test_round_trip_rebuilds_the_same_model(tmp_path, l_file, l_obj):
    store = DatasetStore(tmp_path)
    manifest = store_object(store, l_obj)
    assert manifest.ref == "object_l_part@1.0.0" and manifest.kind == KIND
    assert manifest.provenance.source == "imported" and manifest.provenance.licence == "CC0-1.0"
    back = load_stored_object(store, "l_part")
    assert back.dataset_ref == "object_l_part@1.0.0"
    assert back.mesh_digest == "sha256:" + hashlib.sha256(l_file.read_bytes()).hexdigest()
    np.testing.assert_allclose(back.mesh.vertices, l_obj.mesh.vertices, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(back.mesh.faces, l_obj.mesh.faces)
    assert len(back.parts) == len(l_obj.parts) >= 2
    for a, b in zip(back.parts, l_obj.parts, strict=True):
        np.testing.assert_allclose(a.vertices, b.vertices, rtol=0, atol=1e-12)
    np.testing.assert_allclose(back.T_design_object, l_obj.T_design_object, rtol=0, atol=1e-12)
    np.testing.assert_allclose(back.inertia, l_obj.inertia, rtol=0, atol=1e-12 * l_obj.mass)
    assert (back.mass, back.mass_source, back.licence) == (0.05, l_obj.mass_source, "CC0-1.0")
    assert back.import_info == l_obj.import_info
    # the stored file bytes are the file's
    row = store.load(manifest.ref).to_pylist()[0]
    assert row["file_bytes"] == l_file.read_bytes() and row["decomposition"] == "coacd"


def test_same_content_keeps_its_version_new_content_gets_the_next(tmp_path, l_file, l_obj):
    store = DatasetStore(tmp_path)
    first = store_object(store, l_obj)
    assert store_object(store, l_obj).ref == first.ref  # idempotent
    moved = tmp_path / "elsewhere" / "l_part.obj"
    moved.parent.mkdir()
    moved.write_bytes(l_file.read_bytes())
    assert store_object(store, l_obj, moved).ref == first.ref  # the location does not count
    heavier = import_object(l_file, mass=0.08, licence="CC0-1.0")
    assert store_object(store, heavier).ref == "object_l_part@1.0.1"
    assert load_stored_object(store, "l_part").mass == 0.08  # latest
    assert load_stored_object(store, "l_part@1.0.0").mass == 0.05  # still there
    assert stored_objects(store) == ["l_part"]


def test_a_wrong_digest_is_refused(tmp_path, l_file, l_obj):
    store = DatasetStore(tmp_path)
    table = object_table(l_obj, l_file, l_file.read_bytes() + b"# changed\n", [])
    row = table.to_pylist()[0]
    row["file_sha256"] = hashlib.sha256(l_file.read_bytes()).hexdigest()  # not the bytes'
    store.write("object_l_part", "1.0.0", pa.Table.from_pylist([row], schema=table.schema),
                kind=KIND, provenance=Provenance("test", "imported"))  # fmt: skip
    with pytest.raises(DatasetIntegrityError, match="do not match their sha256"):
        load_stored_object(store, "l_part")


def test_library_names_are_refused(tmp_path, l_file):
    store = DatasetStore(tmp_path)
    hammer = import_object(l_file, name="hammer")
    with pytest.raises(
        ObjectNameError, match=r"name 'hammer' is a library object; pass --name my_hammer"
    ):
        store_object(store, hammer)
    named = tmp_path / "hammer.obj"
    named.write_bytes(l_file.read_bytes())
    with pytest.raises(ObjectNameError, match="pass --name my_hammer"):
        resolve_object(store, str(named))
    assert stored_objects(store) == []
    assert resolve_object(store, str(named), name="my_hammer").dataset_ref == (
        "object_my_hammer@1.0.0"
    )


def test_object_set_is_not_an_object_and_set_is_reserved(tmp_path, l_obj):
    store = DatasetStore(tmp_path)
    store.write("object_set", "1.0.0", pa.Table.from_pylist([], schema=OBJECT_SET),
                kind="object_set", provenance=Provenance("test", "synthetic"))  # fmt: skip
    assert stored_objects(store) == []
    with pytest.raises(ObjectNameError, match="cannot be stored"):
        store_object(store, import_object(l_obj.path, name="set"))


def test_resolve_library_stored_and_path(tmp_path, l_file, l_obj, monkeypatch):
    store = DatasetStore(tmp_path)
    assert resolve_object(store, "mug") is get_object("mug")
    obj = resolve_object(store, str(l_file), mass=0.05, licence="CC0-1.0")
    assert obj.dataset_ref == "object_l_part@1.0.0" and stored_objects(store) == ["l_part"]
    assert obj.mass == 0.05
    # the same file and arguments again: found without importing (no decomposition run)
    monkeypatch.setattr(stored, "import_file", lambda *a, **k: pytest.fail("imported again"))
    assert resolve_object(store, str(l_file), mass=0.05, licence="CC0-1.0").mass == 0.05
    monkeypatch.undo()
    again = resolve_object(store, "l_part@1.0.0")
    np.testing.assert_array_equal(again.mesh.vertices, obj.mesh.vertices)
    with pytest.raises(UnknownObjectError, match=r"library: banana, .*stored: l_part\. Import"):
        resolve_object(store, "my_drill")
    with pytest.raises(MeshFormatError, match="no such file"):
        resolve_object(store, "scans/nothing.obj")
    with pytest.raises(UnknownObjectError, match=r"no stored object 'gone'.*--name gone"):
        load_stored_object(store, "gone")


def test_urdf_round_trip_stores_its_mesh_files(tmp_path, l_file):
    mesh = tmp_path / "meshes" / "l.obj"
    mesh.parent.mkdir()
    mesh.write_bytes(l_file.read_bytes())
    urdf = tmp_path / "l.urdf"
    urdf.write_text(
        '<robot name="l_robot"><link name="l"><inertial><mass value="0.2"/></inertial>'
        '<visual><geometry><mesh filename="meshes/l.obj" scale="2 2 2"/></geometry></visual>'
        "</link></robot>"
    )
    store = DatasetStore(tmp_path / "store")
    with pytest.warns(InertiaMismatchWarning, match="from the mesh's centre of mass"):
        obj = import_urdf(urdf, name="big_l")  # no <origin>: COM at the link origin
    manifest = store_object(store, obj)
    row = store.load(manifest.ref).to_pylist()[0]
    assert row["file_format"] == "urdf" and [f["name"] for f in row["extra_files"]] == [
        "meshes/l.obj"
    ]
    assert row["mesh_digest"] != "sha256:" + row["file_sha256"]  # covers the mesh file too
    back = load_stored_object(store, "big_l")
    assert back.mass == 0.2 and "URDF <inertial>" in back.mass_source
    np.testing.assert_allclose(back.dimensions, obj.dimensions, rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    "kwargs, expected",
    [
        ({"mass": "0.3"}, r"mass '0.3' \(str\); expected a finite number > 0 in kg"),
        ({"mass": 0}, r"mass 0 \(int\); expected a finite number > 0 in kg"),
        ({"mass": -1.0}, r"mass -1.0 \(float\); expected a finite number > 0"),
        ({"density": float("nan")}, r"density nan \(float\); expected a finite number > 0"),
        ({"mass": 1.0, "density": 2.0}, r"both given; expected one"),
    ],
)
def test_bad_mass_is_one_clear_line(l_file, kwargs, expected):
    with pytest.raises(MassValueError, match=expected) as info:
        import_object(l_file, **kwargs)
    assert len(str(info.value).splitlines()) == 1


def test_bad_paths_name_the_problem(tmp_path):
    with pytest.raises(MeshFormatError, match="is a directory, not a mesh file"):
        import_object(tmp_path)
    with pytest.raises(MeshFormatError, match="no such file"):
        import_object(tmp_path / "nothing.obj")
    (tmp_path / "notes.txt").write_text("v 0 0 0\n")
    with pytest.raises(MeshFormatError, match=r"format 'txt' is not supported"):
        import_object(tmp_path / "notes.txt")
