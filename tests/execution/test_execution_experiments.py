"""The task_execution and lift_success experiments end to end (tiny runs, temporary stores)."""

from __future__ import annotations

import io

import mlflow
import numpy as np
import pandas as pd
import pytest

from taskgrasp.data.manifest import Provenance

pytestmark = pytest.mark.slow


def _table(run_id: str, name: str) -> pd.DataFrame:
    text = mlflow.artifacts.load_text(f"runs:/{run_id}/tables/{name}.csv")
    return pd.read_csv(io.StringIO(text))


def _finished(name: str):
    runs = mlflow.search_runs(experiment_names=[name], output_format="list")
    assert len(runs) == 1 and runs[0].info.status == "FINISHED"
    return runs[0]


@pytest.fixture
def task_store(experiment):
    """One simulated mouse-sliding demonstration as the twc and tms datasets of the recipes."""
    from taskgrasp.planning.inputs import default_ref
    from taskgrasp.tasks.datasets import simulate_tasks
    from taskgrasp.tasks.tms import tms_table
    from taskgrasp.tasks.twc import twc_table

    records, tools, _ = simulate_tasks(
        {"tasks": ["mouse_sliding"], "demonstrators": 1, "trials": 1}, np.random.default_rng(0)
    )
    for name, build in (("twc", twc_table), ("tms", tms_table)):
        version = default_ref(name).split("@")[1]
        experiment.store.write(name, version, build(records, tools), kind=name,
                               provenance=Provenance("test", "simulated"))  # fmt: skip
    return experiment


def test_task_execution_logs_table1_beside_the_dissertation(task_store):
    task_store("task_execution", "~tasks.plug_insertion", "~tasks.bulb_screwing", "trials=2",
               "n_jobs=1", "planning.max_labels=2", "render.frames=2",
               "render.size=[64,48]", "params.hold_time=0.2")  # fmt: skip
    run = _finished("task_execution")
    assert run.data.tags["taskgrasp.data_source"] == "simulated"
    t1 = _table(run.info.run_id, "table1_task_execution")
    assert list(t1.task) == ["mouse_sliding"] * 2 + ["overall"] * 2
    assert list(t1.planning[:2]) == ["task-based", "epsilon-based"]
    assert list(t1.dissertation_real[:2]) == [0.6, 0.4]
    assert set(t1.source) == {"SIMULATED"}
    trials = _table(run.info.run_id, "trials")
    assert len(trials) == 4 and set(trials.disturbance) == {"mouse_sliding/d00/0"}
    assert set(trials.failure.fillna("")) <= {"", "slip", "drop", "collision", "unreachable"}
    verdict = _table(run.info.run_id, "task_vs_epsilon")
    assert verdict.difference_points_dissertation[0] == pytest.approx(20.0)
    art = {a.path for a in mlflow.MlflowClient().list_artifacts(run.info.run_id, "figures")}
    assert {"figures/task_slip_over_time.png", "figures/task_frames.png"} <= art
    assert 0.0 <= run.data.metrics["task_based_success"] <= 1.0


def test_lift_success_logs_table5_and_the_report_shows_it(experiment, tmp_path):
    experiment("lift_success", "objects=[cup]", "trials=2", "n_jobs=1",
               "planning.max_labels=2", "render.objects=[cup]", "render.frames=2",
               "render.size=[64,48]", "params.hold_time=0.2")  # fmt: skip
    run = _finished("lift_success")
    t5 = _table(run.info.run_id, "table5_lift_success")
    assert list(t5.object) == ["cup"] and t5.dissertation_real[0] == 1.0
    assert t5.trials[0] in (0, 2)  # 0 when no planned grasp clears the table (noted)
    by_type = _table(run.info.run_id, "power_vs_precision")
    assert by_type.dissertation_real.iloc[-1] == pytest.approx(0.79)
    from reports.build import build_report

    md, _ = build_report(tmp_path / "report", experiment.uri)
    text = md.read_text()
    assert "Table 5: lift success" in text and "SIMULATED" in text
