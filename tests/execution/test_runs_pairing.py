"""Paired seeds, the same grasp, the zero-wrench control, the force budget, post-hoc slip
tolerances and Table 5's no-grasp rows (taskgrasp.execution.runs and the two experiments)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from taskgrasp.execution.executor import TaskDisturbance
from taskgrasp.execution.runs import (
    Unit,
    arm_grasps,
    budget_tip_force,
    calibrated_tip_force,
    distinct_grasps,
    judged,
    pair_grasps,
    rethreshold,
    unit_seed,
    zero_wrench,
)


@dataclass(frozen=True, eq=False)
class G:
    """The fields of a PlannedGrasp the pairing reads."""

    evaluation: int
    x: float = 0.0
    T_object_wrist: np.ndarray = field(default=None)
    q: np.ndarray = field(default=None)

    def __post_init__(self):
        T = np.eye(4)
        T[0, 3] = self.x
        object.__setattr__(self, "T_object_wrist", T)
        object.__setattr__(self, "q", np.full(8, self.x))


def _dist(name: str, n: int = 5, push: float = 1.0) -> TaskDisturbance:
    T = np.repeat(np.eye(4)[None], n, 0)
    T[:, 0, 3] = np.linspace(0.0, 0.05, n)  # the wrist moves 5 cm along x
    w = np.tile([push, 0.0, 0.0, 0.0, 0.0, 0.01], (n, 1))
    return TaskDisturbance(name, (np.arange(n) + 1) * 0.1, w, T)


# ---------------------------------------------------------------------------- grasps
def test_distinct_grasps_drop_repeated_evaluations_and_identical_candidates():
    gs = [G(3, 0.1), G(3, 0.1), G(7, 0.1), G(9, 0.2), G(11, 0.3)]
    assert [g.evaluation for g in distinct_grasps(gs)] == [3, 9, 11]
    assert [g.evaluation for g in distinct_grasps(gs, 2)] == [3, 9]


def test_a_grasp_in_both_arms_is_the_same_grasp_and_never_paired():
    planned = {"coverage": [G(5, 0.1), G(8, 0.2), G(2, 0.3)],
               "epsilon": [G(8, 0.2), G(4, 0.4), G(6, 0.5)]}  # fmt: skip
    es = arm_grasps(planned, 3)
    by = {e["evaluation"]: e for e in es}
    assert sorted(by) == [2, 4, 5, 6, 8]
    assert by[8]["shared"] and (by[8]["rank_task"], by[8]["rank_epsilon"]) == (1, 0)
    assert not any(by[k]["shared"] for k in (2, 4, 5, 6))
    pairs = pair_grasps(es)
    assert [(a["evaluation"], b["evaluation"]) for a, b in pairs] == [(5, 4), (2, 6)]
    # a grasp that does not hold leaves its arm: the next one moves up
    pairs = pair_grasps(es, {5: False})
    assert [(a["evaluation"], b["evaluation"]) for a, b in pairs] == [(2, 4)]


def test_coinciding_best_grasps_leave_nothing_to_compare():
    planned = {"coverage": [G(1)], "epsilon": [G(1)]}
    es = arm_grasps(planned, 3)
    assert len(es) == 1 and es[0]["shared"] and pair_grasps(es) == []


# ---------------------------------------------------------------------------- pairing
def _cfg(**over):
    base = {
        "hand": "barrett",
        "seed": 4,
        "seeds": 6,
        "skip_not_holding": True,
        "budget": {"k_scale": 1.0},
        "render": {"size": [8, 8], "frames": 0},
        "sensitivity": {"grasps": 1, "seeds": 3, "pose_scale": [0.0, 1.0], "mu": [], "k_scale": []},
        "per_arm": 2,
    }
    base.update(over)  # fmt: skip
    return OmegaConf.create(base)


def test_every_grasp_and_condition_of_a_task_gets_the_same_draws_per_seed():
    from experiments.task_execution import _task_units, _variants

    planned = {"coverage": [G(5, 0.1), G(8, 0.2)], "epsilon": [G(8, 0.2), G(4, 0.4)]}
    plans = _variants(_cfg(), [{"task": "mouse_sliding", "plan": "main", "mu": 0.9, "k0": 1.5,
                                **planned}])  # fmt: skip
    holds = {("mouse_sliding", "main", k): True for k in (5, 8, 4)}
    dists = {"mouse_sliding": [_dist("d0"), _dist("d1", push=2.0)]}
    pert = {"position": 0.01, "angle_deg": 3.0}
    units = _task_units(_cfg(), plans, {"mouse_sliding": "computer_mouse"}, {}, pert, dists,
                        holds)  # fmt: skip
    main = [u for u in units if u.meta["condition"] in ("wrench", "zero_wrench")]
    assert {u.meta["grasp"] for u in main} == {4, 5, 8}
    assert {u.meta["arm"] for u in main if u.meta["grasp"] == 8} == {"same grasp"}
    assert all(u.trials == 6 for u in main)
    for i in range(6):
        errs = [u.draw(i).T_error for u in main]
        assert all(np.array_equal(errs[0], e) for e in errs[1:])
        names = {u.disturbance(i).name.removesuffix("/zero-wrench") for u in main}
        assert names == {f"d{i % 2}"}
    assert not np.array_equal(main[0].draw(0).T_error, main[0].draw(1).T_error)
    # the force budget: k0 / 3 fingers, the same for both arms
    assert [u.params["tip_force"] for u in units] == pytest.approx([0.5] * len(units))
    assert {u.params["friction"] for u in units} == {0.9}
    # the pose sensitivity: the top pair only, the error scaled, the same seeds
    pose0 = [u for u in units if u.meta["condition"] == "pose_x0"]
    assert sorted(u.meta["grasp"] for u in pose0) == [4, 5]
    assert all(u.draw(0).position_error == 0.0 and u.trials == 3 for u in pose0)


def test_a_grasp_that_does_not_hold_is_not_executed():
    from experiments.task_execution import _task_units, _variants

    planned = {"coverage": [G(5, 0.1)], "epsilon": [G(4, 0.4)]}
    cfg = _cfg(sensitivity={"grasps": 1, "seeds": 3, "pose_scale": [1.0], "mu": [],
                            "k_scale": [1.0, 4.0]})  # fmt: skip
    plans = _variants(cfg, [{"task": "t", "plan": "main", "mu": 0.9, "k0": 3.0, **planned}])
    assert [(p["plan"], p["tip_force"]) for p in plans] == [("main", 1.0), ("k x4", 4.0)]
    holds = {("t", "main", 5): False, ("t", "main", 4): True, ("t", "k x4", 5): True,
             ("t", "k x4", 4): True}  # fmt: skip
    pert = {"position": 0.01, "angle_deg": 3.0}
    units = _task_units(cfg, plans, {"t": "cylinder"}, {}, pert, {"t": [_dist("d0")]}, holds)
    assert {u.meta["grasp"] for u in units if u.meta["plan"] == "main"} == {4}
    # at the larger budget both hold: the pair runs with and without the wrench, 4 N a finger
    k4 = [u for u in units if u.meta["plan"] == "k x4"]
    assert sorted((u.meta["grasp"], u.meta["condition"]) for u in k4) == [
        (4, "wrench"),
        (4, "zero_wrench"),
        (5, "wrench"),
        (5, "zero_wrench"),
    ]
    assert {u.params["tip_force"] for u in k4} == {4.0}


def test_unit_seeds_differ_between_tasks():
    a = Unit("a", "barrett", "cylinder", None, 1, unit_seed(0, "mouse_sliding"), perturbation={})
    b = Unit("b", "barrett", "cylinder", None, 1, unit_seed(0, "plug_insertion"), perturbation={})
    assert not np.array_equal(a.draw(0).T_error, b.draw(0).T_error)
    none = Unit("n", "barrett", "cylinder", None, 1, [0], perturbation=None)
    assert np.array_equal(none.draw(3).T_error, np.eye(4))


# ---------------------------------------------------------------------------- controls
def test_zero_wrench_control_keeps_times_and_motion_and_zeroes_the_wrench():
    d = _dist("mouse/d00/0", push=3.0)
    z = zero_wrench(d)
    assert z.name == "mouse/d00/0/zero-wrench"
    assert np.array_equal(z.times, d.times) and np.array_equal(z.T_task_tool, d.T_task_tool)
    assert z.wrench.shape == d.wrench.shape and not z.wrench.any()
    assert d.wrench[:, 0].min() == 3.0  # the original is untouched


@pytest.mark.slow
def test_zero_wrench_control_removes_a_wrench_that_pulls_the_grasp_apart():
    """A held power wrap (flexion axes along the cylinder axis, as in
    test_executor_wrench.py): a 150 N pull along the cylinder axis (replayed at its COM while
    the wrist moves) exceeds its friction capacity (about 0.9 x 150 N of squeeze at the
    default 20 N per fingertip) and pulls it out of the hand; its zero-wrench control, same
    motion, holds."""
    from taskgrasp.execution.executor import ExecutionParams, Executor
    from taskgrasp.models.hands import HANDS
    from taskgrasp.models.objects import get_object
    from taskgrasp.sim import approach, autograsp, wrist_from_palm

    barrett, cyl = HANDS["barrett"](), get_object("cylinder")
    T_palm = np.eye(4)
    T_palm[:3, :3] = np.column_stack([(1, 0, 0), (0, 0, 1), (0, -1, 0)])
    T_palm[:3, 3] = (0, 0.15, 0)
    q0 = barrett.zero()
    g = autograsp(barrett, cyl, approach(barrett, cyl, wrist_from_palm(barrett, T_palm, q0), q0),
                  q0).raise_for_failure()  # fmt: skip
    n = 50
    T = np.repeat(np.eye(4)[None], n, 0)
    T[:, 2, 3] = np.linspace(0.0, 0.03, n)  # the wrist rises 3 cm
    pull = TaskDisturbance("pull", (np.arange(n) + 1) * 0.02,
                           np.tile([150.0, 0, 0, 0, 0, 0], (n, 1)), T)  # fmt: skip
    with Executor(barrett, ExecutionParams(hold_time=0.3)) as ex:
        r_pull = ex.execute(cyl, g, support="none", disturbance=pull)
        r_zero = ex.execute(cyl, g, support="none", disturbance=zero_wrench(pull))
    assert r_zero.success, r_zero.message
    assert r_zero.phase_trace[-1] == "task" and r_zero.times[-1] >= 0.3 + 0.8 + 0.9
    assert not r_pull.success and r_pull.phase == "task", r_pull.message


def test_budget_is_k_over_the_fingers():
    assert budget_tip_force(3.0) == pytest.approx(1.0)
    assert budget_tip_force(3.0, k_scale=2.0) == pytest.approx(2.0)
    with pytest.raises(ValueError, match="positive"):
        budget_tip_force(0.0)


# ---------------------------------------------------------------------------- slip
def test_rethreshold_only_ever_fails_more_at_a_tighter_tolerance():
    ok = rethreshold([True, True, True, False, False], [5.0, 12.0, 25.0, 5.0, np.nan],
                     [1.0, 1.0, 1.0, 1.0, np.nan], 20.0, 15.0)  # fmt: skip
    assert ok.tolist() == [True, True, False, False, False]
    ok = rethreshold([True, True], [5.0, 5.0], [9.0, 16.0], 20.0, 15.0)
    assert ok.tolist() == [True, False]


def test_judged_relabels_a_slip_past_the_tolerance():
    t = pd.DataFrame(
        {
            "success_recorded": [True, True, False],
            "max_slip_mm": [5.0, 25.0, 1.0],
            "failure_recorded": ["", "", "unreachable"],
            "max_slip_deg": [1.0] * 3,
        }
    )
    j = judged(t, 20.0, 15.0)
    assert j.success.tolist() == [True, False, False]
    assert j.failure.tolist() == ["", "slip", "unreachable"]


# ---------------------------------------------------------------------------- Table 5
def test_table5_keeps_objects_without_a_grasp_and_does_not_count_unreachable():
    from experiments.lift_success import _overall, _summary

    plans = pd.DataFrame([
        {"object": "cup", "grasp_type": "power", "outcome": "executed", "holds": True,
         "note": np.nan},
        {"object": "frying_pan", "grasp_type": "power", "outcome": "no grasp", "holds": np.nan,
         "note": "the planner returned no force-closure grasp"},
        {"object": "spoon", "grasp_type": "lateral_pinch", "outcome": "does not hold",
         "holds": False, "note": np.nan},
    ])  # fmt: skip
    trials = pd.DataFrame({
        "object": ["cup"] * 4 + ["spoon"] * 2, "grasp_type": ["power"] * 4 + ["lateral_pinch"] * 2,
        "success": [True, True, False, False, False, True],
        "failure": ["", "", "slip", "unreachable", "drop", ""],
        "final_slip_mm": [1.0, 3.0, 30.0, np.nan, 40.0, 2.0],
    })  # fmt: skip
    s = _summary(trials, plans).set_index("object")
    assert list(s.index) == ["cup", "frying_pan", "spoon"]
    assert s.loc["frying_pan", "outcome"] == "no grasp" and s.loc["frying_pan", "trials"] == 0
    assert s.loc["frying_pan", "dissertation_real"] == 0.9
    cup = s.loc["cup"]
    assert (cup.trials, cup.successes, cup.unreachable) == (3, 2, 1)
    assert cup.success_sim == pytest.approx(2 / 3)
    assert cup.ci_lo <= cup.success_sim <= cup.ci_hi
    o = _overall(trials, plans, n_trials=4).set_index("grasps")
    assert o.loc["overall (holding grasps)", "trials"] == 3
    assert o.loc["overall (every executed grasp)", "successes"] == 3
    # frying pan: 4 trials that never happened count as failures in the last row only
    last = o.loc["overall (objects without an executable grasp = failures)"]
    assert (last.trials, last.successes) == (5 + 4, 3)


def test_each_grasp_gets_the_tip_force_whose_squeeze_is_the_budget():
    """k_budget = k_scale x max(k0, m g); a grasp that squeezed S N at 20 N per fingertip
    gets k_budget x 20 / S (the squeeze is linear in the fingertip force); a budget variant
    reuses its search's calibration; a grasp whose calibration hold measured no squeeze keeps
    the uncalibrated k_budget / 3."""
    from experiments.task_execution import _calibrate, _grasp_params, _variants

    assert calibrated_tip_force(6.0, 120.0) == pytest.approx(1.0)
    assert np.isnan(calibrated_tip_force(6.0, 0.0))
    planned = {"coverage": [G(5, 0.1)], "epsilon": [G(4, 0.4)]}
    cfg = _cfg(sensitivity={"grasps": 1, "seeds": 3, "pose_scale": [1.0], "mu": [],
                            "k_scale": [1.0, 4.0]})  # fmt: skip
    plans = _variants(cfg, [{"task": "t", "plan": "main", "mu": 0.9, "k0": 0.72,
                             "weight_N": 0.98, **planned}])  # fmt: skip
    assert [p["k_budget"] for p in plans] == pytest.approx([0.98, 4 * 0.98])
    rows = {("t", "main", 5): {"squeeze_N": 98.0}, ("t", "main", 4): {"squeeze_N": float("nan")}}
    _calibrate(plans, rows)
    main, k4 = plans
    g5, g4 = ({"evaluation": 5}, {"evaluation": 4})
    assert _grasp_params({}, main, g5)["tip_force"] == pytest.approx(0.98 * 20 / 98.0)
    assert _grasp_params({}, k4, g5)["tip_force"] == pytest.approx(4 * 0.98 * 20 / 98.0)
    assert _grasp_params({}, main, g4)["tip_force"] == pytest.approx(0.98 / 3)
    assert _grasp_params({}, main, g5)["friction"] == 0.9


def test_execution_params_are_checked_before_planning():
    from taskgrasp.execution.executor import ExecutionInputError
    from taskgrasp.execution.runs import check_execution_params

    p = check_execution_params({"pos_tol": 0.03, "angle_tol_deg": 20.0}, [(20, 15), (30, 20)])
    assert p.pos_tol == 0.03
    with pytest.raises(ExecutionInputError, match="Use mu="):
        check_execution_params({"friction": 0.5}, [])
    with pytest.raises(ExecutionInputError, match="looser than the recording tolerance"):
        check_execution_params({"pos_tol": 0.02}, [(30, 10)])
    with pytest.raises(ExecutionInputError, match="pos_tol"):
        check_execution_params({"pos_tol": -1.0}, [])
