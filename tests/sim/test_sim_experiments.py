"""The simulation experiments end to end on small sizes, against a temporary MLflow store."""

from __future__ import annotations

import io
import os
import subprocess
import sys

import mlflow
import pandas as pd
import pytest

from taskgrasp import paths

pytestmark = pytest.mark.slow


def _run(tmp_path, name, *overrides):
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            f"experiments.{name}",
            *overrides,
            f"hydra.run.dir={tmp_path}/outputs/{name}",
        ],
        cwd=paths.project_root(),
        env=dict(os.environ, MLFLOW_TRACKING_URI=uri),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    mlflow.set_tracking_uri(uri)
    (run,) = mlflow.search_runs(experiment_names=[name], output_format="list")
    return run


def _table(run, name):
    text = mlflow.artifacts.load_text(f"{run.info.artifact_uri}/tables/{name}.csv")
    return pd.read_csv(io.StringIO(text))


def test_benchmark_sim_parallel_equals_serial_and_finds_force_closure(tmp_path):
    run = _run(
        tmp_path,
        "benchmark_sim",
        "benchmark.quick=true",
        "benchmark.hands=[barrett]",
        "benchmark.objects=[sphere,cylinder]",
    )
    table = _table(run, "candidates_per_second")
    assert list(table["object"]) == ["sphere", "cylinder"]
    assert table["identical"].all()  # 2 workers give the same epsilons as 1 process
    assert (table.loc[table["object"] == "sphere", "force_closure_frac"] >= 0.9).all()
    assert (table["mean_contacts"] >= 3).all()
    assert run.data.tags["taskgrasp.data_source"] == "simulated"


def test_grasp_renders_logs_a_force_closure_grasp_and_its_scenes(tmp_path):
    run = _run(
        tmp_path,
        "grasp_renders",
        "renders.hands=[barrett]",
        "renders.objects=[mug]",
        "renders.candidates=20",
    )
    assert run.data.metrics["epsilon_barrett_mug"] > 0.0
    client = mlflow.MlflowClient()
    top = {a.path for a in client.list_artifacts(run.info.run_id)}
    assert {"figures", "tables", "scenes"} <= top
    scenes = {a.path for a in client.list_artifacts(run.info.run_id, "scenes")}
    assert any(p.endswith(".html") for p in scenes) and any(p.endswith(".glb") for p in scenes)
