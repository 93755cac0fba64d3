"""Does the friction-cone linearisation change the planner's choice? (issue #13 item 6)

    taskgrasp run cone_discretisation [run_tasks=null] [reference.m=64] [reference.pool=6]

The planner scores candidates with 8-edge pyramids inscribed in each friction cone (mu = 0.9,
dissertation 6.4.2); where the first edge points about the normal is arbitrary. For each task
the thumb-constrained planner proposes its candidate set (the first grasp type of the task's
list that gives force closure, as ``task_vs_epsilon``), and its force-closure candidates are
re-scored (epsilon, volume, Q(G, k0), k_min, exactly as the Evaluator scores) with

- the 8-edge pyramid turned by ``cone.phases_deg`` about every normal,
- finer pyramids (``cone.fine_m``, phase 0), on every candidate,
- a reference of ``reference.m`` edges on a pool: the union of the top ``reference.pool``
  candidates by epsilon and by coverage under the planner's scores and each finer pyramid (the
  reference hull costs ~30x the 16-edge one).

Against the planner's own scores (8 edges, phase 0) it measures, per task and criterion
(epsilon ranking; coverage ranking = Q, then k_min, then epsilon), whether the top-ranked
grasp changes, Kendall's tau and Spearman's rho of the rank positions, where the baseline's
top-1 lands, and the relative epsilon change; and whether re-scoring the planner's finalists
with ``finalists.m`` edges (:func:`taskgrasp.planning.finalists.rescore_finalists`) picks the
reference's top-1. The candidate sets are SIMULATED (pybullet autograsp; thumb labels
SYNTHETIC, task wrenches from the SIMULATED twc dataset).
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
from taskgrasp.execution.runs import run_jobs
from taskgrasp.models.objects import get_object

CRITERIA = ("epsilon", "coverage")
BASE = "base"


def variant_name(m: int, phase_deg: float) -> str:
    """``m8_p11.25``: ``m`` edges turned by ``phase_deg`` degrees."""
    return f"m{int(m)}_p{float(phase_deg):g}"


def positions(evaluations, by: str) -> np.ndarray:
    """Place of each candidate (0 = best) in the planner's ranking ``by``
    (:func:`taskgrasp.planning.select.rank`)."""
    from taskgrasp.planning.select import rank

    order = rank(evaluations, by)
    pos = np.empty(len(order), int)
    pos[order] = np.arange(len(order))
    return pos


def compare_rankings(base, other, by: str, top_k: int) -> dict:
    """How the ranking ``by`` of the same candidates changes from ``base`` to ``other`` scores.

    Returns ``top1_changed``, ``base_top1_place`` (where the base's best lands in ``other``),
    ``base_top1_in_top_k``, ``kendall_tau`` and ``spearman`` of the rank positions (NaN for
    fewer than 3 candidates) and ``base_gap_rel``: the base's relative epsilon gap between its
    top-1 and top-2 (epsilon ranking) or its Q gap (coverage ranking).
    """
    from scipy.stats import kendalltau, spearmanr

    pb, po = positions(base, by), positions(other, by)
    b1 = int(np.argmin(pb))
    tau = rho = np.nan
    if len(pb) >= 3:
        tau, rho = float(kendalltau(pb, po).statistic), float(spearmanr(pb, po).statistic)
    gap = _gap(base[b1], base[int(np.argmax(pb == 1))], by) if len(pb) >= 2 else np.nan
    return dict(
        top1_changed=bool(np.argmin(po) != b1),
        base_top1_place=int(po[b1]),
        base_top1_in_top_k=bool(po[b1] < top_k),
        kendall_tau=tau,
        spearman=rho,
        base_gap=float(gap),
    )


def epsilon_change(base, other) -> dict:
    """Epsilon change from ``base`` to ``other``: relative to each candidate's own epsilon
    ``|eps_o - eps_b| / |eps_b|`` (max, median, median signed; near-zero epsilons make the max
    large) and relative to the best base epsilon ``max |eps_o - eps_b| / max eps_b``."""
    eb = np.array([e.epsilon for e in base])
    eo = np.array([e.epsilon for e in other])
    rel = (eo - eb) / np.abs(eb)
    return dict(
        max_rel_change=float(np.max(np.abs(rel))),
        median_rel_change=float(np.median(np.abs(rel))),
        median_signed_change=float(np.median(rel)),
        max_change_of_best=float(np.max(np.abs(eo - eb)) / np.max(eb)),
    )


def reference_pool(scored: dict, size: int) -> list[int]:
    """Indices of the union of the top ``size`` candidates by each criterion under every
    scored variant, sorted."""
    pool = set()
    for evals in scored.values():
        for by in CRITERIA:
            pool.update(int(i) for i in np.argsort(positions(evals, by))[:size])
    return sorted(pool)


def _plan(task, tcfg, cfg, store):
    """The planner's candidates for ``task``: first grasp type of the list with force closure."""
    from taskgrasp.planning import SearchGrid, plan

    p, notes = cfg.planner, []
    grid = SearchGrid(step=np.deg2rad(float(p.step_deg)))
    for grasp_type in tcfg.grasp_types:
        r = plan(tcfg.object, p.hand, task=task, grasp_type=grasp_type, planner=p.name,
                 grid=grid, rank="coverage", top_n=1, seed=p.seed, max_labels=p.max_labels,
                 twc_samples=p.twc_samples, n_jobs=p.n_jobs, store=store, mu=cfg.cone.mu,
                 m=cfg.cone.m)  # fmt: skip
        good = [e for e in r.evaluations if e.scored and e.force_closure]
        if good:
            return r, good, grasp_type, notes
        notes.append(f"{task}: no force-closure {grasp_type} grasp in {r.n_evaluations} candidates")
    return r, [], None, notes


def _task_job(job):
    """Worker: plan task ``job = (task, cfg)`` and study its cones.

    Returns ``(notes, grasp type, candidates, study or None, seconds by stage)``.
    """
    task, cfg = job
    tcfg, timings = cfg.tasks[task], {"plan": 0.0, "rescore": 0.0, "reference": 0.0}
    t = time.perf_counter()
    r, good, grasp_type, why = _plan(task, tcfg, cfg, DatasetStore(paths.datasets_root()))
    timings["plan"] += time.perf_counter() - t
    res = study_task(good, get_object(tcfg.object), r.task_wrenches, cfg, timings) if good else None
    return why, grasp_type, r.n_evaluations, res, timings


def _score(good, obj, tw, m, phase_deg, mu):
    from taskgrasp.planning.finalists import rescore

    L = obj.characteristic_length
    return [rescore(e, L, m=m, mu=mu, task=tw, phase=np.deg2rad(phase_deg)) for e in good]


def study_task(good, obj, tw, cfg, timings) -> dict:
    """Every comparison of one task's force-closure candidates ``good`` (planner scores)."""
    from taskgrasp.planning.finalists import rescore_finalists

    mu, m0, k = float(cfg.cone.mu), int(cfg.cone.m), int(cfg.top_k)
    t = time.perf_counter()
    scored = {variant_name(m0, 0): _score(good, obj, tw, m0, 0.0, mu)}
    for ph in cfg.cone.phases_deg:
        scored[variant_name(m0, ph)] = _score(good, obj, tw, m0, float(ph), mu)
    for m in cfg.cone.fine_m:
        scored[variant_name(m, 0)] = _score(good, obj, tw, int(m), 0.0, mu)
    timings["rescore"] += time.perf_counter() - t
    base = scored.pop(variant_name(m0, 0))
    repro = max(max(abs(a.epsilon - b.epsilon), abs(a.coverage - b.coverage))
                for a, b in zip(base, good, strict=True))  # fmt: skip
    t = time.perf_counter()
    fine = {n: ev for n, ev in scored.items() if not n.startswith(f"m{m0}_")}
    pool = reference_pool({BASE: good, **fine}, int(cfg.reference.pool))
    ref_m, ref_phase = int(cfg.reference.m), float(cfg.reference.phase_deg)
    ref_name = variant_name(ref_m, ref_phase)
    ref = _score([good[i] for i in pool], obj, tw, ref_m, ref_phase, mu)
    ok = [j for j, e in enumerate(ref) if e.scored and e.force_closure]
    failed = len(pool) - len(ok)  # qhull fails on some near-degenerate fine hulls
    pool, ref = [pool[j] for j in ok], [ref[j] for j in ok]
    timings["reference"] += time.perf_counter() - t
    rows, changes = [], []
    for name, evals in scored.items():
        changes.append(dict(variant=name, candidates=len(good), **epsilon_change(good, evals)))
        for by in CRITERIA:
            rows.append(dict(variant=name, criterion=by, candidates=len(good),
                             **compare_rankings(good, evals, by, k)))  # fmt: skip
    on_pool = {BASE: [good[i] for i in pool]}
    on_pool.update({n: [ev[i] for i in pool] for n, ev in scored.items()})
    changes.append(dict(variant=f"{ref_name} (pool)", candidates=len(pool),
                        **epsilon_change(on_pool[BASE], ref)))  # fmt: skip
    picks = {}
    for by in CRITERIA:
        for name, evals in on_pool.items():  # every variant against the reference, on the pool
            stats = compare_rankings(evals, ref, by, k)
            rows.append(dict(variant=f"{ref_name} vs {name} (pool)", criterion=by,
                             candidates=len(pool), **stats))  # fmt: skip
        fin = rescore_finalists(good, obj, top=int(cfg.finalists.top), m=int(cfg.finalists.m),
                                mu=mu, task=tw, rank=by)  # fmt: skip
        base_top = good[int(np.argmin(positions(good, by)))]
        picks[by] = dict(reference_failed=failed,
                         **pick_quality(base_top, fin[0], ref, by, obj, tw, cfg))  # fmt: skip
    return dict(scored=scored, base=good, ref=ref, pool=pool, rows=rows, changes=changes,
                picks=picks, reproduced=float(repro), ref_name=ref_name)  # fmt: skip


def pick_quality(base_top, fin_top, ref, by, obj, tw, cfg) -> dict:
    """The planner's and the finalists' best candidates judged by the reference cone: which
    they are, whether they are the reference's best, and what they lose against it (relative
    epsilon, Q(k0) and relative k_min regret; 0 = as good as the reference's best)."""
    order = positions(ref, by)
    best = ref[int(np.argmin(order))]
    second = ref[int(np.argmax(order == 1))] if len(ref) > 1 else best
    by_index = {e.index: e for e in ref}

    def judged(e):  # the pick's reference scores (scored here if it is outside the pool)
        if e.index in by_index:
            return by_index[e.index]
        ref_m, ref_phase = int(cfg.reference.m), float(cfg.reference.phase_deg)
        return _score([e], obj, tw, ref_m, ref_phase, float(cfg.cone.mu))[0]

    out = dict(reference_top1=best.index, reference_gap=_gap(best, second, by))
    for who, e in (("base", base_top), ("finalists", fin_top)):
        r = judged(e)
        out[f"{who}_top1"] = e.index
        out[f"{who}_is_reference"] = bool(e.index == best.index)
        out[f"{who}_eps_regret"] = (best.epsilon - r.epsilon) / best.epsilon
        out[f"{who}_q_regret"] = best.coverage - r.coverage
        out[f"{who}_k_min_regret"] = (r.k_min - best.k_min) / best.k_min
    out["finalists_changed"] = bool(fin_top.index != base_top.index)
    return out


def _gap(best, second, by) -> float:
    """Relative epsilon gap (epsilon ranking) or Q gap (coverage ranking) of the top two."""
    if by == "epsilon":
        return (best.epsilon - second.epsilon) / best.epsilon
    return best.coverage - second.coverage


def candidate_table(task, res) -> pd.DataFrame:
    """One row per force-closure candidate: its epsilon and Q(k0) under every variant
    (``epsilon_ref_*``: the reference, NaN outside the pool)."""
    good, pool = res["base"], set(res["pool"])
    ref = {res["pool"][j]: e for j, e in enumerate(res["ref"])}
    rows = []
    for i, e in enumerate(good):
        row = dict(task=task, evaluation=e.index, label=e.meta.get("label", -1),
                   in_pool=i in pool, epsilon_base=e.epsilon, coverage_base=e.coverage)  # fmt: skip
        for name, evals in res["scored"].items():
            row[f"epsilon_{name}"] = evals[i].epsilon
            row[f"coverage_{name}"] = evals[i].coverage
        row[f"epsilon_ref_{res['ref_name']}"] = ref[i].epsilon if i in ref else np.nan
        row[f"coverage_ref_{res['ref_name']}"] = ref[i].coverage if i in ref else np.nan
        rows.append(row)
    return pd.DataFrame(rows)


def plot_pool(panels: dict, *, max_candidates: int, source_label: str):
    """Per task: epsilon of the pool candidates (sorted by the reference) under the 8-edge
    pyramid at every orientation (bar: range, dots: phases), the finer pyramids and the
    reference."""
    import matplotlib.pyplot as plt

    n = len(panels)
    cols = min(3, n)
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.4 * rows), squeeze=False)
    for ax, (task, p) in zip(axes.ravel(), panels.items(), strict=False):
        order = np.argsort([-e.epsilon for e in p["ref"]])[:max_candidates]
        x = np.arange(len(order))
        coarse = np.array([[p["base"][p["pool"][j]].epsilon for j in order]]
                          + [[p["scored"][v][p["pool"][j]].epsilon for j in order]
                             for v in p["coarse"]])  # fmt: skip
        ax.vlines(x, coarse.min(0), coarse.max(0), color="0.6", lw=4, label="m=8, all phases")
        ax.plot(x, coarse[0], "o", color="C0", ms=4, label="m=8, phase 0 (planner)")
        ax.plot(np.tile(x, len(coarse) - 1), coarse[1:].ravel(), ".", color="C0", alpha=0.5)
        for v in p["fine"]:
            ax.plot(x, [p["scored"][v][p["pool"][j]].epsilon for j in order], "x", color="C1",
                    label=v.split("_")[0].replace("m", "m=") + ", phase 0")  # fmt: skip
        ax.plot(x, [p["ref"][j].epsilon for j in order], "_", color="k", ms=14, mew=2,
                label=f"reference {p['ref_name'].split('_')[0].replace('m', 'm=')}")  # fmt: skip
        ax.set_title(task, fontsize=9)
        ax.set_xticks(x, [str(p["base"][p["pool"][j]].index) for j in order], rotation=90,
                      fontsize=6)  # fmt: skip
        ax.set_xlabel("candidate (evaluation #), by reference epsilon", fontsize=7)
        ax.set_ylabel("L1 epsilon", fontsize=7)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    axes.ravel()[0].legend(fontsize=6, loc="best")
    fig.suptitle(f"Friction-pyramid orientation and resolution vs a {cfg_ref(panels)} reference "
                 f"({source_label.upper()} candidates)", fontsize=10)  # fmt: skip
    fig.tight_layout()
    return fig


def cfg_ref(panels) -> str:
    """The reference's name for a title (``m=32``)."""
    name = next(iter(panels.values()))["ref_name"]
    return name.split("_")[0].replace("m", "m=")


def summary(rank_rows: pd.DataFrame) -> pd.DataFrame:
    """Per variant and criterion over the tasks: how many tasks change their top-1, tau."""
    g = rank_rows.groupby(["variant", "criterion"], sort=False)
    return g.agg(
        tasks=("task", "nunique"),
        tasks_top1_changed=("top1_changed", "sum"),
        tasks_base_top1_in_top_k=("base_top1_in_top_k", "sum"),
        worst_base_top1_place=("base_top1_place", "max"),
        median_kendall_tau=("kendall_tau", "median"),
        min_kendall_tau=("kendall_tau", "min"),
        median_spearman=("spearman", "median"),
    ).reset_index()


def _check_version(cfg) -> None:
    from taskgrasp.planning.inputs import default_ref

    want = f"{cfg.dataset.name}@{cfg.dataset.version}"
    if default_ref(cfg.dataset.name) != want:
        raise SystemExit(
            f"taskgrasp: error: dataset={want}, but the planner reads "
            f"{default_ref(cfg.dataset.name)} (conf/dataset/{cfg.dataset.name}.yaml); set the "
            "same version in both."
        )


def _tasks(cfg, present, notes) -> list[str]:
    unknown = sorted(set(cfg.run_tasks or []) - set(cfg.tasks))
    if unknown:
        raise SystemExit(
            f"taskgrasp: error: run_tasks {unknown} have no entry in tasks; configured: "
            f"{', '.join(cfg.tasks)}"
        )
    chosen = []
    for task in cfg.run_tasks or cfg.tasks:
        if task in present:
            chosen.append(task)
        else:
            notes.append(f"{task}: not in the twc dataset (skipped)")
            print(f"note: {notes[-1]}")
    return chosen


def _metrics(rank_rows, change_rows, pick_rows, reproduced, m0) -> dict:
    out = {"tasks": int(pick_rows.task.nunique()) if len(pick_rows) else 0,
           "base_reproduced_max_abs_diff": reproduced}  # fmt: skip
    for (v, by), g in rank_rows.groupby(["variant", "criterion"], sort=False):
        key = v.replace(" (pool)", "").replace(" vs ", "_vs_").replace(" ", "_")
        out[f"{key}.{by}.tasks_top1_changed"] = int(g.top1_changed.sum())
        out[f"{key}.{by}.median_kendall_tau"] = float(g.kendall_tau.median())
    phases = change_rows[change_rows.variant.str.startswith(f"m{m0}_")]
    if len(phases):
        out["phase.max_rel_eps_change"] = float(phases.max_rel_change.max())
        out["phase.median_rel_eps_change"] = float(phases.median_rel_change.median())
        out["phase.max_eps_change_of_best"] = float(phases.max_change_of_best.max())
    for by in CRITERIA:
        p = pick_rows[pick_rows.criterion == by]
        out[f"{by}.base_top1_is_reference_top1"] = int(p.base_is_reference.sum())
        out[f"{by}.finalists_top1_is_reference_top1"] = int(p.finalists_is_reference.sum())
        out[f"{by}.finalists_change_top1"] = int(p.finalists_changed.sum())
        for who in ("base", "finalists"):
            out[f"{by}.{who}_max_eps_regret"] = float(p[f"{who}_eps_regret"].max())
            out[f"{by}.{who}_max_q_regret"] = float(p[f"{who}_q_regret"].max())
    out["reference_failed"] = int(pick_rows.reference_failed.sum() / len(CRITERIA))
    return out


@hydra.main(config_path="../conf", config_name="experiment/cone_discretisation",
            version_base="1.3")  # fmt: skip
def main(cfg: DictConfig) -> None:
    _check_version(cfg)
    t_start = time.perf_counter()
    with tracked_run(cfg) as run:
        store = DatasetStore(paths.datasets_root())
        manifest = run.use_dataset(store, cfg.dataset)
        source = manifest.provenance.source
        present = set(store.load(manifest.ref)["task"].to_pylist())
        notes, rank_rows, change_rows, pick_rows, cands, panels = [], [], [], [], [], {}
        timings = {"plan": 0.0, "rescore": 0.0, "reference": 0.0}
        reproduced = 0.0
        m0 = int(cfg.cone.m)
        tasks = _tasks(cfg, present, notes)
        # the tasks are independent: `planner.workers` processes plan and score them side by side
        done = run_jobs(_task_job, [(task, cfg) for task in tasks], int(cfg.planner.workers))
        for task, (why, grasp_type, n_evaluations, res, spent) in zip(tasks, done, strict=True):
            tcfg = cfg.tasks[task]
            notes += why
            for key, seconds in spent.items():
                timings[key] += seconds
            if res is None:
                continue
            reproduced = max(reproduced, res["reproduced"])
            info = dict(task=task, object=tcfg.object, grasp_type=grasp_type or "unconstrained")
            rank_rows += [dict(**info, **row) for row in res["rows"]]
            change_rows += [dict(**info, **row) for row in res["changes"]]
            pick_rows += [dict(**info, criterion=by, pool=len(res["pool"]), **p)
                          for by, p in res["picks"].items()]  # fmt: skip
            cands.append(candidate_table(task, res))
            res["coarse"] = [variant_name(m0, ph) for ph in cfg.cone.phases_deg]
            res["fine"] = [variant_name(m, 0) for m in cfg.cone.fine_m]
            panels[task] = res
            print(f"{task}: {n_evaluations} candidates, {len(res['base'])} force closure, pool "
                  f"{len(res['pool'])}, {sum(spent.values()):.1f} s", flush=True)  # fmt: skip
        rank_df, change_df, pick_df = map(pd.DataFrame, (rank_rows, change_rows, pick_rows))
        run.log_table(rank_df, "rank_changes")
        run.log_table(change_df, "epsilon_change")
        run.log_table(pick_df, "top1_picks")
        if len(rank_df):
            run.log_table(summary(rank_df), "summary")
        if cands:
            run.log_table(pd.concat(cands, ignore_index=True), "candidates")
        if panels:
            run.log_figure(plot_pool(panels, max_candidates=int(cfg.figures.max_candidates),
                                     source_label=source), "epsilon_by_cone")  # fmt: skip
        run.log_table(pd.DataFrame({"note": notes or ["none"]}), "notes")
        metrics = _metrics(rank_df, change_df, pick_df, reproduced, m0) if len(pick_df) else {}
        metrics.update({f"seconds.{k}": v for k, v in timings.items()})
        metrics["seconds.total"] = time.perf_counter() - t_start
        run.log_metrics(metrics)
        if len(rank_df):
            print(summary(rank_df).to_string(index=False, float_format="%.3g"))
            print(change_df.to_string(index=False, float_format="%.4g"))
            print(pick_df.to_string(index=False))
        print(OmegaConf.to_yaml(OmegaConf.create({"metrics": metrics})))
        print(f"cone_discretisation ({source.upper()} candidates): logged to run {run.run_id}")


if __name__ == "__main__":
    main()
