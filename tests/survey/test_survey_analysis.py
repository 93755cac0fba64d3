"""survey_analysis end to end on scripted raters whose choices are certain."""

from __future__ import annotations

import io

import mlflow
import pandas as pd
import pytest
from scipy import stats

from taskgrasp.planning.dataset import save_grasps
from tests.survey._plans import plan_both

pytestmark = pytest.mark.slow


def test_scripted_cohorts_through_the_app_give_their_planted_rates(experiment):
    store = experiment.store
    save_grasps(store, plan_both(store, "mug"), name="comparison_grasps")
    experiment(
        "survey_analysis",
        "survey.first=thumb_grid",
        "survey.participants=5",
        "survey.cohorts.null_control.p_first=0.0",
        "survey.cohorts.null_control.p_second=0.0",
        "survey.cohorts.planted.p_first=1.0",
        "survey.cohorts.planted.p_second=0.0",
    )
    (run,) = mlflow.search_runs(experiment_names=["survey_analysis"], output_format="list")
    m = run.data.metrics
    assert m["planted_barrett_first_pct"] == 100.0 and m["planted_barrett_second_pct"] == 0.0
    # five participants, each 100 % apart: the exact two-sided Wilcoxon p of n = 5
    assert m["planted_barrett_p_value"] == pytest.approx(stats.wilcoxon([100.0] * 5).pvalue)
    assert m["null_control_barrett_first_pct"] == 0.0
    assert "null_control_barrett_p_value" not in m  # no differences: no test
    assert run.data.tags["taskgrasp.data_source"] == "simulated,synthetic"
    text = mlflow.artifacts.load_text(f"{run.info.artifact_uri}/tables/planted_rates.csv")
    rates = pd.read_csv(io.StringIO(text)).set_index("planner")
    assert rates.loc["thumb_grid", "shown"] == 5 and rates.loc["graspit_sa", "selected"] == 0
    # the exports are SYNTHETIC versions of the store, one per cohort
    for version in ("1.0.0", "1.0.1"):
        manifest = store.manifest(f"survey_responses_scripted@{version}")
        assert manifest.provenance.source == "synthetic" and manifest.num_rows == 10
