"""The grasps dataset 1.1 (object identity, file frame) and ``taskgrasp grasps export``."""

from __future__ import annotations

import dataclasses
import hashlib
import json

import numpy as np
import pyarrow as pa
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from taskgrasp.cli import main
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.schemas import GRASPS, GRASPS_1_0
from taskgrasp.data.store import DatasetStore
from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object
from taskgrasp.models.objects.auto_labels import auto_labels
from taskgrasp.planning import PlanningInputError, plan
from taskgrasp.planning.batch import import_mesh
from taskgrasp.planning.dataset import save_grasps
from taskgrasp.planning.export import export_grasps, export_records

#: The box's pose in its own file: rotated and moved, so T_file_object is far from identity.
EULER_DEG, OFFSET = (30.0, -20.0, 50.0), (0.3, -0.1, 0.05)


@pytest.fixture(scope="module")
def box_file(tmp_path_factory):
    """An OBJ of a 16 x 5 x 3.5 cm box, rotated and translated in the file's frame."""
    box = trimesh.creation.box(extents=(0.16, 0.05, 0.035))
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", EULER_DEG, degrees=True).as_matrix()
    T[:3, 3] = OFFSET
    box.apply_transform(T)
    path = tmp_path_factory.mktemp("mesh") / "box.obj"
    box.export(path)
    return path


@pytest.fixture(scope="module")
def box_plan(box_file):
    model, _ = import_mesh(box_file, mass=0.3)
    labels = auto_labels(model, np.random.default_rng(0), n=20)
    return model, plan("box", "barrett", None, "precision", obj=model, labels=labels,
                       max_labels=3)  # fmt: skip


@pytest.fixture(scope="module")
def exported(tmp_path_factory, box_plan):
    model, result = box_plan
    store = DatasetStore(tmp_path_factory.mktemp("store"))
    manifest = save_grasps(store, result, obj=model)
    out = tmp_path_factory.mktemp("export") / "grasps.json"
    code = main(["--root", str(store.root), "grasps", "export", manifest.ref, "--out", str(out)])
    assert code == 0
    return store, manifest, json.loads(out.read_text(encoding="utf-8"))


def _file_mesh(path):
    return trimesh.load(path, force="mesh")


def test_imported_object_is_far_from_its_file_frame(box_plan):
    model, result = box_plan
    T = model.T_design_object
    assert np.linalg.norm(T[:3, 3] - OFFSET) < 1e-9  # COM of the box = its centre in the file
    assert np.abs(T[:3, :3] - np.eye(3)).max() > 0.5  # and the principal axes are rotated
    assert result.grasps and all(g.force_closure for g in result.grasps)


def test_rows_record_the_file_its_digest_and_frame(box_file, exported, box_plan):
    model, result = box_plan
    store, manifest, _ = exported
    assert str(manifest.version) == "1.1.0"
    t = store.load(manifest.ref)
    digest = "sha256:" + hashlib.sha256(box_file.read_bytes()).hexdigest()
    assert set(t["mesh_digest"].to_pylist()) == {digest}
    assert set(t["mesh_path"].to_pylist()) == {str(box_file)}
    assert set(t["object_ref"].to_pylist()) == {f"file:{box_file}"}
    np.testing.assert_array_equal(
        np.reshape(t["T_file_object"][0].as_py(), (4, 4)), model.T_design_object
    )
    assert t["joint_names"][0].as_py() == list(HANDS["barrett"]().joint_names)
    assert t.num_rows == len(result.grasps)


def test_exported_file_frame_wrist_maps_contacts_onto_the_mesh_file(box_file, exported, box_plan):
    model, result = box_plan
    _, manifest, doc = exported
    assert doc["dataset"] == manifest.ref and doc["source"] == "simulated"
    assert doc["conventions"]["units"]["length"] == "m"
    assert "p_a = T_a_b @ p_b" in doc["conventions"]["frames"]["T_a_b"]
    surface = _file_mesh(box_file)
    for rec, g in zip(doc["grasps"], result.grasps, strict=True):
        T_ow = np.array(rec["T_object_wrist"]["matrix"])
        T_fw = np.array(rec["T_file_wrist"]["matrix"])
        np.testing.assert_allclose(T_fw, model.T_design_object @ g.T_object_wrist, atol=1e-12)
        for pose in (rec["T_object_wrist"], rec["T_file_wrist"]):
            R = Rotation.from_quat(pose["quaternion_xyzw"]).as_matrix()
            np.testing.assert_allclose(R, np.array(pose["matrix"])[:3, :3], atol=1e-12)
            np.testing.assert_allclose(pose["position"], np.array(pose["matrix"])[:3, 3])
        # a contact seen from the wrist, put in the file by T_file_wrist = the exported point
        p_obj = np.array(rec["contacts"]["object"]["points"])
        p_wrist = (p_obj - T_ow[:3, 3]) @ T_ow[:3, :3]
        p_file = p_wrist @ T_fw[:3, :3].T + T_fw[:3, 3]
        np.testing.assert_allclose(p_file, rec["contacts"]["file"]["points"], atol=1e-12)
        # ... and lies on the file's surface as far as the simulator's contact lies on the model
        d_file = trimesh.proximity.closest_point(surface, p_file)[1]
        d_obj = trimesh.proximity.closest_point(model.mesh, p_obj)[1]
        np.testing.assert_allclose(d_file, d_obj, atol=1e-9)
        assert d_file.max() < 1e-5
        n_file = np.array(rec["contacts"]["file"]["normals"])
        np.testing.assert_allclose(np.linalg.norm(n_file, axis=1), 1.0, atol=1e-9)
        assert rec["joints"]["names"] == list(HANDS["barrett"]().joint_names)
        assert len(rec["joints"]["q"]) == len(rec["joints"]["names"])


def test_points_on_the_model_surface_land_on_the_file_surface(box_file, exported, box_plan):
    """Contacts snapped exactly onto the object mesh map to the file's surface within 1e-6."""
    model, _ = box_plan
    store, manifest, _ = exported
    rows = store.load(manifest.ref).to_pylist()
    for r in rows:
        snapped, _, _ = trimesh.proximity.closest_point(model.mesh, np.array(r["contact_points"]))
        r["contact_points"] = snapped.tolist()
    surface = _file_mesh(box_file)
    for rec in export_records(rows):
        d = trimesh.proximity.closest_point(surface, np.array(rec["contacts"]["file"]["points"]))
        assert d[1].max() < 1e-6


def test_export_round_trips_every_number(exported):
    store, manifest, doc = exported
    rows = store.load(manifest.ref).to_pylist()
    assert len(doc["grasps"]) == len(rows)
    for rec, r in zip(doc["grasps"], rows, strict=True):
        assert np.array(rec["T_object_wrist"]["matrix"]).ravel().tolist() == r["T_object_wrist"]
        assert np.array(rec["T_file_object"]["matrix"]).ravel().tolist() == r["T_file_object"]
        assert rec["joints"]["q"] == r["q"] and rec["joints"]["q_start"] == r["q_start"]
        assert rec["contacts"]["object"]["points"] == r["contact_points"]
        assert rec["contacts"]["links"] == r["contact_links"]
        assert rec["scores"]["epsilon"] == r["epsilon"] and rec["rank"] == r["rank"]
        assert rec["scores"]["coverage"] is None  # no task: NaN -> null, never a number
        assert rec["mesh_digest"] == r["mesh_digest"]


def test_library_objects_record_their_library_name_and_design_frame(tmp_path):
    store = DatasetStore(tmp_path)
    r = plan("sphere", "barrett", None, "precision", max_labels=2, store=store)
    t = store.load(save_grasps(store, r).ref)
    assert set(t["object_ref"].to_pylist()) == {"library:sphere"}
    assert t["mesh_digest"].null_count == t.num_rows == len(r.grasps)
    T = np.reshape(t["T_file_object"][0].as_py(), (4, 4))
    np.testing.assert_array_equal(T, get_object("sphere").T_design_object)


def test_a_plan_without_its_model_is_refused(box_plan, tmp_path):
    _, result = box_plan
    with pytest.raises(PlanningInputError, match="pass obj=<the ObjectModel>"):
        save_grasps(DatasetStore(tmp_path), dataclasses.replace(result, obj=None))


def _old_version(store):
    """A grasps@1.0.0 written with the 1.0 schema (as before the file frame)."""
    table = pa.Table.from_pylist([], schema=GRASPS_1_0)
    return store.write("grasps", "1.0.0", table, kind="grasps",
                       provenance=Provenance("test", "simulated"))  # fmt: skip


def test_old_versions_still_load_and_export_says_why_not(tmp_path, capsys):
    store = DatasetStore(tmp_path)
    _old_version(store)
    assert store.load("grasps@1.0.0").schema.equals(GRASPS_1_0)
    assert store.verify("grasps@1.0.0").num_rows == 0
    with pytest.raises(PlanningInputError, match="plan the object again"):
        export_grasps(store, "grasps@1.0.0")
    assert main(["--root", str(tmp_path), "grasps", "list"]) == 0
    out = capsys.readouterr().out
    assert "grasps@1.0.0" in out and "object only" in out
    assert len(GRASPS) == len(GRASPS_1_0) + 5


@pytest.mark.parametrize(
    "ref, message",
    [
        ("grasps@9.9.9", "versions of grasps there: 1.0.0"),
        ("grasps@1.0.0", "records no mesh file frame"),
        ("gr@sps", "MAJOR.MINOR.PATCH"),
        ("my_grasps@1.1.0", "dataset 'my_grasps' has no version"),
    ],
)
def test_bad_refs_fail_in_one_line(tmp_path, capsys, ref, message):
    _old_version(DatasetStore(tmp_path))
    code = main(["--root", str(tmp_path), "grasps", "export", ref])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert err.startswith("taskgrasp: error:") and message in err
