"""Task coverage vs epsilon as the grasp criterion, then force + motion selection (issue #8).

    taskgrasp run task_vs_epsilon [planner.max_labels=null] [selection.candidates=8]

Part 1 (dissertation 4.3, Figs. 19-21, 23): for every task of the SIMULATED twc dataset the
thumb-constrained planner proposes one candidate set; from it the best grasp by task coverage
``Q(k0)`` (``rank="coverage"``) and the best by the L1 epsilon (``rank="epsilon"``) are
compared by their Q(k) curves and by which task wrenches lie inside ``k0`` x their grasp wrench
space (force subspace Fx-Fy-Fz).

Part 2 (dissertation 5.2, Figs. 26-28): for the hammer and the light bulb, a few force-closure
grasps spanning the coverage range get the motion effort ``Q_e`` of the task's first simulated
demonstration (tms dataset) on an arm; the serial selection (coverage threshold ->
reachable -> least effort) is swept over the threshold, and the weighted sum over the weight.
"""

from __future__ import annotations

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from experiments._tracking import tracked_run
from taskgrasp import paths
from taskgrasp.data.store import DatasetStore
from taskgrasp.execution.runs import run_jobs

#: Which task of the dissertation each of its figures shows (for the comparison column).
_FIGURES = {
    "pencil_writing": "Fig. 19",
    "knife_cutting": "Fig. 20",
    "knife_spreading": "Fig. 20",
    "hammer_strike": "Fig. 21",
    "mouse_sliding": "Fig. 23 task 1",
    "plug_insertion": "Fig. 23 task 2",
    "bulb_screwing": "Fig. 23 task 3",
}


def force_closure(evaluations) -> list:
    """The scored force-closure evaluations, in evaluation order."""
    return [e for e in evaluations if e.scored and e.force_closure]


def best_pair(good) -> tuple[int, int]:
    """Indices into ``good`` of the best grasp by coverage and the best by epsilon (the
    planner's own rankings, :func:`taskgrasp.planning.select.rank`)."""
    from taskgrasp.planning.select import rank

    return rank(good, "coverage")[0], rank(good, "epsilon")[0]


def grasp_coverage(evaluation, obj, wrenches: np.ndarray, k0: float):
    """``(CoverageCurve, covered (L,) bool)`` of one grasp: Q(k) and which of the wrenches it
    must supply (``TaskWrenches.required``, the negated TWC) are in ``k0`` x its GWS (mu = 0.9,
    8 edges, as the planner scores)."""
    from taskgrasp.wrench import coverage_curve

    gws = evaluation.contacts.wrench_space(
        obj.characteristic_length, mu=0.9, m=8, check_inward=False
    )
    return coverage_curve(gws, wrenches), np.asarray(gws.contains(wrenches, k0), bool)


def spread_candidates(good, n: int) -> list[int]:
    """``n`` indices of ``good`` at evenly spaced ranks of the coverage order (the best
    first): a small set spanning the coverage range, as the dissertation's Fig. 28 grasps."""
    from taskgrasp.planning.select import rank

    order = rank(good, "coverage")
    picks = np.unique(np.linspace(0, len(order) - 1, min(n, len(order))).round().astype(int))
    return [order[i] for i in picks]


def threshold_sweep(q_w, q_e, thresholds) -> pd.DataFrame:
    """Serial selection (:func:`taskgrasp.kinematics.combine.serial_selection`) per threshold:
    the chosen candidate (-1 = none) and why."""
    from taskgrasp.kinematics.combine import serial_selection

    rows = []
    for t in thresholds:
        s = serial_selection(q_w, q_e, threshold=float(t))
        rows.append(
            dict(
                threshold=float(t),
                chosen=-1 if s.index is None else int(s.index),
                candidates=len(s.candidates),
                reachable=len(s.reachable),
                reason=s.reason,
            )
        )
    return pd.DataFrame(rows)


def weight_sweep(q_w, q_e, weights) -> pd.DataFrame:
    """Weighted-sum choice (:func:`taskgrasp.kinematics.combine.weighted_sum`) per weight."""
    from taskgrasp.kinematics.combine import weighted_sum

    rows = []
    for w in weights:
        score = weighted_sum(q_w, q_e, weight=float(w))
        ok = np.isfinite(score)
        rows.append(
            dict(
                weight=float(w),
                chosen=int(np.nanargmax(score)) if ok.any() else -1,
                best_score=float(np.nanmax(score)) if ok.any() else np.nan,
            )
        )
    return pd.DataFrame(rows)


def motion_effort(evaluations, motion, arm) -> tuple[np.ndarray, list[str]]:
    """``Q_e`` of each grasp (NaN = unreachable) and the reason, as ``plan(arm=...)`` prices
    grasps (same arm setup and options)."""
    from taskgrasp.kinematics.effort import grasp_motion_effort

    q_e, why = np.full(len(evaluations), np.nan), []
    for i, g in enumerate(evaluations):
        r = grasp_motion_effort(
            arm.spec,
            motion.times,
            motion.T_task_object,
            g.T_object_wrist,
            T_base_task=arm.T_base_task,
            T_flange_wrist=arm.T_flange_wrist,
            hand=arm.hand_payload,
            tool_mass=motion.tool_mass,
            wrench_object=motion.wrench,
            weights=list(arm.weights),
            max_step=arm.max_step,
        )
        q_e[i] = r.q_e if r.feasible else np.nan
        why.append("ok" if r.feasible else str(r.reason)[:120])
    return q_e, why


def _check_versions(cfg) -> None:
    from taskgrasp.planning.inputs import default_ref

    for key in ("dataset", "motion_dataset"):
        want = f"{cfg[key].name}@{cfg[key].version}"
        if default_ref(cfg[key].name) != want:
            raise SystemExit(
                f"taskgrasp: error: {key}={want}, but the planner reads "
                f"{default_ref(cfg[key].name)} (conf/dataset/{cfg[key].name}.yaml); "
                "set the same version in both."
            )


def _plan_task(task, tcfg, cfg, store):
    """Plan with the first grasp type of ``tcfg.grasp_types`` that gives force closure."""
    from taskgrasp.planning import SearchGrid, plan

    notes = []
    grid = SearchGrid(step=np.deg2rad(float(cfg.planner.step_deg)))
    for grasp_type in tcfg.grasp_types:
        p = cfg.planner
        r = plan(
            tcfg.object,
            p.hand,
            task=task,
            grasp_type=grasp_type,
            planner=p.name,
            grid=grid,
            rank="coverage",
            top_n=1,
            seed=p.seed,
            max_labels=p.max_labels,
            twc_samples=p.twc_samples,
            n_jobs=p.n_jobs,
            store=store,
        )
        good = force_closure(r.evaluations)
        if good:
            return r, good, grasp_type, notes
        notes.append(
            f"{task}: no force-closure {grasp_type} grasp in {r.n_evaluations} "
            f"candidates ({dict(r.rejections())})"
        )
    return r, [], None, notes


def _plan_job(job):
    """Worker: ``_plan_task`` of ``job = (task, cfg)`` on the project's dataset store."""
    task, cfg = job
    return _plan_task(task, cfg.tasks[task], cfg, DatasetStore(paths.datasets_root()))


def _row(task, obj_name, grasp_type, which, e, curve, covered, k0, source, cfg):
    m = e.meta
    k_pub = cfg.dissertation.k.get(task)
    return dict(
        task=task,
        object=obj_name,
        grasp_type=grasp_type or "unconstrained",
        grasp=which,
        label=m["label"],
        sign=m["sign"],
        pitch_deg=float(np.rad2deg(m["pitch"])),
        flexion_deg=float(np.rad2deg(m["flexion"])),
        epsilon=e.epsilon,
        volume=e.volume,
        q_k0=float(curve(k0)),
        k0=k0,
        k_min=curve.k_min,
        covered=int(covered.sum()),
        wrenches=len(covered),
        source=source,
        dissertation_k=np.nan if k_pub is None else float(k_pub),
        q_at_dissertation_k=np.nan if k_pub is None else float(curve(float(k_pub))),
        dissertation_figure=_FIGURES.get(task, "-"),
    )


def _selection(cfg, run, store, plans, source, metrics, notes):
    """Part 2 (Fig. 28): motion effort of a few grasps per task, serial and weighted choice.

    Returns the candidate rows and the threshold sweeps (appends to ``metrics`` / ``notes``).
    """
    from taskgrasp.planning.inputs import load_arm, load_task_motion
    from taskgrasp.viz.planning import plot_selection

    sel_rows, sweeps, weights, sel_panels = [], [], [], {}
    wanted = [t for t in cfg.selection.tasks if t in plans]
    for t in cfg.selection.tasks:
        if t not in plans:
            notes.append(f"selection {t}: no planned grasps (skipped)")
            print(f"note: {notes[-1]}")
    if wanted:
        run.use_dataset(store, cfg.motion_dataset)
        arm = load_arm(cfg.selection.arm)
    for task in wanted:
        r, good = plans[task]
        idx = spread_candidates(good, cfg.selection.candidates)
        cands = [good[i] for i in idx]
        q_w = np.array([g.coverage for g in cands])
        q_e, why = motion_effort(cands, load_task_motion(store, task), arm)
        for j, (g, qe, w) in enumerate(zip(cands, q_e, why, strict=True)):
            sel_rows.append(
                dict(
                    task=task,
                    grasp=f"G({j + 1})",
                    label=g.meta["label"],
                    sign=g.meta["sign"],
                    q_w=g.coverage,
                    epsilon=g.epsilon,
                    q_e=qe,
                    reachable=bool(np.isfinite(qe)),
                    reason=w,
                    arm=cfg.selection.arm,
                    source=source,
                )
            )
        lo, hi, step = (float(v) for v in cfg.selection.thresholds)
        sweep = threshold_sweep(q_w, q_e, np.arange(lo, hi + step / 2, step))
        sweep.insert(0, "task", task)
        sweeps.append(sweep)
        ws = weight_sweep(q_w, q_e, cfg.selection.weights)
        ws.insert(0, "task", task)
        weights.append(ws)
        at = threshold_sweep(q_w, q_e, [cfg.selection.threshold]).chosen.iloc[0]
        metrics[f"{task}.serial_choice_at_{cfg.selection.threshold:g}"] = int(at) + 1
        metrics[f"{task}.reachable"] = int(np.isfinite(q_e).sum())
        sel_panels[task] = dict(q_w=q_w, q_e=q_e, sweep=sweep, weights=ws)
        print(
            f"{task}: selection over {len(cands)} grasps, {np.isfinite(q_e).sum()} reachable",
            flush=True,
        )
    if sel_rows:
        run.log_table(pd.DataFrame(sel_rows), "selection_candidates")
        run.log_table(pd.concat(sweeps, ignore_index=True), "serial_threshold_sweep")
        run.log_table(pd.concat(weights, ignore_index=True), "weighted_sum_sweep")
        run.log_figure(
            plot_selection(
                sel_panels,
                arm=cfg.selection.arm,
                source_label=source,
                threshold=cfg.selection.threshold,
            ),
            "force_motion_selection",
        )
    return sel_rows, sweeps


def _compare(cfg, store, manifest, source):
    """Part 1 (Figs. 19-23): per task, the best grasp by Q(k0) and by epsilon.

    Returns table rows, figure panels, the plans by task, notes and the tasks asked for.
    """
    from taskgrasp.models.objects import get_object

    present = set(store.load(manifest.ref)["task"].to_pylist())
    notes, rows, panels, plans = [], [], {}, {}
    unknown = sorted(set(cfg.run_tasks or []) - set(cfg.tasks))
    if unknown:
        raise SystemExit(
            f"taskgrasp: error: run_tasks {unknown} have no entry in tasks; "
            f"configured: {', '.join(cfg.tasks)}"
        )
    chosen = list(cfg.run_tasks or cfg.tasks)
    runnable = [t for t in chosen if t in present]
    # the tasks' plans are independent: `planner.workers` processes plan them side by side
    jobs = [(t, cfg) for t in runnable]
    planned = dict(zip(runnable, run_jobs(_plan_job, jobs, int(cfg.planner.workers)), strict=True))
    for task in chosen:
        tcfg = cfg.tasks[task]
        if task not in present:
            notes.append(f"{task}: not in {manifest.ref} (skipped)")
            print(f"note: {notes[-1]}")
            continue
        r, good, grasp_type, why = planned[task]
        notes += why
        for n in why:
            print(f"note: {n}")
        if not good:
            continue
        plans[task] = (r, good)
        obj, tw = get_object(tcfg.object), r.task_wrenches
        i_q, i_e = best_pair(good)
        curves, covers = {}, {}
        for which, i in (("Q-best", i_q), ("epsilon-best", i_e)):
            curve, covered = grasp_coverage(good[i], obj, tw.required, tw.k0)
            curves[which], covers[which] = curve, covered
            rows.append(
                _row(
                    task,
                    tcfg.object,
                    grasp_type,
                    which,
                    good[i],
                    curve,
                    covered,
                    tw.k0,
                    source,
                    cfg,
                )
            )
        rows[-1]["same_grasp"] = rows[-2]["same_grasp"] = bool(i_q == i_e)
        rows[-1]["candidates"] = rows[-2]["candidates"] = r.n_evaluations
        rows[-1]["force_closure"] = rows[-2]["force_closure"] = len(good)
        panels[task] = dict(
            curves=curves,
            covered=covers,
            wrenches=tw.required,
            k0=tw.k0,
            k_pub=cfg.dissertation.k.get(task),
            eps={w: good[i].epsilon for w, i in (("Q-best", i_q), ("epsilon-best", i_e))},
        )
        print(
            f"{task}: {r.n_evaluations} candidates, {len(good)} force closure, {r.seconds:.1f} s",
            flush=True,
        )
    return rows, panels, plans, notes, chosen


@hydra.main(config_path="../conf", config_name="experiment/task_vs_epsilon", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from taskgrasp.viz.planning import plot_force_coverage, plot_pair_curves

    _check_versions(cfg)
    with tracked_run(cfg) as run:
        store = DatasetStore(paths.datasets_root())
        manifest = run.use_dataset(store, cfg.dataset)
        source = manifest.provenance.source
        rows, panels, plans, notes, chosen = _compare(cfg, store, manifest, source)
        table = pd.DataFrame(rows)
        run.log_table(table, "q_vs_epsilon")
        if panels:
            run.log_figure(plot_pair_curves(panels, source_label=source), "coverage_curves_pairs")
            run.log_figure(
                plot_force_coverage(panels, source_label=source, max_points=cfg.figures.max_points),
                "force_coverage",
            )
        metrics = {"tasks_planned": len(panels), "tasks_skipped": len(chosen) - len(panels)}
        if len(table):
            pairs = table[table.grasp == "Q-best"]
            metrics["tasks_q_pick_differs"] = int((~pairs.same_grasp.astype(bool)).sum())
            for task, g in table.groupby("task"):
                q = g.set_index("grasp")
                metrics[f"{task}.q_k0_gain"] = float(q.q_k0["Q-best"] - q.q_k0["epsilon-best"])
                metrics[f"{task}.epsilon_loss"] = float(
                    q.epsilon["epsilon-best"] - q.epsilon["Q-best"]
                )
        sel_rows, sweeps = _selection(cfg, run, store, plans, source, metrics, notes)
        sweep_all = pd.concat(sweeps, ignore_index=True) if sweeps else pd.DataFrame()
        run.log_table(
            _dissertation_table(cfg, table, pd.DataFrame(sel_rows), sweep_all), "dissertation"
        )
        run.log_table(pd.DataFrame({"note": notes or ["none"]}), "notes")
        run.log_metrics(metrics)
        label = source.upper()
        if len(table):
            print(
                table.drop(columns=["dissertation_figure"]).to_string(
                    index=False, float_format="%.4g"
                )
            )
        if sel_rows:
            print(
                pd.DataFrame(sel_rows)
                .drop(columns=["reason"])
                .to_string(index=False, float_format="%.4g")
            )
        print(OmegaConf.to_yaml(OmegaConf.create({"metrics": metrics})))
        print(f"task_vs_epsilon ({label} task data): logged to run {run.run_id}")


def change_points(sweep: pd.DataFrame) -> list[tuple[float, int, int]]:
    """``(threshold, choice below, choice from there on)`` where the serial choice changes."""
    c, t = sweep.chosen.to_numpy(), sweep.threshold.to_numpy()
    return [
        (round(float(t[i]), 9), int(c[i - 1]), int(c[i]))
        for i in range(1, len(c))
        if c[i] != c[i - 1]
    ]


def _at_k(table, task) -> str:
    """``Q(G_Q) vs Q(G_eps)`` at the dissertation's k of ``task``, or why not."""
    g = table[table.task == task].set_index("grasp") if len(table) else table
    if not len(g):
        return "not planned (no force-closure grasp)"
    q = g.q_at_dissertation_k
    return f"{q['Q-best']:.4f} vs {q['epsilon-best']:.4f} (Q-best vs epsilon-best)"


def _effort_text(rows, arm) -> str:
    if not len(rows):
        return "-"
    q_e = rows.q_e.iloc[0]
    return f"{q_e:.4g} ({arm})" if np.isfinite(q_e) else f"unreachable on the {arm}"


def _dissertation_table(cfg, table, sel, sweeps) -> pd.DataFrame:
    """The dissertation's published numbers beside ours (its demonstrations and hands differ:
    compare orders and signs, not values)."""
    d = cfg.dissertation
    rows = []
    for task, k in d.k.items():
        ours = table[(table.task == task) & (table.grasp == "Q-best")] if len(table) else table
        rows.append(
            dict(
                quantity=f"{task}: scale k0 (eq. 4.10), N",
                dissertation=f"{k:g}",
                ours=f"{ours.k0.iloc[0]:.3g}" if len(ours) else "not planned",
            )
        )
    for task in table.task.unique() if len(table) else []:
        g = table[table.task == task].set_index("grasp")
        rows.append(
            dict(
                quantity=f"{task}: Q(G_Q) >= Q(G_eps) and eps(G_Q) <= eps(G_eps) (Fig. 23)",
                dissertation="yes (by construction)",
                ours=f"Q {g.q_k0['Q-best']:.3f} vs {g.q_k0['epsilon-best']:.3f}; eps "
                f"{g.epsilon['Q-best']:.3f} vs {g.epsilon['epsilon-best']:.3f}",
            )
        )
    rows.append(
        dict(
            quantity="pencil: Q at k = 2.6 of two grasps (Fig. 19: two hand-picked grasps)",
            dissertation=f"{d.pencil_q[0]:g} vs {d.pencil_q[1]:g}",
            ours=_at_k(table, "pencil_writing"),
        )
    )
    bulb = sel[sel.task == "bulb_screwing"] if len(sel) else sel
    rows.append(
        dict(
            quantity="bulb: Q_w of the chosen grasp (Fig. 27)",
            dissertation=f"{d.bulb_q_w:g}",
            ours=f"{bulb.q_w.max():.3f} (best of {len(bulb)})" if len(bulb) else "-",
        )
    )
    rows.append(
        dict(
            quantity="bulb: Q_e of that grasp (Fig. 27, FANUC)",
            dissertation=f"{d.bulb_q_e:g}",
            ours=_effort_text(bulb, cfg.selection.arm),
        )
    )
    for task in sweeps.task.unique() if len(sweeps) else []:
        pts = change_points(sweeps[sweeps.task == task])
        text = (
            "; ".join(
                f"{t:.2f}: G({a + 1})->" + (f"G({b + 1})" if b >= 0 else "none") for t, a, b in pts
            )
            or "choice never changes"
        )
        rows.append(
            dict(
                quantity=f"{task}: thresholds where the serial choice changes (Fig. 28)",
                dissertation=(
                    f"{d.hammer_threshold:g}: G(3) -> G(1)"
                    if task == "hammer_strike"
                    else "none: G(1) best on both measures"
                ),
                ours=text,
            )
        )
    return pd.DataFrame(rows)


if __name__ == "__main__":
    main()
