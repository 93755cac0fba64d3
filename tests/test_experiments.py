"""Experiments end to end: Hydra sweeps on the joblib launcher, MLflow runs, the report.

These run the real entry points in subprocesses against a temporary dataset store and a
temporary SQLite MLflow store, so the project's own stores are never touched.
"""

from __future__ import annotations

import shutil

import mlflow
import pytest

from taskgrasp.data.manifest import Provenance

pytestmark = pytest.mark.slow
NAME = "glove_trajectories"


@pytest.fixture
def experiment(fresh_experiment):
    """Here the first experiment of a test creates the MLflow store, as on a new machine (a
    sweep's launcher, a single run; elsewhere tests start from a copied empty store). The tests
    of failures, which are not about the first setup, copy the empty store first."""
    return fresh_experiment


@pytest.fixture
def digest(experiment, glove_table):
    """Publish the small glove table in the runner's store; its content digest."""
    manifest = experiment.store.write(
        NAME, "1.0.0", glove_table, kind=NAME, provenance=Provenance("test", "synthetic")
    )
    return manifest.digest


def test_joblib_sweep_gives_one_parent_and_four_children(experiment, digest):
    proc = experiment("glove_summary", "--multirun", "summary.max_per_type=1,2,3,4")
    assert "Joblib.Parallel(n_jobs=2" in proc.stdout + proc.stderr
    assert "Callback" not in proc.stderr  # Hydra turns callback errors into mere warnings
    runs = mlflow.search_runs(experiment_names=["glove_summary"], output_format="list")
    parents = [r for r in runs if r.data.tags.get("taskgrasp.sweep") == "parent"]
    children = [r for r in runs if r.data.tags.get("taskgrasp.sweep") == "child"]
    assert len(runs) == 5 and len(parents) == 1 and len(children) == 4
    parent_id = parents[0].info.run_id
    assert parents[0].info.status == "FINISHED"
    assert {r.data.tags["mlflow.parentRunId"] for r in children} == {parent_id}
    assert sorted(r.data.params["summary.max_per_type"] for r in children) == ["1", "2", "3", "4"]
    for child in children:
        assert child.info.status == "FINISHED"
        params = child.data.params
        assert params["dataset.params.n_subjects"] == "4"
        assert params["summary.sensors"].startswith('["thumb_mp"')
        assert child.data.tags[f"taskgrasp.dataset.{NAME}"] == f"{NAME}@1.0.0"
        assert child.data.tags[f"taskgrasp.dataset.{NAME}.digest"] == digest
        assert child.data.tags["taskgrasp.data_source"] == "synthetic"
        inputs = child.inputs.dataset_inputs
        assert len(inputs) == 1
        assert inputs[0].dataset.name == f"{NAME}@1.0.0"
        assert inputs[0].dataset.digest == digest[:36]
        artifacts = {a.path for a in mlflow.MlflowClient().list_artifacts(child.info.run_id)}
        assert {"config", "tables", "figures"} <= artifacts
        assert child.data.metrics["trajectories"] == 6


def test_single_runs_and_report(experiment, digest, tmp_path):
    experiment("glove_summary")
    proc = experiment(
        "benchmark_datasets",
        "benchmark.builds=1",
        "benchmark.repeats=2",
        "dataset.params.n_trials=1",
        "dataset.params.n_subjects=1",
    )
    assert "load with verification / bare read" in proc.stdout
    from reports.build import build_report

    md_path, html_path = build_report(tmp_path / "report", experiment.uri)
    markdown = md_path.read_text()
    assert "## Glove grasp trajectories (dataset summary)" in markdown
    assert "SYNTHETIC data made by taskgrasp's generator" in markdown
    assert "| large_wrap" in markdown and "| tripod" in markdown  # the summary table rows
    assert "load with verification / bare read" in markdown
    figures = list((tmp_path / "report" / "figures").glob("*.png"))
    assert len(figures) == 1 and figures[0].stat().st_size > 10_000
    page = html_path.read_text()
    assert page.count("data:image/png;base64,") == 1 and "<table" in page


def test_missing_dataset_is_one_clear_line(experiment, digest, empty_mlflow_store):
    shutil.copyfile(empty_mlflow_store, experiment.root / "mlflow.db")
    proc = experiment("glove_summary", "dataset.version=7.0.0", check=False)
    assert proc.returncode == 1
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("taskgrasp: error:")
    assert "versions of glove_trajectories there: 1.0.0" in last
    assert "Traceback" not in proc.stderr
    failed = mlflow.search_runs(experiment_names=["glove_summary"], output_format="list")
    assert [r.info.status for r in failed] == ["FAILED"]


def test_failed_sweep_job_marks_the_parent_failed(experiment, digest, empty_mlflow_store):
    shutil.copyfile(empty_mlflow_store, experiment.root / "mlflow.db")
    proc = experiment(
        "glove_summary",
        "--multirun",
        "summary.max_per_type=2",
        "summary.sensors=[no_such_sensor]",
        check=False,
    )
    assert proc.returncode != 0
    runs = mlflow.search_runs(experiment_names=["glove_summary"], output_format="list")
    statuses = {r.data.tags.get("taskgrasp.sweep"): r.info.status for r in runs}
    assert statuses == {"parent": "FAILED", "child": "FAILED"}


def test_report_splits_a_table_by_columns_in_order_of_appearance():
    import pandas as pd

    from reports.build import split_table

    frame = pd.DataFrame({"dataset": ["b", "a", "b"], "protocols": ["p", "p", "q"],
                          "rate": [0.5, 0.7, 0.9]})  # fmt: skip
    parts = split_table("Table 2", frame, ("dataset", "protocols"))
    assert [c for c, _ in parts] == ["Table 2 (dataset b, protocols p)",
                                     "Table 2 (dataset a, protocols p)",
                                     "Table 2 (dataset b, protocols q)"]  # fmt: skip
    assert [list(t.rate) for _, t in parts] == [[0.5], [0.7], [0.9]]
    assert list(parts[0][1].columns) == ["rate"]
    assert split_table("T", frame) == [("T", frame)]
    assert split_table("T", frame, ("missing",))[0][1] is frame
