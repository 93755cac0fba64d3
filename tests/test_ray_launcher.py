"""The Ray launcher's pieces that need no Ray: the workers' environment, failing a job's runs."""

from __future__ import annotations

import os

import mlflow
import pytest
from omegaconf import OmegaConf

from experiments import _ray_launcher, _tracking
from taskgrasp import paths


@pytest.fixture
def clean_env(monkeypatch):
    for name in list(os.environ):
        if name.startswith(("TASKGRASP_", "MLFLOW_")) or name == "PYTHONPATH":
            monkeypatch.delenv(name)
    before = mlflow.get_tracking_uri()
    yield monkeypatch
    mlflow.set_tracking_uri(before)


def test_workers_get_the_store_the_datasets_the_checkout_and_the_project_variables(clean_env):
    clean_env.setenv(_tracking.PARENT_RUN_ENV, "abc123")
    clean_env.setenv("TASKGRASP_TRACKING_URI", "http://tracking.example:5000")
    clean_env.setenv("PYTHONPATH", f"/opt/extra{os.pathsep}{paths.project_root()}")
    clean_env.setenv("UNRELATED", "x")
    mlflow.set_tracking_uri("sqlite:////data/mlflow.db")
    init = _ray_launcher.init_config(
        OmegaConf.create({"address": "auto", "runtime_env": {"env_vars": {"EXTRA": "1"}}})
    )
    assert init == {
        "address": "auto",
        "runtime_env": {
            "env_vars": {
                "TASKGRASP_MLFLOW_PARENT_RUN_ID": "abc123",
                "TASKGRASP_TRACKING_URI": "http://tracking.example:5000",
                "MLFLOW_TRACKING_URI": "sqlite:////data/mlflow.db",
                "TASKGRASP_DATASETS": str(paths.project_root() / "datasets"),
                "PYTHONPATH": f"{paths.project_root()}{os.pathsep}/opt/extra",
                "EXTRA": "1",
            }
        },
    }


def test_a_local_ray_gets_a_small_object_store_and_config_variables_win(clean_env):
    clean_env.setenv("TASKGRASP_DATASETS", "/shared/datasets")
    mlflow.set_tracking_uri("http://127.0.0.1:5000")
    init = _ray_launcher.init_config(
        OmegaConf.create({"address": None, "runtime_env": {"env_vars": {
            "TASKGRASP_DATASETS": "/elsewhere"}}})
    )  # fmt: skip
    assert init["object_store_memory"] == 78_643_200
    assert init["runtime_env"]["env_vars"]["TASKGRASP_DATASETS"] == "/elsewhere"
    assert init["runtime_env"]["env_vars"]["MLFLOW_TRACKING_URI"] == "http://127.0.0.1:5000"


def test_failing_a_job_touches_only_its_unfinished_runs(tmp_path, empty_mlflow_store, clean_env):
    import shutil

    shutil.copyfile(empty_mlflow_store, tmp_path / "mlflow.db")
    mlflow.set_tracking_uri(f"sqlite:///{tmp_path / 'mlflow.db'}")
    client = mlflow.MlflowClient()
    experiment = _tracking.experiment_id("probe")
    parent = client.create_run(experiment).info.run_id
    runs = {}
    for key, job, status in [
        ("running", "1", None), ("reaped", "1", "KILLED"), ("own_error", "1", "FAILED"),
        ("finished", "1", "FINISHED"), ("other_job", "2", None),
    ]:  # fmt: skip
        tags = {"mlflow.parentRunId": parent, _tracking.JOB_TAG: job}
        runs[key] = client.create_run(experiment, tags=tags).info.run_id
        if status:
            client.set_terminated(runs[key], status)
    failed = _ray_launcher.fail_job_runs(parent, 1, "its Ray task failed: WorkerCrashedError: x")
    assert sorted(failed) == sorted([runs["running"], runs["reaped"]])
    status = {k: client.get_run(i).info.status for k, i in runs.items()}
    assert status == {
        "running": "FAILED", "reaped": "FAILED", "own_error": "FAILED",
        "finished": "FINISHED", "other_job": "RUNNING",
    }  # fmt: skip
    error = client.get_run(runs["running"]).data.tags["taskgrasp.error"]
    assert error == "its Ray task failed: WorkerCrashedError: x"
    assert "taskgrasp.error" not in client.get_run(runs["own_error"]).data.tags
    assert _ray_launcher.fail_job_runs(None, 1, "no sweep") == []
