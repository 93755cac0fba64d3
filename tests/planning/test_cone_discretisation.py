"""The cone_discretisation experiment (issue #13 item 6): its ranking statistics on hand-made
cases, and the experiment end to end on tiny settings (temporary stores)."""

from __future__ import annotations

import mlflow
import numpy as np
import pandas as pd
import pytest
from test_task_grasp_experiments import _tiny_labels, _tiny_task_store

from taskgrasp.planning import Evaluation


def _ev(eps, cov=np.nan, k_min=np.nan, index=0):
    return Evaluation(np.eye(4), np.zeros(1), np.zeros(1), None, None, epsilon=eps,
                      coverage=cov, k_min=k_min, force_closure=True, index=index)  # fmt: skip


def test_ranking_statistics_of_a_swap_and_of_a_reversal():
    from experiments.cone_discretisation import compare_rankings, epsilon_change, positions

    base = [_ev(0.30), _ev(0.50), _ev(0.45), _ev(0.10)]
    np.testing.assert_array_equal(positions(base, "epsilon"), [2, 0, 1, 3])
    swap = [_ev(0.30), _ev(0.44), _ev(0.46), _ev(0.10)]  # the top two trade places
    s = compare_rankings(base, swap, "epsilon", top_k=2)
    assert s["top1_changed"] and s["base_top1_place"] == 1 and s["base_top1_in_top_k"]
    assert s["kendall_tau"] == pytest.approx(4 / 6)  # 5 concordant, 1 discordant of 6 pairs
    assert s["spearman"] == pytest.approx(1 - 6 * 2 / (4 * 15))
    assert s["base_gap"] == pytest.approx(0.05 / 0.50)
    rev = [_ev(-e.epsilon) for e in base]
    r = compare_rankings(base, rev, "epsilon", top_k=3)
    assert r["kendall_tau"] == pytest.approx(-1) and r["base_top1_place"] == 3
    assert not r["base_top1_in_top_k"]
    same = compare_rankings(base, base, "epsilon", top_k=1)
    assert not same["top1_changed"] and same["kendall_tau"] == pytest.approx(1)
    c = epsilon_change(base, swap)
    assert c["max_rel_change"] == pytest.approx(0.06 / 0.50)
    assert c["median_rel_change"] == pytest.approx(np.median([0, 0.12, 0.01 / 0.45, 0]))
    assert c["max_change_of_best"] == pytest.approx(0.06 / 0.50)


def test_coverage_ranking_breaks_q_ties_by_k_min():
    from experiments.cone_discretisation import compare_rankings

    base = [_ev(0.3, 1.0, 5.0), _ev(0.2, 1.0, 4.0), _ev(0.4, 0.8, 9.0)]
    finer = [_ev(0.31, 1.0, 3.9), _ev(0.21, 1.0, 4.0), _ev(0.41, 0.8, 8.0)]
    s = compare_rankings(base, finer, "coverage", top_k=1)
    assert s["top1_changed"] and s["base_top1_place"] == 1 and s["base_gap"] == 0.0


def test_the_reference_pool_is_the_union_of_every_variants_top():
    from experiments.cone_discretisation import reference_pool

    a = [_ev(0.5, 0.1), _ev(0.4, 0.9), _ev(0.3, 0.2), _ev(0.1, 0.3)]
    b = [_ev(0.3, 0.1), _ev(0.4, 0.9), _ev(0.5, 0.2), _ev(0.1, 0.3)]
    assert reference_pool({"a": a, "b": b}, 1) == [0, 1, 2]
    assert reference_pool({"a": a}, 2) == [0, 1, 3]


@pytest.mark.slow
def test_cone_discretisation_runs_end_to_end(experiment, tmp_path):
    _tiny_labels(experiment.store, ["light_bulb"])
    _tiny_task_store(experiment.store, ["bulb_screwing"])
    proc = experiment(
        "cone_discretisation", "run_tasks=[bulb_screwing]",
        "tasks.bulb_screwing.grasp_types=[precision]", "planner.max_labels=2",
        "planner.step_deg=15", "cone.phases_deg=[45,22.5]", "cone.fine_m=[16]",
        "reference.m=16", "reference.pool=2", "finalists.top=1000",
    )  # fmt: skip
    assert "SIMULATED" in proc.stdout
    (run,) = mlflow.search_runs(experiment_names=["cone_discretisation"], output_format="list")
    client = mlflow.MlflowClient(experiment.uri)
    tables = {a.path for a in client.list_artifacts(run.info.run_id, "tables")}
    assert {"tables/rank_changes.csv", "tables/epsilon_change.csv", "tables/top1_picks.csv",
            "tables/summary.csv", "tables/candidates.csv"} <= tables  # fmt: skip

    def csv(name):
        return pd.read_csv(client.download_artifacts(run.info.run_id, f"tables/{name}.csv"))

    m = run.data.metrics
    assert m["tasks"] == 1 and m["base_reproduced_max_abs_diff"] == 0.0
    cand = csv("candidates")
    assert len(cand) >= 2
    # 45 degrees = one edge spacing of the 8-edge pyramid: the same wrench space
    np.testing.assert_allclose(cand["epsilon_m8_p45"], cand.epsilon_base, rtol=1e-9, atol=1e-12)
    # 16 edges at phase 0 contain the 8 (and the 8 turned by 22.5 degrees): never smaller
    assert (cand.epsilon_m16_p0 >= cand.epsilon_base - 1e-12).all()
    assert (cand.epsilon_m16_p0 >= cand["epsilon_m8_p22.5"] - 1e-12).all()
    assert (cand.coverage_m16_p0 >= cand.coverage_base).all()
    pool = cand[cand.in_pool]  # the reference here is the same 16-edge cone: equal scores
    np.testing.assert_array_equal(pool.epsilon_ref_m16_p0, pool.epsilon_m16_p0)
    assert cand[~cand.in_pool].epsilon_ref_m16_p0.isna().all()
    change = csv("epsilon_change").set_index("variant")
    assert change.max_rel_change["m8_p45"] < 1e-9
    rel = (pool.epsilon_ref_m16_p0 - pool.epsilon_base).abs() / pool.epsilon_base.abs()
    assert change.max_rel_change["m16_p0 (pool)"] == pytest.approx(rel.max(), rel=1e-9)
    assert change.candidates["m16_p0 (pool)"] == len(pool)
    picks = csv("top1_picks").set_index("criterion")
    # every candidate re-scored with 16 edges: the pick of the 16-edge reference (on a pool that
    # holds the 16-edge top 2)
    assert picks.finalists_is_reference.all()
    ranks = csv("rank_changes")
    same = ranks[(ranks.variant == "m8_p45")]
    assert not same.top1_changed.any()
    figures = {a.path for a in client.list_artifacts(run.info.run_id, "figures")}
    assert "figures/epsilon_by_cone.png" in figures

    from reports.build import build_report

    markdown = build_report(tmp_path / "report", experiment.uri)[0].read_text()
    assert "## Friction-cone discretisation and the planner's choice" in markdown
