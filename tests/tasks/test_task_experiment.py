"""The task_models experiment end to end on a small simulated TWC (temporary stores)."""

from __future__ import annotations

import mlflow
import numpy as np
import pytest

from taskgrasp.data.manifest import Provenance
from taskgrasp.tasks.datasets import twc_dataset

pytestmark = pytest.mark.slow


def test_task_models_logs_the_distribution_study(experiment):
    params = {"tasks": ["mouse_sliding", "bulb_screwing"], "demonstrators": 1, "trials": 1}
    table = twc_dataset(params, np.random.default_rng(0))
    prov = Provenance("simulated_twc", "simulated", config=params, seed=0)
    experiment.store.write("twc", "1.1.0", table, kind="twc", provenance=prov)
    proc = experiment("task_models", "sampling.n=300")
    assert "bulb_screwing" in proc.stdout and "simulated" in proc.stdout
    (run,) = mlflow.search_runs(experiment_names=["task_models"], output_format="list")
    assert run.data.metrics["tasks"] == 2
    assert 0 < run.data.metrics["median_ppcc_normal"] <= 1
    client = mlflow.MlflowClient(experiment.uri)
    names = {
        a.path for d in ("tables", "figures") for a in client.list_artifacts(run.info.run_id, d)
    }
    assert {"tables/distribution_study.csv", "figures/qq_forces.png",
            "figures/task_wrench_clusters.png"} <= names  # fmt: skip
