"""Task execution of task-based vs epsilon-based grasps in pybullet dynamics (Table 1, #9).

    taskgrasp run task_execution [trials=10] [n_jobs=2] [follow_motion=false]

For each task (mouse sliding, plug insertion, bulb screwing by default) the tool is planned
once by the thumb-constrained planner (``taskgrasp.planning.plan`` with the task: coverage
``Q`` of the task wrench cluster at k0 and epsilon); the best grasp by ``Q`` (task-based) and
the best by epsilon (epsilon-based) are each executed ``trials`` times: closed on the tool in
free space with seeded pose errors (mean 1 cm, 3 deg), lifted, then one recorded
demonstration of the task (in recorded order, cycled) is replayed: the wrist follows its
motion (TMS) and its contact wrench (TWC) acts at the tool's COM (gravity and inertia come
from the simulation, see taskgrasp.execution.executor). ``mode=environment`` instead performs the
recorded motion in the task's environment (table, strip, socket thread) with a 40 N compliant
wrist and no replay (experimental: see the report). SIMULATED; the dissertation's numbers are
from its real robot.
"""

from __future__ import annotations

import time

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from experiments._tracking import tracked_run
from taskgrasp import paths
from taskgrasp.data.store import DatasetStore
from taskgrasp.execution.executor import ExecutionParams, performed_task, task_disturbance
from taskgrasp.execution.render import (
    pick_traces,
    plot_frame_strip,
    plot_slip_traces,
    plot_success_bars,
)
from taskgrasp.execution.runs import TABLE1, run_jobs, task_job

PLANNINGS = ("task-based", "epsilon-based")


def _disturbances(twc, tms, task: str, follow: bool, mode: str = "replay") -> list:
    import pyarrow.compute as pc

    rows = twc.filter(pc.equal(twc["task"], task)).select(["demonstrator", "trial"])
    dem, trial = rows["demonstrator"].to_pylist(), rows["trial"].to_pylist()
    keys = sorted(set(zip(dem, trial, strict=True)))
    if not keys:
        raise SystemExit(f"taskgrasp: error: task {task!r} has no demonstrations in the twc data")
    if mode == "environment":
        return [performed_task(tms, task, d, int(t)) for d, t in keys]
    if mode != "replay":
        raise SystemExit(
            f"taskgrasp: error: mode must be 'replay' or 'environment'; found {mode!r}"
        )
    return [task_disturbance(twc, tms, task, d, int(t), follow_motion=follow) for d, t in keys]


def _summary(trials: pd.DataFrame, tasks) -> pd.DataFrame:
    rows = []
    for task in tasks:
        for k, label in enumerate(PLANNINGS):
            t = trials[(trials.task == task) & (trials.planning == label)]
            fails = t.failure[t.failure != ""].value_counts().to_dict()
            rows.append({
                "task": task, "planning": label, "trials": len(t),
                "success_sim": t.success.mean() if len(t) else np.nan,
                "dissertation_real": TABLE1[task][k] if task in TABLE1 else np.nan,
                "failures": ", ".join(f"{a} {b}" for a, b in sorted(fails.items())) or "none",
                "source": "SIMULATED",
            })  # fmt: skip
    for k, label in enumerate(PLANNINGS):
        t = trials[trials.planning == label]
        known = [TABLE1[x][k] for x in tasks if x in TABLE1]
        rows.append({"task": "overall", "planning": label, "trials": len(t),
                     "success_sim": t.success.mean() if len(t) else np.nan,
                     "dissertation_real": np.mean(known) if known else np.nan,
                     "failures": "-", "source": "SIMULATED"})  # fmt: skip
    return pd.DataFrame(rows)


def _verdict(summary: pd.DataFrame) -> pd.DataFrame:
    """Per task: does the task-based grasp beat the epsilon-based one here, and by how much."""
    rows = []
    for task, g in summary.groupby("task", sort=False):
        s = g.set_index("planning")
        a, b = s.success_sim["task-based"], s.success_sim["epsilon-based"]
        da, db = s.dissertation_real["task-based"], s.dissertation_real["epsilon-based"]
        verdict = "task-based better" if a > b else ("tie" if a == b else "epsilon-based better")
        rows.append({"task": task, "task_based_sim": a, "epsilon_based_sim": b,
                     "difference_points_sim": 100 * (a - b),
                     "difference_points_dissertation": 100 * (da - db),
                     "here": verdict, "source": "SIMULATED"})  # fmt: skip
    return pd.DataFrame(rows)


@hydra.main(config_path="../conf", config_name="experiment/task_execution", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from taskgrasp.planning.inputs import default_ref
    from taskgrasp.tasks.spec import load_task

    t0 = time.perf_counter()
    with tracked_run(cfg) as run:
        run.label_source("simulated")
        params = OmegaConf.to_container(cfg.params, resolve=True)
        p = ExecutionParams(**params)
        store = DatasetStore(paths.datasets_root())
        refs = {k: cfg.datasets[k] or default_ref(k) for k in ("twc", "tms")}
        tables = {}
        for k, ref in refs.items():
            name, version = ref.split("@")
            tables[k] = store.load(
                run.use_dataset(store, OmegaConf.create({"name": name, "version": version})).ref
            )
        tasks = list(cfg.tasks)
        jobs = [
            dict(task=task, tool=load_task(task).tool, grasp_type=cfg.tasks[task], hand=cfg.hand,
                 planning=OmegaConf.to_container(cfg.planning, resolve=True),
                 trials=int(cfg.trials), seed=int(cfg.seed),
                 perturbation=OmegaConf.to_container(cfg.perturbation, resolve=True),
                 params=params, render=tuple(cfg.render.size), frames=int(cfg.render.frames),
                 disturbances=_disturbances(tables["twc"], tables["tms"], task,
                                            bool(cfg.follow_motion), str(cfg.mode)))
            for task in tasks
        ]  # fmt: skip
        out = run_jobs(task_job, jobs, int(cfg.n_jobs))
        plans = pd.DataFrame([r for o in out for r in o["plans"]])
        results = [r for o in out for r in o["results"]]
        trials = pd.DataFrame([r for res in results for r in res.rows])
        summary = _summary(trials, tasks)
        run.log_table(summary, "table1_task_execution")
        run.log_table(_verdict(summary), "task_vs_epsilon")
        run.log_table(plans, "planned_grasps")
        run.log_table(trials, "trials")
        fails = (trials[~trials.success].groupby(["task", "planning", "failure", "phase"])
                 .size().rename("trials").reset_index())  # fmt: skip
        run.log_table(fails, "failure_reasons")
        n = len(trials)
        exec_s = sum(r.seconds for r in results)
        ov = summary[summary.task == "overall"].set_index("planning").success_sim
        metrics = {"task_based_success": ov["task-based"], "epsilon_based_success":
                   ov["epsilon-based"], "trials": n, "seconds_per_trial": exec_s / max(n, 1),
                   "plan_seconds": float(plans.drop_duplicates("task").plan_s.sum()),
                   "wall_seconds": time.perf_counter() - t0}  # fmt: skip
        for task in tasks:
            s = summary[summary.task == task].set_index("planning").success_sim
            metrics[f"{task}_task_based"] = s["task-based"]
            metrics[f"{task}_epsilon_based"] = s["epsilon-based"]
        run.log_metrics(metrics)
        labels = [f"{r.task}\n{r.planning}" for r in summary.itertuples()]
        run.log_figure(plot_success_bars(labels, summary.success_sim, summary.dissertation_real,
                                         ours_label="ours (SIMULATED)",
                                         theirs_label="dissertation (real robot)",
                                         title="Task execution success (Table 1)"),
                       "task_success_bars")  # fmt: skip
        traces = pick_traces([t for r in results for t in r.traces])
        run.log_figure(
            plot_slip_traces(
                traces, pos_tol=p.pos_tol, angle_tol_deg=p.angle_tol_deg, title="task execution"
            ),
            "task_slip_over_time",
        )
        strips = {f"{r.name} (trial {r.frames_trial})": r.frames for r in results
                  if r.frames and "task-based" in r.name}  # fmt: skip
        if strips:
            run.log_figure(plot_frame_strip(strips, "task-based grasp"), "task_frames")
        print(plans.to_string(index=False, float_format="%.3f"))
        print(summary.to_string(index=False, float_format="%.2f"))
        print(
            f"{n} trials, {exec_s / max(n, 1):.2f} s/trial executing, "
            f"wall {time.perf_counter() - t0:.1f} s"
        )


if __name__ == "__main__":
    main()
