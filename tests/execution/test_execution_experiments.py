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


TABLE1_COLUMNS = {"task", "planning", "grasps", "does_not_hold", "no_grasp", "trials",
                  "successes", "success_sim", "ci_lo", "ci_hi", "zero_wrench_success_sim",
                  "zero_wrench_ci_lo", "zero_wrench_ci_hi", "wrench_effect", "wrench_effect_lo",
                  "wrench_effect_hi", "unreachable", "dissertation_real", "k0_N", "k_budget_N",
                  "source"}  # fmt: skip
COMPARISON_COLUMNS = {"task", "best_grasps", "pairs", "task_based_sim", "epsilon_based_sim",
                      "difference", "diff_lo", "diff_hi", "mcnemar_b", "mcnemar_c", "mcnemar_p",
                      "zero_wrench_difference", "wrench_attributable_difference",
                      "dissertation_difference", "here"}  # fmt: skip


def _ordered(t: pd.DataFrame, rate: str, lo: str, hi: str) -> None:
    ok = t[rate].notna()
    assert (t[lo][ok] <= t[rate][ok] + 1e-12).all() and (t[rate][ok] <= t[hi][ok] + 1e-12).all()


def test_task_execution_logs_table1_beside_the_dissertation(task_store):
    task_store("task_execution", "~tasks.plug_insertion", "~tasks.bulb_screwing", "seeds=2",
               "per_arm=1", "sensitivity.seeds=1", "sensitivity.mu=[]", "sensitivity.k_scale=[]",
               "sensitivity.pose_scale=[1.0]", "bootstrap=50", "n_jobs=1",
               "planning.max_labels=2", "render.frames=2", "render.size=[64,48]",
               "params.hold_time=0.2")  # fmt: skip
    run = _finished("task_execution")
    assert run.data.tags["taskgrasp.data_source"] == "simulated"
    t1 = _table(run.info.run_id, "table1_task_execution")
    assert TABLE1_COLUMNS <= set(t1.columns)
    assert list(t1.task) == ["mouse_sliding"] * 3 + ["overall"] * 3
    assert list(t1.planning[:3]) == ["task-based", "epsilon-based", "same grasp"]
    assert list(t1.dissertation_real[:2]) == [0.6, 0.4]
    assert set(t1.source) == {"SIMULATED"}
    _ordered(t1, "success_sim", "ci_lo", "ci_hi")
    _ordered(t1, "zero_wrench_success_sim", "zero_wrench_ci_lo", "zero_wrench_ci_hi")
    _ordered(t1, "wrench_effect", "wrench_effect_lo", "wrench_effect_hi")
    # the budget: k0 of the task, or the tool's weight when larger (it is lifted first)
    assert t1.k_budget_N[0] == pytest.approx(max(t1.k0_N[0], t1.weight_N[0]))
    grasps = _table(run.info.run_id, "planned_grasps")
    assert set(grasps.planning) <= {"task-based", "epsilon-based", "same grasp", "no grasp"}
    assert grasps.holds.isin([True, False]).all()
    trials = _table(run.info.run_id, "trials")
    assert set(trials.condition) <= {"wrench", "zero_wrench"}
    held = int(grasps.holds.sum())
    assert len(trials) == 2 * 2 * held  # seeds x conditions x holding grasps
    for cond, suffix in (("wrench", ""), ("zero_wrench", "/zero-wrench")):
        assert set(trials.disturbance[trials.condition == cond]) <= {"mouse_sliding/d00/0" + suffix}
    assert set(trials.failure.fillna("")) <= {"", "slip", "drop", "collision", "unreachable"}
    # paired seeds: every grasp of the task saw the same pose errors
    assert trials.groupby("trial").position_error_mm.nunique().le(1).all()
    cmp_ = _table(run.info.run_id, "task_vs_epsilon")
    assert COMPARISON_COLUMNS <= set(cmp_.columns)
    assert cmp_.dissertation_difference[0] == pytest.approx(0.2)
    _ordered(cmp_, "difference", "diff_lo", "diff_hi")
    assert cmp_.mcnemar_p.between(0, 1).all()
    sens = _table(run.info.run_id, "sensitivity_slip")
    assert set(sens.slip_tol_mm) == {10.0, 15.0, 20.0, 30.0}
    art = {a.path for a in mlflow.MlflowClient().list_artifacts(run.info.run_id, "figures")}
    assert {"figures/task_slip_over_time.png"} <= art
    assert run.data.metrics["grasps_not_holding"] == len(grasps) - held


def test_lift_success_logs_table5_and_the_report_shows_it(experiment, tmp_path):
    experiment("lift_success", "objects=[cup]", "trials=2", "n_jobs=1",
               "planning.max_labels=2", "render.objects=[cup]", "render.frames=2",
               "render.size=[64,48]", "params.hold_time=0.2")  # fmt: skip
    run = _finished("lift_success")
    t5 = _table(run.info.run_id, "table5_lift_success")
    assert {
        "object",
        "outcome",
        "holds",
        "trials",
        "successes",
        "success_sim",
        "ci_lo",
        "ci_hi",
        "unreachable",
        "dissertation_real",
        "source",
    } <= set(t5.columns)
    assert list(t5.object) == ["cup"] and t5.dissertation_real[0] == 1.0
    assert t5.outcome[0] in ("executed", "does not hold", "no grasp", "unreachable")
    assert t5.trials[0] + t5.unreachable[0] in (0, 2)  # 0 when no planned grasp is executable
    _ordered(t5, "success_sim", "ci_lo", "ci_hi")
    by_type = _table(run.info.run_id, "power_vs_precision")
    assert by_type.dissertation_real.iloc[-1] == pytest.approx(0.79)
    _ordered(by_type, "success_sim", "ci_lo", "ci_hi")
    from reports.build import build_report

    md, _ = build_report(tmp_path / "report", experiment.uri)
    text = md.read_text()
    assert "Table 5: lift success" in text and "SIMULATED" in text
