"""benchmark_objects and plan_objects end to end on small sizes, against temporary stores."""

from __future__ import annotations

import hashlib
import io
import json

import mlflow
import numpy as np
import pandas as pd
import pytest

from experiments._objects import import_row, plan_spec
from taskgrasp import paths
from taskgrasp.models.objects import get_object
from taskgrasp.planning.batch import library_meshes

pytestmark = pytest.mark.slow
OCRTOC = paths.project_root().parent / "shared" / "meshes" / "ocrtoc"
SPECS = ("specs=[{hand: barrett, grasp_type: precision, planner: thumb_refine},"
         "{hand: parallel_jaw, grasp_type: precision, planner: antipodal}]")  # fmt: skip


def _runs(name):
    return mlflow.search_runs(experiment_names=[name], output_format="list")


def _text(run, path):
    return mlflow.artifacts.load_text(f"{run.info.artifact_uri}/{path}")


def _table(run, name):
    return pd.read_csv(io.StringIO(_text(run, f"tables/{name}.csv")))


def _sha(path):
    return "sha256:" + hashlib.sha256(path.read_bytes()).hexdigest()


def test_benchmark_objects_falls_back_to_library_meshes_and_is_reproducible(experiment):
    experiment("benchmark_objects", f"objects_dir={experiment.root}/no_such_folder",
               "fallback_objects=[box,sphere]", "max_labels=2", "labels=12",
               SPECS)  # fmt: skip
    (run,) = _runs("benchmark_objects")
    table = _table(run, "benchmark_objects")
    assert list(table["object"]) == ["box", "box", "sphere", "sphere"]
    assert set(table["source"]) == {"library_export"}
    assert run.data.tags["taskgrasp.data_source"] == "simulated,synthetic"
    for name, g in table.groupby("object"):
        assert g["mass_kg"].iloc[0] == pytest.approx(get_object(name).mass, rel=1e-9)
        path = experiment.root.joinpath(g["file"].iloc[0])
        assert g["digest"].iloc[0] == _sha(path)  # the exported OBJ's bytes
    # convex shapes: their one hull part holds exactly the surface's volume
    np.testing.assert_allclose(table["parts_volume_ratio"], 1.0, rtol=1e-6)
    assert (table["parts"] == 1).all() and table["import_decompose_s"].isna().all()
    planned = table[table["planner"] == "thumb_refine"]
    assert (planned["status"] == "ok").all() and planned["success"].all()
    assert (planned["epsilon"] > 0).all() and (planned["evaluations"] > 0).all()
    jaw = table[table["hand"] == "parallel_jaw"]
    assert (jaw["planner"] == "antipodal").all() and (jaw["status"] == "ok").all()
    # the jaw opens 85 mm: the box's 40 mm side fits between its pads, the 80 mm sphere not
    assert jaw.set_index("object")["success"].to_dict() == {"box": True, "sphere": False}
    m = run.data.metrics
    assert m["success_rate_barrett_precision"] == 1.0 and m["objects"] == 2
    assert m["success_rate_parallel_jaw_precision"] == 0.5 and m["plans_not_available"] == 0
    # the same import, labels and plan in this process give the same numbers (seeded)
    files = library_meshes(["sphere"], experiment.root / "again")
    _, model, labels = import_row("sphere", files["sphere"], "library_export", masses={},
                                  decompose=None, labels_n=12, seed=0)  # fmt: skip
    spec = {"hand": "barrett", "grasp_type": "precision", "planner": "thumb_refine"}
    row, _ = plan_spec(model, spec, labels, max_labels=2, seed=0, task="wrench:lift_hold")
    logged = planned[planned["object"] == "sphere"].iloc[0]
    assert row["evaluations"] == logged["evaluations"]
    assert row["epsilon"] == pytest.approx(logged["epsilon"], rel=1e-9)
    assert "| sphere" in _text(run, "tables/benchmark_objects.md")


@pytest.mark.meshes
@pytest.mark.skipif(not OCRTOC.is_dir(), reason=f"{OCRTOC} is absent (../shared not available)")
def test_benchmark_objects_uses_the_scans_and_their_published_masses(experiment):
    experiment("benchmark_objects", "objects=[power_drill]", "max_labels=2", "labels=12",
               "specs=[{hand: barrett, grasp_type: precision, planner: thumb_refine}]")  # fmt: skip
    (run,) = _runs("benchmark_objects")
    row = _table(run, "benchmark_objects").iloc[0]
    assert row["source"] == "scan" and row["mass_kg"] == 0.895  # YCB, MODELS.md
    assert row["mass_source"].startswith("published YCB mass")
    assert row["digest"] == _sha(OCRTOC / "power_drill.obj")
    assert row["parts"] > 1  # the V-HACD parts of the file
    assert run.data.tags["taskgrasp.data_source"] == "imported,simulated"


def test_plan_objects_sweeps_a_folder_one_child_per_file(experiment):
    folder = experiment.root / "meshes"
    files = library_meshes(["box", "sphere"], folder)
    experiment("plan_objects", "--multirun", f"objects_dir={folder}", "grasp_type=precision",
               "max_labels=2", "labels=12")  # fmt: skip
    runs = _runs("plan_objects")
    (parent,) = [r for r in runs if r.data.tags.get("taskgrasp.sweep") == "parent"]
    children = [r for r in runs if r.data.tags.get("taskgrasp.sweep") == "child"]
    assert len(children) == 2 and parent.info.status == "FINISHED"
    by_object = {c.data.params["object"]: c for c in children}
    assert set(by_object) == {"box", "sphere"}
    for name, child in by_object.items():
        p, m = child.data.params, child.data.metrics
        assert p["file"] == str(files[name]) and p["digest"] == _sha(files[name])
        assert p["hand"] == "barrett" and p["type"] == "precision"
        assert m["success"] == 1.0 and m["epsilon"] > 0 and m["evaluations"] > 0
        doc = json.loads(_text(child, f"grasps/{name}.json"))
        g = doc["grasps"][0]
        assert g["mesh_digest"] == p["digest"] and g["scores"]["epsilon"] == m["epsilon"]
        T = np.array(g["T_file_object"]["matrix"]) @ np.array(g["T_object_wrist"]["matrix"])
        np.testing.assert_allclose(T, g["T_file_wrist"]["matrix"], atol=1e-12)
        assert child.data.tags["taskgrasp.grasps"].startswith("grasps@1.1.")
    summary = _table(parent, "sweep_summary")
    assert sorted(summary["object"]) == ["box", "sphere"]
    for _, r in summary.iterrows():
        assert r["epsilon"] == by_object[r["object"]].data.metrics["epsilon"]
    assert len(experiment.store.versions("grasps")) == 2  # one published version per object


@pytest.mark.parametrize("sweep", [(), ("--multirun",)], ids=["run", "multirun"])
def test_plan_objects_names_a_missing_folder_in_one_line(experiment, sweep):
    proc = experiment("plan_objects", *sweep, f"objects_dir={experiment.root}/nothing",
                      check=False)  # fmt: skip
    assert proc.returncode == 1
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("taskgrasp: error: objects folder") and "does not exist" in last
    assert "Traceback" not in proc.stderr
