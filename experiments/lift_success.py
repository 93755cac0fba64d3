"""Lift success of planned grasps in pybullet dynamics (dissertation Table 5, issue #9).

    taskgrasp run lift_success [trials=10] [n_jobs=2] [perturbation.position=0.01]

Each object is planned once by the thumb/type-constrained planner (``taskgrasp.planning.plan``,
rank epsilon, no task); the first of its top grasps whose pre-grasp clears the table is closed
on the object standing on a table (Barrett motors at their 20 N fingertip limits), lifted
0.1 m and held, ``trials`` times with seeded object pose errors (mean 1 cm, 3 deg). Logged:
per-trial rows, success per object and overall beside the dissertation's real-robot numbers,
power vs precision, a slip-over-time plot and a frame strip. SIMULATED.
"""

from __future__ import annotations

import time

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from experiments._tracking import tracked_run
from taskgrasp.execution.executor import ExecutionParams
from taskgrasp.execution.render import (
    pick_traces,
    plot_frame_strip,
    plot_slip_traces,
    plot_success_bars,
)
from taskgrasp.execution.runs import TABLE5, TABLE5_OVERALL, lift_job, run_jobs


def _summary(trials: pd.DataFrame, plans: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for name, p in plans.set_index("object").iterrows():
        t = trials[trials.object == name]
        fails = t.failure[t.failure != ""].value_counts().to_dict()
        rows.append({
            "object": name, "grasp_type": p.grasp_type, "trials": len(t),
            "success_sim": t.success.mean() if len(t) else np.nan,
            "dissertation_real": TABLE5.get(name, np.nan),
            "failures": ", ".join(f"{k} {v}" for k, v in sorted(fails.items())) or
            (p.get("note") if isinstance(p.get("note"), str) else "none"),
            "mean_slip_mm": t.final_slip_mm[t.success].mean() if t.success.any() else np.nan,
            "source": "SIMULATED",
        })  # fmt: skip
    return pd.DataFrame(rows)


@hydra.main(config_path="../conf", config_name="experiment/lift_success", version_base="1.3")
def main(cfg: DictConfig) -> None:
    t0 = time.perf_counter()
    with tracked_run(cfg) as run:
        run.label_source("simulated")
        params = OmegaConf.to_container(cfg.params, resolve=True)
        ExecutionParams(**params)  # a bad override fails here, before any planning
        jobs = [
            dict(object=name, grasp_type=cfg.grasp_types.get(name), hand=cfg.hand,
                 planning=OmegaConf.to_container(cfg.planning, resolve=True),
                 trials=int(cfg.trials), seed=int(cfg.seed),
                 perturbation=OmegaConf.to_container(cfg.perturbation, resolve=True),
                 params=params,
                 render=tuple(cfg.render.size) if name in cfg.render.objects else None,
                 frames=int(cfg.render.frames) if name in cfg.render.objects else 0)
            for name in cfg.objects
        ]  # fmt: skip
        out = run_jobs(lift_job, jobs, int(cfg.n_jobs))
        plans = pd.DataFrame([o["plan"] for o in out])
        results = [o["result"] for o in out if o["result"] is not None]
        trials = pd.DataFrame([r for res in results for r in res.rows])
        if trials.empty:  # no object had an executable grasp: keep the columns
            trials = pd.DataFrame(columns=["object", "grasp_type", "success", "failure",
                                           "final_slip_mm"]).astype({"success": bool})  # fmt: skip
        summary = _summary(trials, plans)
        overall = float(trials.success.mean())
        # objects without an executable planned grasp count as failed lifts here
        overall_all = float(trials.success.sum()) / (int(cfg.trials) * len(plans))
        power = trials[trials.grasp_type == "power"].success.mean()
        precision = trials[trials.grasp_type != "power"].success.mean()
        by_type = pd.DataFrame([
            {"grasps": "power", "success_sim": power,
             "objects": int((plans.grasp_type == "power").sum())},
            {"grasps": "precision / pinch", "success_sim": precision,
             "objects": int((plans.grasp_type != "power").sum())},
            {"grasps": "overall (executed trials)", "success_sim": overall,
             "objects": int(summary.trials.gt(0).sum()), "dissertation_real": TABLE5_OVERALL},
            {"grasps": "overall (unexecuted objects = failures)", "success_sim": overall_all,
             "objects": len(plans), "dissertation_real": TABLE5_OVERALL},
        ])  # fmt: skip
        by_type["source"] = "SIMULATED"
        run.log_table(summary, "table5_lift_success")
        run.log_table(by_type, "power_vs_precision")
        run.log_table(plans, "planned_grasps")
        run.log_table(trials, "trials")
        exec_s = sum(r.seconds for r in results)
        n = len(trials)
        run.log_metrics({
            "overall_success": overall, "overall_success_all_objects": overall_all,
            "objects_executed": int(summary.trials.gt(0).sum()),
            "power_success": power, "precision_success": precision,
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
        print(summary.to_string(index=False, float_format="%.2f"))
        print(by_type.to_string(index=False, float_format="%.2f"))
        print(
            f"{n} trials, {exec_s / max(n, 1):.2f} s/trial executing, planning "
            f"{plans.plan_s.sum():.1f} s, wall {time.perf_counter() - t0:.1f} s"
        )


if __name__ == "__main__":
    main()
