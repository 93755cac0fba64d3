"""The simulation experiments end to end on small sizes, against a temporary MLflow store."""

from __future__ import annotations

import io

import mlflow
import numpy as np
import pandas as pd
import pytest

pytestmark = pytest.mark.slow


def _run(experiment, name, *overrides):
    experiment(name, *overrides)
    (run,) = mlflow.search_runs(experiment_names=[name], output_format="list")
    return run


def _table(run, name):
    text = mlflow.artifacts.load_text(f"{run.info.artifact_uri}/tables/{name}.csv")
    return pd.read_csv(io.StringIO(text))


def test_benchmark_sim_parallel_equals_serial_and_finds_force_closure(experiment):
    run = _run(
        experiment,
        "benchmark_sim",
        "benchmark.quick=true",
        "benchmark.hands=[barrett]",
        "benchmark.objects=[sphere,cylinder]",
        "benchmark.scans=[]",
    )
    table = _table(run, "candidates_per_second")
    assert list(table["object"]) == ["sphere", "cylinder"]
    assert table["identical"].all()  # 2 workers give the same epsilons as 1 process
    assert (table.loc[table["object"] == "sphere", "force_closure_frac"] >= 0.9).all()
    assert (table["mean_contacts"] >= 3).all()
    assert run.data.tags["taskgrasp.data_source"] == "simulated"
    stages = _table(run, "candidate_profile")
    assert len(stages) == 2 * 6  # two objects x six stages
    shares = stages.groupby("object")["share"].sum()
    assert np.allclose(shares, 1.0)
    assert (table["pybullet_calls"] >= 2).all()


def test_benchmark_sim_jaw_candidates_are_two_pad_force_closure_grasps(experiment):
    run = _run(
        experiment,
        "benchmark_sim",
        "benchmark.quick=true",
        "benchmark.hands=[parallel_jaw]",
        "benchmark.objects_by_hand.parallel_jaw=[box]",
        "benchmark.scans=[]",
        "benchmark.candidates.parallel_jaw=300",
    )
    (row,) = _table(run, "candidates_per_second").to_dict("records")
    assert row["hand"] == "parallel_jaw" and row["object"] == "box" and row["candidates"] == 30
    assert row["two_contact_frac"] >= 0.8  # antipodal pads, not the palm sampler's misses
    assert row["force_closure_frac"] >= 0.9 and row["failed"] == 0
    assert row["identical"]
    assert run.data.metrics["parallel_jaw_primitive_rate_per_core_mean"] > 0.0


def test_grasp_renders_logs_a_force_closure_grasp_and_its_scenes(experiment):
    run = _run(
        experiment,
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
