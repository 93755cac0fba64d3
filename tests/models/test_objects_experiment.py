"""The object_library experiment end to end against temporary dataset and MLflow stores."""

from __future__ import annotations

import mlflow
import pytest

from taskgrasp.catalog import build_dataset
from taskgrasp.data.recipes import DatasetRecipe

pytestmark = pytest.mark.slow
OBJECTS = ["mug", "tote_tool", "sphere"]


def test_object_library_experiment_logs_tables_and_figures(experiment):
    store = experiment.store
    for name, builder in (("object_set", "object_library"), ("thumb_placements", "thumb_labels")):
        build_dataset(
            store,
            DatasetRecipe(
                name=name,
                version="1.1.0",
                kind=name,
                builder=builder,
                source="synthetic",
                seed=3,
                params={"objects": OBJECTS},
            ),
        )
    experiment("object_library", "figures.label_objects=[tote_tool]")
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
