"""The object_library experiment end to end against temporary dataset and MLflow stores."""

from __future__ import annotations

import os
import subprocess
import sys

import mlflow
import pytest

from taskgrasp import paths
from taskgrasp.data.recipes import DatasetRecipe, build_dataset
from taskgrasp.data.store import DatasetStore

pytestmark = pytest.mark.slow
OBJECTS = ["mug", "tote_tool", "sphere"]


def test_object_library_experiment_logs_tables_and_figures(tmp_path):
    store = DatasetStore(str(tmp_path / "datasets"))
    for name, builder in (("object_set", "object_library"), ("thumb_placements", "thumb_labels")):
        build_dataset(
            store,
            DatasetRecipe(
                name=name,
                version="1.0.0",
                kind=name,
                builder=builder,
                source="synthetic",
                seed=3,
                params={"objects": OBJECTS},
            ),
        )
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    env = dict(os.environ, TASKGRASP_DATASETS=str(tmp_path / "datasets"), MLFLOW_TRACKING_URI=uri)
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "experiments.object_library",
            "figures.label_objects=[tote_tool]",
            f"hydra.run.dir={tmp_path}/outputs",
        ],
        cwd=paths.project_root(),
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    mlflow.set_tracking_uri(uri)
    (run,) = mlflow.search_runs(experiment_names=["object_library"], output_format="list")
    assert run.data.metrics["objects"] == 3
    assert run.data.metrics["tote_handle_labels"] == 161
    assert run.data.tags["taskgrasp.data_source"] == "synthetic"
    artifacts = {
        a.path
        for folder in ("tables", "figures")
        for a in mlflow.MlflowClient().list_artifacts(run.info.run_id, folder)
    }
    assert {
        "tables/object_set.csv",
        "tables/thumb_label_counts.csv",
        "tables/dissertation_comparison.csv",
        "figures/gallery.png",
        "figures/labels_tote_tool.png",
    } <= artifacts
