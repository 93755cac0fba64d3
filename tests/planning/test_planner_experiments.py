"""The planner experiments end to end on tiny sizes, against temporary stores."""

from __future__ import annotations

import io

import mlflow
import numpy as np
import pandas as pd
import pytest

from experiments.benchmark_planner import fibonacci_sphere, weight_task
from taskgrasp.models.objects import get_object


def _run(experiment, name, *overrides):
    experiment(name, *overrides)
    (run,) = mlflow.search_runs(experiment_names=[name], output_format="list")
    return run


def _table(run, name):
    text = mlflow.artifacts.load_text(f"{run.info.artifact_uri}/tables/{name}.csv")
    return pd.read_csv(io.StringIO(text))


def test_weight_task_is_the_tools_weight_in_every_direction():
    u = fibonacci_sphere(200)
    np.testing.assert_allclose(np.linalg.norm(u, axis=1), 1.0)
    np.testing.assert_allclose(u.mean(axis=0), 0.0, atol=0.01)  # no preferred direction
    obj = get_object("tote_tool")
    task = weight_task(obj, 20.0, 50, 9.81)
    np.testing.assert_allclose(np.linalg.norm(task.required[:, :3], axis=1), obj.mass * 9.81)
    assert not task.required[:, 3:].any()  # gravity acts at the COM: no torque
    assert task.k0 == pytest.approx(min(obj.mass * 9.81, 20.0))
    assert weight_task(obj, 5.0, 10, 9.81).k0 == 5.0  # the hand's force cap (eq. 4.10)


@pytest.mark.slow
def test_benchmark_planner_counts_the_grid_and_its_peers_agree(experiment):
    run = _run(
        experiment,
        "benchmark_planner",
        "benchmark.max_labels=3",
        "benchmark.gravity_directions=20",
        "peer.labels=2",
    )
    m = run.data.metrics
    assert m["grid_candidates"] == 3 * 13 * 19  # labels x pitches x flexions, one direction
    assert m["grid_labels"] == 3
    assert m["peer_identical"] == 1.0  # 2 processes evaluate exactly what 1 process does
    # the issue-4 pipeline scores the same poses to the same epsilon (an independent path)
    assert m["peer_plain_agree_frac"] == 1.0
    assert m["refine_candidates"] < m["grid_candidates"]
    assert m["task_k0"] == pytest.approx(get_object("tote_tool").mass * 9.81)
    assert 0.0 <= m["grid_best_coverage"] <= 1.0
    runs = _table(run, "planner_runs")
    assert len(runs) == 6
    grid = runs.iloc[0]
    assert grid["evaluations_to_best"] <= grid["candidates"]
    assert set(run.data.tags["taskgrasp.data_source"].split(",")) == {"simulated", "synthetic"}


@pytest.mark.slow
def test_planner_comparison_puts_the_constrained_thumb_on_a_label(experiment):
    run = _run(
        experiment,
        "planner_comparison",
        "comparison.hands=[barrett]",
        "comparison.objects=[mug]",
        "comparison.max_labels.barrett=2",
        "comparison.with_tasks=false",
        "comparison.workers=1",
    )
    plans = _table(run, "plans")
    assert list(plans["planner"]) == ["thumb_refine", "graspit_sa"]
    thumb = plans.iloc[0]
    assert thumb["found"] and thumb["type_match"]  # power: the palm touches
    # the thumb's fingertip touches the object at a label point (the constraint, end to end)
    assert thumb["thumb_contact_mm"] < 3.0
    assert thumb["thumb_place_mm"] == thumb["thumb_contact_mm"]
    # sa_budget=match: the annealer gets exactly the thumb plan's evaluations
    assert plans.iloc[1]["evaluations"] == thumb["evaluations"]
    found = plans[plans["found"]]
    # the demonstrated pose is one of the labels: never nearer than the nearest label
    assert (found["demo_mm"] >= found["thumb_label_mm"] - 1e-9).all()
    assert ((found["demo_axis_deg"] >= 0) & (found["demo_axis_deg"] <= 90)).all()
    summary = _table(run, "summary").set_index("planner")
    assert summary.loc["thumb_refine", "survey_pct_dissertation"] == 92.31
    assert summary.loc["graspit_sa", "survey_pct_dissertation"] == 5.77
    figures = {a.path for a in mlflow.MlflowClient().list_artifacts(run.info.run_id, "figures")}
    assert figures == {"figures/best_grasps_barrett.png"}
    # the best grasps are published for `taskgrasp survey build`, scores as in the plans table
    ref = run.data.tags["taskgrasp.grasps"]
    assert ref.startswith("comparison_grasps@1.1.")
    grasps = experiment.store.load(ref).to_pandas()
    assert list(grasps["planner"]) == ["thumb_refine", "graspit_sa"]
    np.testing.assert_allclose(grasps["epsilon"], plans["epsilon"])
