"""Task-vs-epsilon and uncertainty experiments (issue #8): their helpers against analytic and
independent answers, and both experiments end to end on tiny settings (temporary stores)."""

from __future__ import annotations

import mlflow
import numpy as np
import pandas as pd
import pytest

from taskgrasp.models.objects import get_object
from taskgrasp.planning.robustness import scaled_object, tangent_basis, thumb_shift


@pytest.mark.parametrize("name", ["sphere", "box", "cylinder", "torus", "cone"])
def test_scaling_an_object_scales_volume_mass_inertia_and_length(name):
    obj, s = get_object(name), 1.07
    big = scaled_object(obj, s)
    assert big.volume == pytest.approx(s**3 * obj.volume, rel=1e-9)
    assert big.mass == pytest.approx(s**3 * obj.mass, rel=1e-9)
    assert big.density == pytest.approx(obj.density, rel=1e-9)
    np.testing.assert_allclose(big.inertia, s**5 * obj.inertia, rtol=1e-7, atol=1e-12)
    assert big.characteristic_length == pytest.approx(s * obj.characteristic_length, rel=1e-9)
    np.testing.assert_allclose(big.mesh.vertices, s * obj.mesh.vertices, atol=1e-9)
    np.testing.assert_allclose(big.dimensions, s * obj.dimensions, rtol=1e-9)
    assert len(big.parts) == len(obj.parts)


def test_bad_scale_is_a_clear_error():
    from taskgrasp.planning import PlanningInputError

    with pytest.raises(PlanningInputError, match="scale > 0"):
        scaled_object(get_object("sphere"), -1.0)


def test_thumb_shift_moves_the_wrist_along_the_tangent_plane():
    T = np.eye(4)
    T[:3, 3] = (0.1, 0.2, 0.3)
    n, d = np.array([0.0, 0.0, 2.0]), np.array([1.0, 0.0, 0.5])  # d not tangent: projected
    t1, t2 = tangent_basis(n, d)
    np.testing.assert_allclose(t1, [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(t2, [0, 1, 0], atol=1e-12)
    for angle in np.linspace(0, 2 * np.pi, 7):
        moved = thumb_shift(T, n, d, 0.004, angle)
        delta = moved[:3, 3] - T[:3, 3]
        assert np.linalg.norm(delta) == pytest.approx(0.004, rel=1e-12)
        assert abs(delta @ n) < 1e-15
        np.testing.assert_array_equal(moved[:3, :3], T[:3, :3])
    np.testing.assert_array_equal(thumb_shift(T, n, d, 0.0, 1.3), T)


@pytest.fixture(scope="module")
def sphere_grasp(tmp_path_factory):
    """The best precision grasp of the sphere on two labels (labels built in a temp store)."""
    from taskgrasp.data.store import DatasetStore
    from taskgrasp.planning import SearchGrid, plan
    from taskgrasp.planning.inputs import load_labels

    store = DatasetStore(tmp_path_factory.mktemp("store"))
    _tiny_labels(store, ["sphere"])
    grid = SearchGrid(step=np.deg2rad(15.0))
    r = plan("sphere", grasp_type="precision", rank="epsilon", max_labels=2, top_n=1,
             grid=grid, store=store)  # fmt: skip
    return r.grasps[0], load_labels(store, "sphere")


def test_zero_perturbation_reproduces_the_planned_epsilon_exactly(sphere_grasp):
    from taskgrasp.models.hands import HANDS
    from taskgrasp.planning.robustness import reclose

    g, labels = sphere_grasp
    hand, obj = HANDS["barrett"](), get_object("sphere")
    n, d = labels.normals[g.label], g.meta["sign"] * labels.directions[g.label]
    rc = reclose(hand, obj, thumb_shift(g.T_object_wrist, n, d, 0.0, 0.7), g.q_start, retreat=n)
    assert rc.backoff == 0.0 and rc.force_closure
    assert rc.epsilon == g.epsilon and rc.evaluation.volume == g.volume


def test_a_larger_sphere_is_re_closed_after_backing_off(sphere_grasp):
    from taskgrasp.models.hands import HANDS
    from taskgrasp.planning.robustness import reclose, start_gap
    from taskgrasp.sim.autograsp import CONTACT_TOL

    g, labels = sphere_grasp
    hand, big = HANDS["barrett"](), scaled_object(get_object("sphere"), 1.05)
    n = labels.normals[g.label]
    assert start_gap(hand, big, g.T_object_wrist, g.q_start) < -CONTACT_TOL  # overlaps
    rc = reclose(hand, big, g.T_object_wrist, g.q_start, retreat=n, max_backoff=0.02)
    assert 0 < rc.backoff <= 0.02
    T = g.T_object_wrist.copy()
    T[:3, 3] += rc.backoff * n / np.linalg.norm(n)
    assert start_gap(hand, big, T, g.q_start) >= -CONTACT_TOL  # freed where it stopped
    assert rc.evaluation.rejected != "initial_collision"


def test_selection_sweeps_follow_the_serial_and_weighted_rules():
    from experiments.task_vs_epsilon import change_points, threshold_sweep, weight_sweep

    # Fig. 28's hammer shape: G1 covers most but costs most, G2 unreachable, G3 cheap
    q_w = np.array([0.8, 0.7, 0.5, 0.2])
    q_e = np.array([9.0, np.nan, 4.0, 6.0])
    sweep = threshold_sweep(q_w, q_e, np.arange(0.0, 1.0001, 0.05))
    chosen = dict(zip(sweep.threshold.round(2), sweep.chosen, strict=True))
    assert chosen[0.0] == chosen[0.2] == chosen[0.5] == 2  # least effort among the covered
    assert chosen[0.55] == chosen[0.8] == 0  # only G1 passes (G2 is unreachable)
    assert chosen[0.85] == -1
    assert change_points(sweep) == [(0.55, 2, 0), (0.85, 0, -1)]
    ws = weight_sweep(q_w, q_e, [0.0, 1.0])
    assert list(ws.chosen) == [2, 0]  # effort only -> cheapest; coverage only -> G1


def test_spread_candidates_span_the_coverage_order():
    from experiments.task_vs_epsilon import best_pair, spread_candidates
    from taskgrasp.planning import Evaluation

    def ev(cov, eps):
        return Evaluation(np.eye(4), np.zeros(1), np.zeros(1), None, None, epsilon=eps,
                          coverage=cov, force_closure=True)  # fmt: skip

    good = [ev(0.2, 0.5), ev(0.9, 0.1), ev(0.5, 0.3), ev(0.9, 0.2), ev(0.0, 0.4)]
    assert best_pair(good) == (3, 0)  # coverage tie broken by epsilon; epsilon alone
    assert spread_candidates(good, 3) == [3, 2, 4]  # best, middle, worst by coverage
    assert spread_candidates(good, 10) == [3, 1, 2, 0, 4]


def test_ridge_stats_tell_a_ridge_from_a_peak():
    from experiments.uncertainty import ridge_stats

    flex = np.array([0.0, 10.0, 20.0, 30.0])
    ridge = np.array([[0.3, 0.1, 0, 0], [0.1, 0.3, 0.1, 0], [0, 0.1, 0.3, 0.1], [0, 0, 0.1, 0.3]])
    assert ridge_stats(ridge, flex) == dict(best=0.3, ridge_rows=4, ridge_flexion_range_deg=30.0)
    peak = np.full((4, 4), np.nan)
    peak[1, 2] = 0.3
    assert ridge_stats(peak, flex) == dict(best=0.3, ridge_rows=1, ridge_flexion_range_deg=0.0)


def _tiny_labels(store, objects):
    """Thumb labels of a few objects only (the full recipe labels every library object)."""
    from taskgrasp.data.manifest import Provenance
    from taskgrasp.models.objects import thumb_placements_table
    from taskgrasp.planning.inputs import default_ref

    params = {"objects": objects}
    table = thumb_placements_table(params, np.random.default_rng(0))
    prov = Provenance("thumb_labels", "synthetic", config=params, seed=0)
    version = default_ref("thumb_placements").split("@")[1]
    store.write("thumb_placements", version, table, kind="thumb_placements", provenance=prov)


def _tiny_task_store(store, tasks):
    from taskgrasp.data.manifest import Provenance
    from taskgrasp.planning.inputs import default_ref
    from taskgrasp.tasks.datasets import tms_dataset, twc_dataset

    params = {"tasks": tasks, "demonstrators": 1, "trials": 1, "dt": 0.001}
    for name, build in (("twc", twc_dataset), ("tms", tms_dataset)):
        table = build(params, np.random.default_rng(5))  # same seed: the same trials
        prov = Provenance(f"simulated_{name}", "simulated", config=params, seed=5)
        store.write(name, default_ref(name).split("@")[1], table, kind=name, provenance=prov)


def _tables(experiment, name):
    (run,) = mlflow.search_runs(experiment_names=[name], output_format="list")
    client = mlflow.MlflowClient(experiment.uri)
    return run, client, {a.path for a in client.list_artifacts(run.info.run_id, "tables")}


def _csv(client, run, path):
    return pd.read_csv(client.download_artifacts(run.info.run_id, path))


@pytest.mark.slow
def test_task_vs_epsilon_and_uncertainty_run_end_to_end(experiment, tmp_path):
    _tiny_labels(experiment.store, ["light_bulb", "sphere"])
    _tiny_task_store(experiment.store, ["bulb_screwing"])
    proc = experiment(
        "task_vs_epsilon", "run_tasks=[bulb_screwing,knife_cutting]",
        "tasks.bulb_screwing.grasp_types=[precision]", "planner.max_labels=2",
        "planner.step_deg=15", "selection.tasks=[bulb_screwing]", "selection.candidates=2",
    )  # fmt: skip
    assert "knife_cutting: not in twc@" in proc.stdout and "SIMULATED" in proc.stdout
    run, client, tables = _tables(experiment, "task_vs_epsilon")
    assert run.data.tags["taskgrasp.data_source"] == "simulated"
    assert {"tables/q_vs_epsilon.csv", "tables/serial_threshold_sweep.csv",
            "tables/dissertation.csv", "tables/notes.csv"} <= tables  # fmt: skip
    t = _csv(client, run, "tables/q_vs_epsilon.csv").set_index("grasp")
    # each pick is the best by its own criterion, from the same candidates
    assert t.q_k0["Q-best"] >= t.q_k0["epsilon-best"]
    assert t.epsilon["epsilon-best"] >= t.epsilon["Q-best"]
    # Q(k0) (gauges) = the fraction inside k0 x GWS (facet test), up to boundary tolerance
    assert (np.abs(t.covered / t.wrenches - t.q_k0) <= 0.01).all()
    assert (t.k_min >= 0).all() and (t.dissertation_k == 4.6).all()
    figures = {a.path for a in client.list_artifacts(run.info.run_id, "figures")}
    assert {"figures/coverage_curves_pairs.png", "figures/force_coverage.png",
            "figures/force_motion_selection.png"} <= figures  # fmt: skip

    proc = experiment(
        "uncertainty", "objects=[sphere]", "planner.max_labels=2", "planner.step_deg=15",
        "size.errors=[0.0,0.05]", "size.signs=[1]", "thumb.errors_mm=[0,5]",
        "thumb.directions=2", "surface.step_deg=15",
    )  # fmt: skip
    assert "SIMULATED" in proc.stdout
    run, client, tables = _tables(experiment, "uncertainty")
    m = run.data.metrics
    assert m["objects"] == 1 and m["zero_error_max_abs_diff"] == 0.0
    assert m["surface_cells"] == 5 * 7  # pitch -60..0 and flexion 0..90 at 15 degrees
    size = _csv(client, run, "tables/size_errors.csv")
    thumb = _csv(client, run, "tables/thumb_errors.csv")
    assert list(size.scale) == [1.0, 1.05] and len(thumb) == 1 + 2
    planned = _csv(client, run, "tables/planned_grasps.csv")
    assert thumb.epsilon.iloc[0] == planned.epsilon.iloc[0]  # 0 mm = the planned grasp
    surface = _csv(client, run, "tables/quality_surface.csv")
    assert len(surface) == 35 and surface.epsilon.max() == pytest.approx(m["surface_best"])

    from reports.build import build_report

    markdown = build_report(tmp_path / "report", experiment.uri)[0].read_text()
    assert "## Task coverage vs epsilon as the grasp criterion" in markdown
    assert "## Robustness of planned precision grasps to perception errors" in markdown
    assert "| bulb_screwing" in markdown and "| sphere" in markdown


@pytest.mark.slow
def test_task_vs_epsilon_plans_tasks_in_parallel_with_the_serial_result(experiment):
    _tiny_labels(experiment.store, ["light_bulb", "computer_mouse"])
    _tiny_task_store(experiment.store, ["bulb_screwing", "mouse_sliding"])
    tables = []
    for workers in (1, 2):
        experiment(
            "task_vs_epsilon", "run_tasks=[bulb_screwing,mouse_sliding]",
            "planner.max_labels=2", "planner.step_deg=15", "selection.tasks=[]",
            f"planner.workers={workers}",
        )  # fmt: skip
        runs = mlflow.search_runs(experiment_names=["task_vs_epsilon"], output_format="list")
        client = mlflow.MlflowClient(experiment.uri)
        newest = max(runs, key=lambda r: r.info.start_time)
        tables.append(_csv(client, newest, "tables/q_vs_epsilon.csv"))
    serial, parallel = tables
    assert set(serial.task) == {"bulb_screwing", "mouse_sliding"}
    pd.testing.assert_frame_equal(serial, parallel)
