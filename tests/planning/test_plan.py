"""plan(), ranking, the grasps dataset and the ``taskgrasp plan`` command."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.cli import main
from taskgrasp.data.store import DatasetStore
from taskgrasp.models.objects import UnknownObjectError, get_object
from taskgrasp.planning import PlanningInputError, plan
from taskgrasp.planning.dataset import save_grasps
from taskgrasp.planning.evaluate import Evaluation, TaskWrenches
from taskgrasp.planning.select import rank
from taskgrasp.sim.contacts import Contacts
from taskgrasp.tasks.mapping import TaskToolMismatchError


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    return DatasetStore(tmp_path_factory.mktemp("store"))


@pytest.fixture(scope="module")
def sphere_plan(store):
    return plan("sphere", "barrett", None, "precision", planner="thumb_refine", max_labels=4,
                store=store)  # fmt: skip


def _ev(eps, cov):
    return Evaluation(np.eye(4), np.zeros(2), np.zeros(2), Contacts.empty(), None, epsilon=eps,
                      volume=1.0, coverage=cov, force_closure=True)  # fmt: skip


def test_rankings_order_as_documented():
    g = [_ev(0.3, 0.5), _ev(0.1, 0.9), _ev(0.2, 0.9), _ev(0.4, np.nan)]
    assert rank(g[:3], "epsilon") == [0, 2, 1]
    assert rank(g[:3], "coverage") == [2, 1, 0]  # coverage, then epsilon breaks the tie
    g[1].k_min, g[2].k_min = 4.0, 6.0  # equal coverage: the smaller k_min (eq. 4.7) wins
    assert rank(g[:3], "coverage") == [1, 2, 0]
    g[1].k_min = g[2].k_min = np.nan
    effort = np.array([5.0, 9.0, np.nan])
    # serial (threshold 0.8): grasps 1 and 2 pass, only 1 is reachable -> 1 first
    assert rank(g[:3], "serial", effort=effort, threshold=0.8)[0] == 1
    # weighted, all weight on effort: the least effort (grasp 0) first, unreachable last
    assert rank(g[:3], "weighted", effort=effort, weight=0.0)[:2] == [0, 1]
    with pytest.raises(PlanningInputError, match="needs a task"):
        rank([g[3]], "coverage")
    with pytest.raises(PlanningInputError, match="expected one of"):
        rank(g, "best")


def test_task_wrenches_negate_scale_torque_and_cap_k0():
    w = np.array([[30.0, 0, 0, 0, 0, 0.6], [0, 3.0, 0, 0.3, 0, 0]])
    t = TaskWrenches.from_twc("t", w, 0.1, f_max=20.0, source="simulated")
    # the grasp must supply the opposite of the environment's wrench on the tool
    np.testing.assert_allclose(t.required[:, :3], -w[:, :3])
    np.testing.assert_allclose(t.required[:, 3:], -w[:, 3:] / 0.1)
    assert t.k0 == 20.0  # min(max ||f|| = 30, f_max = 20), eq. 4.10
    with pytest.raises(PlanningInputError, match="NaN"):
        TaskWrenches.from_twc("t", [[np.nan] * 6], 0.1, f_max=20.0, source="simulated")


def test_plan_returns_ranked_force_closure_grasps(sphere_plan):
    r = sphere_plan
    assert r.grasps and all(g.force_closure and not g.palm_contact for g in r.grasps)
    eps = [g.epsilon for g in r.grasps]
    assert eps == sorted(eps, reverse=True)
    assert r.grasps[0].epsilon == max(e.epsilon for e in r.evaluations if e.scored)
    assert r.evaluations_to_best == r.grasps[0].evaluation + 1 <= r.n_evaluations
    assert sum(r.rejections().values()) == r.n_evaluations
    assert len(r.table()) == len(r.grasps)


def test_grasps_dataset_round_trip_and_next_version(store, sphere_plan):
    m0 = save_grasps(store, sphere_plan)
    m1 = save_grasps(store, sphere_plan)
    assert (str(m0.version), str(m1.version)) == ("1.1.0", "1.1.1")
    assert m0.provenance.source == "simulated"
    t = store.load("grasps@1.1.0")
    g = sphere_plan.grasps[0]
    np.testing.assert_array_equal(
        np.asarray(t["T_object_wrist"][0].as_py()).reshape(4, 4), g.T_object_wrist
    )
    assert t["evaluations"][0].as_py() == sphere_plan.n_evaluations
    assert len(t["contact_points"][0].as_py()) == len(g.contacts)


def test_plan_rejects_bad_names(store):
    with pytest.raises(UnknownObjectError, match="library: banana"):
        plan("mugg", store=store)
    with pytest.raises(PlanningInputError, match="hands: barrett, shadow"):
        plan("mug", "robotiq", store=store)
    with pytest.raises(PlanningInputError, match="planners"):
        plan("mug", planner="magic", store=store)
    with pytest.raises(PlanningInputError, match="human types"):
        plan("mug", grasp_type="big_wrap", store=store)
    with pytest.raises(PlanningInputError, match="rank=serial needs a task"):
        plan("mug", rank="serial", store=store)  # refused before any search
    with pytest.raises(PlanningInputError, match="needs the motion effort"):
        plan("mug", task="mug_lift_pour", rank="serial", store=store)


@pytest.mark.parametrize(
    "pairs, message",
    [
        (["object=mugg"], "library: banana"),
        (["object=mug", "hand=robo"], "hands: barrett, shadow"),
        (["object=mug", "colour=red"], "unknown key 'colour'"),
        (["mug"], "expected key=value"),
        (["object=mug", "finalist_m=abc"], "finalist_m expects int; found 'abc'"),
        (["object=mug", "max_labels=2.5"], "max_labels expects int; found 2.5"),
        (["object=mug", "mu=high"], "mu expects float; found 'high'"),
    ],
)
def test_plan_command_fails_in_one_line(store, capsys, pairs, message):
    code = main(["--root", str(store.root), "plan", *pairs])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert err.startswith("taskgrasp: error:") and message in err


def test_plan_command_prints_renders_and_saves(store, tmp_path, capsys):
    args = ["object=sphere", "grasp_type=precision", "planner=thumb_refine", "max_labels=2",
            f"out={tmp_path}", "render=1"]  # fmt: skip
    code = main(["--root", str(store.root), "plan", *args])
    out = capsys.readouterr().out
    assert code == 0
    assert "ranked by epsilon" in out and "SIMULATED" in out
    assert (tmp_path / "grasp_0.png").stat().st_size > 1000
    assert "<html" in (tmp_path / "grasp_0.html").read_text()[:500].lower()
    assert "saved grasps@" in out


@pytest.fixture(scope="module")
def task_store(tmp_path_factory):
    """A store with a one-trial simulated twc of the mouse task (the recipe's version)."""
    from taskgrasp.data.manifest import Provenance
    from taskgrasp.planning.inputs import default_ref
    from taskgrasp.tasks.datasets import twc_dataset

    store = DatasetStore(tmp_path_factory.mktemp("task_store"))
    params = {"tasks": ["mouse_sliding"], "demonstrators": 1, "trials": 1}
    table = twc_dataset(params, np.random.default_rng(0))
    version = default_ref("twc").split("@")[1]
    prov = Provenance("simulated_twc", "simulated", config=params, seed=0)
    store.write("twc", version, table, kind="twc", provenance=prov)
    return store


def test_plan_with_a_task_scores_coverage_and_names_bad_tasks(task_store, capsys):
    from taskgrasp.wrench import coverage_curve

    r = plan("computer_mouse", "barrett", "mouse_sliding", "precision", max_labels=3,
             store=task_store)  # fmt: skip
    assert r.rank == "coverage" and r.grasps
    g = r.grasps[0]
    length = get_object("computer_mouse").characteristic_length
    gws = g.contacts.wrench_space(length, mu=0.9, m=8, check_inward=False)
    task = r.task_wrenches
    assert g.coverage == pytest.approx(coverage_curve(gws, task.required)(task.k0))
    covs = [x.coverage for x in r.grasps]
    assert covs == sorted(covs, reverse=True)
    with pytest.raises(TaskToolMismatchError, match="task_from=computer_mouse"):
        plan("mug", task="mouse_sliding", store=task_store)
    code = main(["--root", str(task_store.root), "plan", "object=mug", "task=pour"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "task 'pour' is unknown" in err and "mouse_sliding" in err


def test_plan_ranks_finalists_with_a_finer_cone_when_asked(store, sphere_plan):
    r = plan("sphere", "barrett", None, "precision", planner="thumb_refine", max_labels=4,
             store=store, finalist_m=16, finalist_top=6)  # fmt: skip
    assert r.config["finalist_m"] == 16
    assert [e.index for e in r.evaluations] == [e.index for e in sphere_plan.evaluations]
    length = get_object("sphere").characteristic_length
    for g in r.grasps:
        assert g.meta["cone"]["m"] == 16
        gws = g.contacts.wrench_space(length, mu=0.9, m=16, check_inward=False)
        assert g.epsilon == pytest.approx(gws.epsilon, rel=1e-12)
    eps = [g.epsilon for g in r.grasps]
    assert eps == sorted(eps, reverse=True)
