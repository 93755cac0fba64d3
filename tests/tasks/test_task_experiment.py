"""The task_models experiment end to end on a small simulated TWC (temporary stores)."""

from __future__ import annotations

import os
import subprocess
import sys

import mlflow
import numpy as np
import pytest

from taskgrasp import paths
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.store import DatasetStore
from taskgrasp.tasks.datasets import twc_dataset

pytestmark = pytest.mark.slow


def test_task_models_logs_the_distribution_study(tmp_path):
    params = {"tasks": ["mouse_sliding", "bulb_screwing"], "demonstrators": 1, "trials": 1}
    table = twc_dataset(params, np.random.default_rng(0))
    store = DatasetStore(tmp_path / "datasets")
    prov = Provenance("simulated_twc", "simulated", config=params, seed=0)
    store.write("twc", "1.0.0", table, kind="twc", provenance=prov)
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    env = dict(os.environ, MLFLOW_TRACKING_URI=uri, TASKGRASP_DATASETS=str(tmp_path / "datasets"))
    proc = subprocess.run(
        [sys.executable, "-m", "experiments.task_models", "sampling.n=300",
         f"hydra.run.dir={tmp_path}/outputs/task_models"],
        cwd=paths.project_root(), env=env, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "bulb_screwing" in proc.stdout and "simulated" in proc.stdout
    mlflow.set_tracking_uri(uri)
    (run,) = mlflow.search_runs(experiment_names=["task_models"], output_format="list")
    assert run.data.metrics["tasks"] == 2
    assert 0 < run.data.metrics["median_ppcc_normal"] <= 1
    client = mlflow.MlflowClient(uri)
    names = {
        a.path for d in ("tables", "figures") for a in client.list_artifacts(run.info.run_id, d)
    }
    assert {"tables/distribution_study.csv", "figures/qq_forces.png",
            "figures/task_wrench_clusters.png"} <= names  # fmt: skip
