"""The stages plan() is composed of, one test (or a few) each."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.data.store import DatasetStore
from taskgrasp.models.objects import get_object
from taskgrasp.planning import PlanningInputError, SearchGrid
from taskgrasp.planning.evaluate import Evaluation
from taskgrasp.planning.inputs import load_labels
from taskgrasp.planning.plan import (
    PlanInputs,
    build_evaluator,
    check_request,
    closed_grasps,
    default_grid,
    motion_effort,
    planned_grasps,
    resolve_inputs,
    search,
)
from taskgrasp.sim.contacts import Contacts

REQUEST = dict(planner="thumb_refine", rank=None, arm=None, top_n=5, n_jobs=1, budget=10,
               known_object=False)  # fmt: skip


def _ev(eps, cov, *, rejected=None, fc=True, index=0):
    return Evaluation(np.eye(4), np.zeros(2), np.full(2, index, float), Contacts.empty(),
                      rejected, epsilon=eps, volume=2.0 * eps, coverage=cov, force_closure=fc,
                      index=index, meta={"label": index})  # fmt: skip


def test_check_request_picks_the_default_ranking_and_refuses_before_loading():
    assert check_request("mug", "barrett", "mug_lift_pour", **REQUEST) == "coverage"
    assert check_request("mug", "barrett", None, **REQUEST) == "epsilon"
    assert check_request("mug", "shadow", None, **{**REQUEST, "rank": "coverage"}) == "coverage"
    assert check_request("my_scan", "barrett", None, **{**REQUEST, "known_object": True})
    jaw = {**REQUEST, "planner": "antipodal"}
    assert check_request("mug", "parallel_jaw", None, **jaw, grasp_type="precision") == "epsilon"
    bad = [
        (("mugg", "barrett", None), {}, "object 'mugg' is unknown"),
        (("mug", "gripper", None), {}, "hand 'gripper' is not plannable"),
        (("mug", "parallel_jaw", None), {}, r"\(it has no thumb\); use planner=antipodal"),
        (("mug", "barrett", None), {"planner": "antipodal"}, "it is not a parallel jaw"),
        (("mug", "parallel_jaw", None), {**jaw, "grasp_type": "power"}, "has no palm"),
        (("mug", "parallel_jaw", None), {**jaw, "grasp_type": "large_wrap"}, "has no palm"),
        (("mug", "barrett", None), {"planner": "magic"}, "planner 'magic' is unknown"),
        (("mug", "barrett", None), {"top_n": 0}, ">= 1"),
        (("mug", "barrett", "mug_lift_pour"), {"rank": "serial"}, "needs the motion effort"),
    ]
    for args, changes, message in bad:
        with pytest.raises(PlanningInputError, match=message):
            check_request(*args, **{**REQUEST, **changes})


def test_default_grid_is_five_degrees_for_barrett_and_amplitudes_for_shadow():
    barrett = default_grid("barrett")
    assert len(barrett.pitches()) * len(barrett.flexions()) == 725  # 25 x 29 (dissertation 6.3)
    shadow = default_grid("shadow")
    assert np.allclose(shadow.flexions(), np.arange(21) * 0.1)
    assert np.allclose(shadow.spreads(), np.arange(11) * 0.1)


def test_resolve_inputs_maps_human_types_and_takes_the_hand_force_cap(tmp_path):
    inputs = resolve_inputs("sphere", "barrett", None, "tripod", store=DatasetStore(tmp_path))
    assert inputs.robot_type == "precision_sphere" and inputs.sphere
    assert inputs.f_max == 20.0  # the Barrett hand's cap (MODELS.md)
    assert inputs.hand.name == "barrett_bh8_280" and inputs.hand_name == "barrett"
    assert inputs.obj.name == "sphere" and inputs.task_wrenches is None
    assert inputs.grid == SearchGrid()
    scaled = get_object("mug")
    own = resolve_inputs("mug", "shadow", None, None, store=DatasetStore(tmp_path), obj=scaled,
                         f_max=5.0, grid=SearchGrid(step=0.5))  # fmt: skip
    assert own.obj is scaled and own.f_max == 5.0 and own.grid.step == 0.5
    assert own.robot_type is None and not own.sphere
    with pytest.raises(PlanningInputError, match="grasp type 'fist' is unknown"):
        resolve_inputs("mug", "barrett", None, "fist", store=DatasetStore(tmp_path))


def _inputs(tmp_path, grasp_type="precision") -> PlanInputs:
    return resolve_inputs("sphere", "barrett", None, grasp_type, store=DatasetStore(tmp_path))


def test_build_evaluator_drops_the_type_rule_for_the_unconstrained_planner(tmp_path):
    inputs = _inputs(tmp_path)
    ev = build_evaluator(inputs, "thumb_refine", mu=0.5, m=6)
    assert (ev.grasp_type, ev.mu, ev.m) == ("precision", 0.5, 6)
    assert ev.hand is inputs.hand and ev.obj is inputs.obj
    assert build_evaluator(inputs, "graspit_sa").grasp_type is None


def test_search_spends_the_budget_and_spreads_the_labels(tmp_path):
    inputs = _inputs(tmp_path)
    evals = search(build_evaluator(inputs, "graspit_sa"), inputs, "graspit_sa", budget=7, seed=1)
    assert [e.index for e in evals] == list(range(7))
    refined = search(build_evaluator(inputs, "thumb_refine"), inputs, "thumb_refine",
                     max_labels=2)  # fmt: skip
    n_labels = len(load_labels(inputs.store, "sphere").positions)
    assert n_labels > 2 and {e.meta["label"] for e in refined} == {0, n_labels - 1}
    assert [e.index for e in refined] == list(range(len(refined)))


def test_closed_grasps_keeps_scored_force_closure_in_order():
    evals = [
        _ev(0.1, 0.5, index=0),
        _ev(-0.1, 0.2, fc=False, index=1),
        _ev(0.3, np.nan, rejected="palm_required", index=2),
        _ev(0.2, 0.9, index=3),
    ]
    assert [e.index for e in closed_grasps(evals)] == [0, 3]


def test_motion_effort_without_an_arm_is_nan_and_loads_nothing():
    good = [_ev(0.1, 0.5), _ev(0.2, 0.4)]
    kept, effort = motion_effort(good, None, "mug_lift_pour", None)
    assert kept is good and effort.shape == (2,) and np.isnan(effort).all()
    kept, effort = motion_effort([], None, "mug_lift_pour", "puma560")  # no grasp: no motion
    assert kept == [] and effort.shape == (0,)


def test_planned_grasps_ranks_and_keeps_the_top(tmp_path):
    inputs = _inputs(tmp_path)
    good = [_ev(0.1, 0.5, index=4), _ev(0.3, 0.2, index=7), _ev(0.2, 0.9, index=9)]
    effort = np.array([1.0, 2.0, 3.0])
    by_eps = planned_grasps(good, effort, inputs, None, rank="epsilon", top_n=2)
    assert [(g.rank, g.evaluation, g.epsilon, g.effort) for g in by_eps] == [
        (0, 7, 0.3, 2.0),
        (1, 9, 0.2, 3.0),
    ]
    g = by_eps[0]
    assert (g.hand, g.object, g.grasp_type, g.label, g.volume) == (
        "barrett_bh8_280", "sphere", "precision", 7, 0.6
    )  # fmt: skip
    assert [g.evaluation for g in planned_grasps(good, effort, inputs, "t", rank="coverage",
                                                 top_n=5)] == [9, 4, 7]  # fmt: skip
    assert planned_grasps([], np.zeros(0), inputs, None, rank="epsilon", top_n=3) == []
