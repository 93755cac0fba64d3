"""Lift success of planned grasps in pybullet dynamics (dissertation Table 5, issues #9, #13).

    taskgrasp run lift_success [trials=10] [n_jobs=2] [mu=0.9] [perturbation.position=0.01]
    taskgrasp run lift_success power=full      # the full-power run (conf/power/full.yaml)

Each object is planned once by the thumb/type-constrained planner (``taskgrasp.planning.plan``,
rank epsilon, no task, friction ``mu``, the table under the object known); the first of its
top grasps whose pre-grasp clears the table is executed on the object standing on a table
(Barrett motors at their own 20 N fingertip limits: a lift has no task wrench, so no budget
``k``; the executor's friction is the same ``mu``):

1. the **holds check**: closed, lifted 0.1 m and held once with no perturbation; a grasp that
   drops or slips there "does not hold under the motor model" (reported in its own column;
   its trials are still run and shown, and the overall rate is given with and without it);
2. ``trials`` lifts with seeded object pose errors (mean 1 cm, 3 deg; trial ``i`` of every
   object draws from ``seed, object, i``).

Objects with no planned grasp ("no grasp": the frying pan and spoon-type objects when the
planner finds no force-closure grasp of their type) or none reachable from above the table
("unreachable") are rows of their own, never silently dropped. Trials whose perturbed pose
makes the pre-grasp unreachable are shown (``unreachable``) and not counted as failures.
Rates carry Wilson 95 % CIs (:mod:`taskgrasp.execution.stats`). Trials are executed with the
recording slip tolerance ``params.pos_tol`` / ``params.angle_tol_deg`` and judged post hoc at
``slip.primary`` and at each of ``slip.grid`` (see :func:`taskgrasp.execution.runs.rethreshold`).
SIMULATED.
"""

from __future__ import annotations

import time

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from experiments._tracking import tracked_run
from taskgrasp.execution.executor import ExecutionInputError, ExecutionParams
from taskgrasp.execution.render import (
    pick_traces,
    plot_frame_strip,
    plot_slip_traces,
    plot_success_bars,
)
from taskgrasp.execution.runs import (
    TABLE5,
    TABLE5_OVERALL,
    check_execution_params,
    judged,
    lift_job,
    rethreshold,
    run_jobs,
)
from taskgrasp.execution.stats import rate_ci

TRIAL_COLUMNS = ["object", "grasp_type", "condition", "trial", "success", "failure", "phase",
                 "final_slip_mm", "max_slip_mm", "max_slip_deg"]  # fmt: skip


def _rate(t: pd.DataFrame) -> dict:
    r = t[t.failure != "unreachable"]
    rate, lo, hi = rate_ci(int(r.success.sum()), len(r))
    return {"trials": len(r), "successes": int(r.success.sum()), "success_sim": rate,
            "ci_lo": lo, "ci_hi": hi,
            "unreachable": int((t.failure == "unreachable").sum())}  # fmt: skip


def _summary(trials: pd.DataFrame, plans: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for p in plans.itertuples():
        t = trials[trials.object == p.object]
        fails = t.failure[t.failure != ""].value_counts().to_dict()
        reached = t[t.failure != "unreachable"]
        rows.append({
            "object": p.object, "grasp_type": p.grasp_type, "outcome": p.outcome,
            "holds": p.holds if isinstance(p.holds, bool) else np.nan, **_rate(t),
            "dissertation_real": TABLE5.get(p.object, np.nan),
            "failures": ", ".join(f"{k} {v}" for k, v in sorted(fails.items())) or
            (p.note if isinstance(p.note, str) else "none"),
            "mean_slip_mm": reached.final_slip_mm[reached.success].mean()
            if reached.success.any() else np.nan,
            "source": "SIMULATED",
        })  # fmt: skip
    return pd.DataFrame(rows)


def _overall(trials: pd.DataFrame, plans: pd.DataFrame, n_trials: int) -> pd.DataFrame:
    """Power vs precision and overall, each with its CI; the last row counts every trial of
    an object with no executable grasp (no grasp, unreachable) as a failure."""
    held = set(plans.object[plans.outcome == "executed"])
    power = trials.grasp_type == "power"
    rows = [
        {"grasps": "power (holding grasps)", **_rate(trials[power & trials.object.isin(held)]),
         "objects": int(((plans.grasp_type == "power") & plans.object.isin(held)).sum())},
        {"grasps": "precision / pinch (holding grasps)",
         **_rate(trials[~power & trials.object.isin(held)]),
         "objects": int(((plans.grasp_type != "power") & plans.object.isin(held)).sum())},
        {"grasps": "overall (holding grasps)", **_rate(trials[trials.object.isin(held)]),
         "objects": len(held), "dissertation_real": TABLE5_OVERALL},
        {"grasps": "overall (every executed grasp)", **_rate(trials),
         "objects": int(trials.object.nunique()), "dissertation_real": TABLE5_OVERALL},
    ]  # fmt: skip
    r = trials[trials.failure != "unreachable"]
    missing = int(plans.outcome.isin(["no grasp", "unreachable"]).sum())
    k, n = int(r.success.sum()), len(r) + missing * n_trials
    rate, lo, hi = rate_ci(k, n)
    rows.append({"grasps": "overall (objects without an executable grasp = failures)",
                 "trials": n, "successes": k, "success_sim": rate, "ci_lo": lo, "ci_hi": hi,
                 "unreachable": int((trials.failure == "unreachable").sum()),
                 "objects": len(plans), "dissertation_real": TABLE5_OVERALL})  # fmt: skip
    out = pd.DataFrame(rows)
    out["source"] = "SIMULATED"
    return out


def _sens_slip(trials: pd.DataFrame, plans: pd.DataFrame, grid) -> pd.DataFrame:
    held = set(plans.object[plans.outcome == "executed"])
    rows = []
    for pos_mm, deg in grid:
        t = judged(trials, pos_mm, deg)
        rows.append({"slip_tol_mm": pos_mm, "slip_tol_deg": deg, "grasps": "holding grasps",
                     **_rate(t[t.object.isin(held)]), "source": "SIMULATED"})  # fmt: skip
    return pd.DataFrame(rows)


def _check(cfg, params: dict) -> None:
    try:
        check_execution_params(params, [cfg.slip.primary, *cfg.slip.grid])
    except ExecutionInputError as err:
        raise SystemExit(f"taskgrasp: error: {err}") from None


@hydra.main(config_path="../conf", config_name="experiment/lift_success", version_base="1.3")
def main(cfg: DictConfig) -> None:
    t0 = time.perf_counter()
    with tracked_run(cfg) as run:
        run.label_source("simulated")
        params = OmegaConf.to_container(cfg.params, resolve=True)
        _check(cfg, params)
        params["friction"] = float(cfg.mu)
        planning = {**OmegaConf.to_container(cfg.planning, resolve=True), "mu": float(cfg.mu)}
        jobs = [
            dict(object=name, grasp_type=cfg.grasp_types.get(name), hand=cfg.hand,
                 planning=planning, trials=int(cfg.trials), seed=int(cfg.seed),
                 perturbation=OmegaConf.to_container(cfg.perturbation, resolve=True),
                 params=params,
                 render=tuple(cfg.render.size) if name in cfg.render.objects else None,
                 frames=int(cfg.render.frames) if name in cfg.render.objects else 0)
            for name in cfg.objects
        ]  # fmt: skip
        out = run_jobs(lift_job, jobs, int(cfg.n_jobs))
        plans = pd.DataFrame([o["plan"] for o in out])
        for col in ("holds", "note"):
            if col not in plans:
                plans[col] = np.nan
        results = [o["result"] for o in out if o["result"] is not None]
        trials = pd.DataFrame([r for res in results for r in res.rows])
        if trials.empty:  # no object had an executable grasp: keep the columns
            trials = pd.DataFrame(columns=TRIAL_COLUMNS).astype({"success": bool})
        trials["success_recorded"], trials["failure_recorded"] = trials.success, trials.failure
        pos_mm, deg = (float(x) for x in cfg.slip.primary)
        trials = judged(trials, pos_mm, deg)
        holds = [o["holds"] for o in out if o["holds"] is not None]
        for o in out:  # the holds check at the primary tolerance too
            if o["holds"] is not None:
                h = o["holds"].rows[0]
                ok = bool(rethreshold([h["success"]], [h["max_slip_mm"]], [h["max_slip_deg"]],
                                      pos_mm, deg)[0])  # fmt: skip
                i = plans.index[plans.object == o["plan"]["object"]][0]
                plans.loc[i, "holds"] = ok
                plans.loc[i, "outcome"] = "executed" if ok else "does not hold"
                plans.loc[i, "holds_failure"] = h["failure"] if not ok else ""
        summary = _summary(trials, plans)
        by_type = _overall(trials, plans, int(cfg.trials))
        grid = [tuple(float(x) for x in g) for g in cfg.slip.grid]
        run.log_table(summary, "table5_lift_success")
        run.log_table(by_type, "power_vs_precision")
        run.log_table(_sens_slip(trials, plans, grid), "sensitivity_slip")
        run.log_table(plans, "planned_grasps")
        run.log_table(trials, "trials")
        exec_s = sum(r.seconds for r in results) + sum(h.seconds for h in holds)
        n = len(trials) + len(holds)
        ov = by_type.set_index("grasps").success_sim
        run.log_metrics({
            "overall_success": ov["overall (holding grasps)"],
            "overall_success_executed": ov["overall (every executed grasp)"],
            "overall_success_all_objects":
                ov["overall (objects without an executable grasp = failures)"],
            "objects_executed": int(summary.trials.gt(0).sum()),
            "objects_not_holding": int((plans.outcome == "does not hold").sum()),
            "objects_no_grasp": int((plans.outcome == "no grasp").sum()),
            "power_success": ov["power (holding grasps)"],
            "precision_success": ov["precision / pinch (holding grasps)"],
            "dissertation_overall": TABLE5_OVERALL, "trials": n,
            "seconds_per_trial": exec_s / max(n, 1), "plan_seconds": float(plans.plan_s.sum()),
            "wall_seconds": time.perf_counter() - t0,
        })  # fmt: skip
        labels = list(summary.object)
        run.log_figure(plot_success_bars(labels, summary.success_sim, summary.dissertation_real,
                                         ours_label="ours (SIMULATED)",
                                         theirs_label="dissertation (real robot)",
                                         title="Lift success per object (Table 5)"),
                       "lift_success_bars")  # fmt: skip
        traces = pick_traces([t for r in results for t in r.traces])
        p = ExecutionParams(**params)
        run.log_figure(plot_slip_traces(traces, pos_tol=p.pos_tol, angle_tol_deg=p.angle_tol_deg,
                                        title="lift and hold"), "lift_slip_over_time")  # fmt: skip
        strips = {f"{r.name} (trial {r.frames_trial})": r.frames for r in results if r.frames}
        if strips:
            run.log_figure(plot_frame_strip(strips, "lift"), "lift_frames")
        with pd.option_context("display.width", 200, "display.max_columns", 30):
            print(summary.to_string(index=False, float_format="%.2f"))
            print(by_type.to_string(index=False, float_format="%.2f"))
        print(
            f"{n} trials, {exec_s / max(n, 1):.2f} s/trial executing, planning "
            f"{plans.plan_s.sum():.1f} s, wall {time.perf_counter() - t0:.1f} s"
        )


if __name__ == "__main__":
    main()
