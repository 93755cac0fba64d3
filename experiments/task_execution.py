"""Task execution of task-based vs epsilon-based grasps in pybullet dynamics (Table 1, #9, #13).

    taskgrasp run task_execution [seeds=10] [n_jobs=2] [budget.k_scale=1.0] [mu=0.9]
    taskgrasp run task_execution power=full      # the full-power run (conf/power/full.yaml)

SIMULATED; the dissertation's numbers are from its real robot. Design (issue #13):

- **One search, two arms.** For each task (mouse sliding, plug insertion, bulb screwing) the
  tool is planned once by the thumb-constrained planner (``taskgrasp.planning.plan`` with the
  task, friction ``mu``). The ``per_arm`` best distinct candidates by task wrench coverage
  ``Q`` at ``k0`` are the *task-based* arm, the ``per_arm`` best by epsilon the
  *epsilon-based* arm. A candidate in both lists is the **same grasp**: executed and reported
  as its own row, never counted for either arm. The arms are compared on rank-matched pairs
  of their remaining grasps (task-based rank 1 vs epsilon-based rank 1 ...).
- **Paired seeds.** Every grasp of a task runs the same ``seeds`` trials: seed ``i`` gives the
  same object pose error (mean 1 cm, 3 deg) and replays the same recorded demonstration
  (``i`` mod the number of demonstrations): the closed grasp is lifted in free space, then
  the wrist follows the demonstration's motion (TMS) while its contact wrench (TWC) acts at
  the tool's COM (gravity and inertia come from the simulation).
- **Zero-wrench control.** Every grasp is also run with the same motion and seeds and the
  replayed wrench set to zero (:func:`taskgrasp.execution.runs.zero_wrench`). The effect of
  the wrench = with-wrench minus zero-wrench success, paired by grasp and seed.
- **Holds check.** Before its trials every grasp is closed, lifted and held once with no
  perturbation and no task; a grasp that drops or slips there "does not hold under the motor
  model": reported, not executed further (``skip_not_holding``), excluded from the comparison.
- **Force budget consistent with k.** ``Q(G, k)`` asks whether the task wrenches can be
  resisted with a total contact normal force of ``k``. Both arms of a task run with the same
  total budget ``k_budget = budget.k_scale * max(k0, m g)``: ``k0 = min(max ||f||, f_max)``
  (eq. 4.10) is the scale at which the planner computed ``Q``, and the tool's weight ``m g``
  is there because every trial lifts the tool before the task, while for a tool resting on a
  support (the mouse on its table) the TWC, and so ``k0``, does not contain it (the mouse's
  ``k0`` = 0.72 N < its weight 0.98 N, twc@1.1.0). Each grasp's fingertip force is
  *calibrated* so that its squeeze (the total hand-object normal force while held, palm and
  every link included) equals ``k_budget``: one hold at ``CALIBRATION_TIP_FORCE`` (20 N)
  measures its squeeze, which is linear in the fingertip force, and ``tip_force = k_budget x
  20 N / squeeze``. (``k_budget / n_fingers`` would be wrong: a power grasp squeezes about
  7.4 N per N of fingertip force, the palm and proximal links pushing too.) A grasp whose
  calibration hold drops gets ``k_budget / n_fingers``. ``budget.k_scale`` scales the budget
  for a sensitivity run; ``budget.k_scale=null`` uses the hand's own 20 N. The same
  ``mu`` is the planner's friction (``plan(mu=)``) and the executor's
  (``ExecutionParams.friction``); default 0.9, the dissertation's.
- **Statistics** (:mod:`taskgrasp.execution.stats`): Wilson 95 % CIs per rate, the exact
  McNemar test on the discordant pairs, a paired bootstrap CI (stratified by grasp pair) of
  each difference. Unreachable trials are shown, not counted (a pair with an unreachable
  trial is dropped).
- **Sensitivity.** Slip tolerance: trials run with the loose recording tolerance
  ``params.pos_tol`` / ``params.angle_tol_deg`` and are judged post hoc at ``slip.primary``
  and at each of ``slip.grid`` from their largest recorded slip (no re-simulation). Pose
  perturbation (``sensitivity.pose_scale`` x the default error), ``sensitivity.mu`` (for
  planning and execution, a new search) and ``sensitivity.k_scale`` (the main search's grasps
  under another force budget: holds check again, wrench and zero-wrench runs) re-run the
  simulation: with the top ``sensitivity.grasps`` pairs and ``sensitivity.seeds`` seeds only.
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
from taskgrasp.execution.executor import (
    ExecutionInputError,
    ExecutionParams,
    performed_task,
    task_disturbance,
)
from taskgrasp.execution.render import (
    pick_traces,
    plot_frame_strip,
    plot_slip_traces,
    plot_success_bars,
)
from taskgrasp.execution.runs import (
    ARMS,
    CALIBRATION_TIP_FORCE,
    TABLE1,
    Unit,
    arm_grasps,
    budget_tip_force,
    calibrated_tip_force,
    check_execution_params,
    judged,
    pair_grasps,
    plan_job,
    rethreshold,
    run_jobs,
    run_units,
    unit_seed,
    zero_wrench,
)
from taskgrasp.execution.stats import (
    bootstrap_mean_ci,
    mcnemar_exact,
    paired_bootstrap_diff,
    rate_ci,
)
from taskgrasp.models.objects import get_object

PLANNINGS = tuple(ARMS)
SAME = "same grasp"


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


# ---------------------------------------------------------------------------- units
def _arm_of(e: dict) -> str:
    if e["shared"]:
        return SAME
    return "task-based" if e["rank_task"] >= 0 else "epsilon-based"


def _grasp_params(params: dict, p: dict, e: dict | None = None) -> dict:
    """ExecutionParams keywords of grasp ``e`` of plan ``p``: its friction ``mu`` and its
    calibrated fingertip force (the plan's uncalibrated ``k_budget / n_fingers`` without a
    calibration; the hand's own limit with ``budget.k_scale=null``)."""
    out = dict(params, friction=float(p["mu"]))
    tip = p["tip_force"]
    if e is not None:
        tip = p.get("tip_forces", {}).get(e["evaluation"], tip)
    if np.isfinite(tip):
        out["tip_force"] = float(tip)
    return out


def _calibration_units(cfg, plans, tools, params) -> list:
    """One hold per grasp of each search at the calibration fingertip force."""
    out = []
    for p in (p for p in plans if p["kind"] == "search" and np.isfinite(p["k_scale"])):
        pp = dict(params, friction=float(p["mu"]), tip_force=CALIBRATION_TIP_FORCE)
        for e in p["entries"]:
            out.append(_unit(cfg, p["task"], tools[p["task"]], p, e, "calibrate", 1, pp, None,
                             None, pose_scale=0.0))  # fmt: skip
    return out


def _calibrate(plans, rows: dict) -> None:
    """Set ``p["squeeze_at_calibration"]`` and ``p["tip_forces"]`` (evaluation -> N) of every
    plan from the calibration holds ``rows`` ((task, plan, evaluation) -> row); a budget
    variant uses its search's (``main``) holds."""
    for p in plans:
        if not np.isfinite(p["k_scale"]):
            continue
        search = "main" if p["kind"] == "budget" else p["plan"]
        squeeze = {e["evaluation"]: rows[(p["task"], search, e["evaluation"])]["squeeze_N"]
                   for e in p["entries"]}  # fmt: skip
        p["squeeze_at_calibration"] = squeeze
        p["tip_forces"] = {
            ev: f
            for ev, s in squeeze.items()
            if np.isfinite(f := calibrated_tip_force(p["k_budget"], s))
        }


def _variants(cfg, planned: list) -> list:
    """The plans executed: each search (``main`` and one per ``sensitivity.mu``) with its
    budget, plus the main search under each ``sensitivity.k_scale`` (same grasps, other
    budget: no new search)."""
    out = []
    for p in planned:
        ks = cfg.budget.k_scale
        out.append({**p, "entries": arm_grasps(p, int(cfg.per_arm)), "kind": "search",
                    "k_scale": np.nan if ks is None else float(ks)})  # fmt: skip
    for p in [p for p in out if p["plan"] == "main"]:
        for ks in cfg.sensitivity.k_scale:
            if cfg.budget.k_scale is not None and float(ks) == float(cfg.budget.k_scale):
                continue
            out.append({**p, "plan": f"k x{float(ks):g}", "kind": "budget",
                        "k_scale": float(ks)})  # fmt: skip
    for p in out:
        p["k_budget"] = p["k_scale"] * max(p["k0"], p.get("weight_N", 0.0))
        p["tip_force"] = (budget_tip_force(p["k_budget"], cfg.hand)
                          if np.isfinite(p["k_scale"]) else np.nan)  # fmt: skip
    return out


def _unit(cfg, task, tool, plan, e, condition, trials, params, pert, dists, **meta):
    name = f"{task}/{plan['plan']}/g{e['evaluation']}/{condition}"
    m = {"task": task, "plan": plan["plan"], "mu": plan["mu"], "k_scale": plan["k_scale"],
         "condition": condition,
         "grasp": e["evaluation"], "arm": _arm_of(e), "rank_task": e["rank_task"],
         "rank_epsilon": e["rank_epsilon"], "shared": e["shared"],
         "tip_force": params.get("tip_force", np.nan),
         "k_budget": plan.get("k_budget", np.nan), **meta}  # fmt: skip
    return Unit(name, cfg.hand, tool, e["grasp"], int(trials), unit_seed(int(cfg.seed), task),
                "none", pert, params, dists, m)  # fmt: skip


def _holds_units(cfg, plans, tools, params) -> list:
    out = []
    for p in plans:
        for e in p["entries"]:
            out.append(_unit(cfg, p["task"], tools[p["task"]], p, e, "holds", 1,
                             _grasp_params(params, p, e), None, None,
                             pose_scale=0.0))  # fmt: skip
    return out


def _task_units(cfg, plans, tools, params, pert, dists, holds) -> list:
    sens = cfg.sensitivity
    skip = bool(cfg.skip_not_holding)
    out = []
    for p in plans:
        task = p["task"]
        ok = {e["evaluation"]: holds[(task, p["plan"], e["evaluation"])] or not skip
              for e in p["entries"]}  # fmt: skip
        zero = [zero_wrench(d) for d in dists[task]]
        if p["plan"] == "main":
            for e in p["entries"]:
                if not ok[e["evaluation"]]:
                    continue
                for cond, ds in (("wrench", dists[task]), ("zero_wrench", zero)):
                    u = _unit(cfg, task, tools[task], p, e, cond, cfg.seeds,
                              _grasp_params(params, p, e), pert, ds, pose_scale=1.0)  # fmt: skip
                    if cond == "wrench" and e["rank_task"] == 0:
                        u.render, u.frames = tuple(cfg.render.size), int(cfg.render.frames)
                    out.append(u)
        pairs = pair_grasps(p["entries"], ok)[: int(sens.grasps)]
        scales = [float(s) for s in sens.pose_scale] if p["plan"] == "main" else [1.0]
        for s in scales:
            if p["plan"] == "main" and s == 1.0:
                continue  # the main run's trials
            ps = {**pert, "position": pert["position"] * s, "angle_deg": pert["angle_deg"] * s}
            conds = [("wrench" if s == 1.0 else f"pose_x{s:g}", dists[task])]
            if p["kind"] == "budget":  # the wrench effect at another budget
                conds.append(("zero_wrench", zero))
            for pair in pairs:
                for e in pair:
                    for cond, ds in conds:
                        out.append(_unit(cfg, task, tools[task], p, e, cond, sens.seeds,
                                         _grasp_params(params, p, e), ps, ds,
                                         pose_scale=s))  # fmt: skip
    return out


# ---------------------------------------------------------------------------- tables
def _failures(t: pd.DataFrame) -> str:
    f = t.failure[t.failure != ""].value_counts().to_dict()
    return ", ".join(f"{a} {b}" for a, b in sorted(f.items())) or "none"


def _reached(t: pd.DataFrame) -> pd.DataFrame:
    return t[t.failure != "unreachable"]


def _wide(t: pd.DataFrame, key: str = "trial") -> pd.DataFrame:
    """success per ``key`` (NaN = unreachable), one column per grasp."""
    v = t.success.astype(float).where(t.failure != "unreachable")
    return t.assign(v=v).pivot_table(index=key, columns="grasp", values="v", aggfunc="first")


def _pairs_outcomes(trials, pairs, cond: str, tag: str = "", n: int | None = None) -> tuple:
    """Paired ``(a, b, group)`` of rank-matched grasp pairs under ``cond`` (seeds ``< n``):
    ``a`` task-based, ``b`` epsilon-based success, ``group`` = ``tag/pair index``; a seed
    with an unreachable trial in either grasp is dropped."""
    a, b, g = [], [], []
    for k, (ea, eb) in enumerate(pairs):
        ids = [ea["evaluation"], eb["evaluation"]]
        t = trials[(trials.condition == cond) & trials.grasp.isin(ids)]
        if n is not None:
            t = t[t.trial < n]
        w = _wide(t)
        if not set(ids) <= set(w.columns):
            continue
        w = w[ids].dropna()
        a += list(w.iloc[:, 0].astype(bool))
        b += list(w.iloc[:, 1].astype(bool))
        g += [f"{tag}/{k}"] * len(w)
    return np.array(a, bool), np.array(b, bool), np.array(g, dtype=object)


def _quads(trials, pairs, tag: str = "") -> tuple:
    """``(d, group)``: per pair and seed, ``(a_w - a_0) - (b_w - b_0)``: the task-based
    grasp's wrench effect minus the epsilon-based one's (all four trials reachable)."""
    d, g = [], []
    for k, (ea, eb) in enumerate(pairs):
        ids = [ea["evaluation"], eb["evaluation"]]
        t = trials[trials.grasp.isin(ids)]
        w, z = _wide(t[t.condition == "wrench"]), _wide(t[t.condition == "zero_wrench"])
        if not (set(ids) <= set(w.columns) and set(ids) <= set(z.columns)):
            continue
        m = pd.merge(w[ids], z[ids], left_index=True, right_index=True, suffixes=("", "_0"))
        m = m.dropna().to_numpy(float)
        d += list((m[:, 0] - m[:, 2]) - (m[:, 1] - m[:, 3]))
        g += [f"{tag}/{k}"] * len(m)
    return np.array(d, float), np.array(g, dtype=object)


def _compare(a, b, g, rng, n_boot) -> dict:
    d, lo, hi = paired_bootstrap_diff(a, b, rng, n_boot=n_boot, groups=g if len(g) else None)
    mc = mcnemar_exact(a, b)
    return {"pairs": len(a), "task_based_sim": a.mean() if len(a) else np.nan,
            "epsilon_based_sim": b.mean() if len(b) else np.nan, "difference": d,
            "diff_lo": lo, "diff_hi": hi, "mcnemar_b": mc["b"], "mcnemar_c": mc["c"],
            "mcnemar_p": mc["p"]}  # fmt: skip


def _attributable(d, g, rng, n_boot) -> dict:
    m, lo, hi = bootstrap_mean_ci(d, rng, n_boot=n_boot, groups=g if len(g) else None)
    return {"wrench_attributable_difference": m, "attributable_lo": lo, "attributable_hi": hi}


def _rate(t: pd.DataFrame, prefix: str = "") -> dict:
    r = _reached(t)
    rate, lo, hi = rate_ci(int(r.success.sum()), len(r))
    return {f"{prefix}trials": len(r), f"{prefix}successes": int(r.success.sum()),
            f"{prefix}success_sim": rate, f"{prefix}ci_lo": lo, f"{prefix}ci_hi": hi}  # fmt: skip


def _wrench_effect(t_w, t_0, rng, n_boot) -> dict:
    """With-wrench minus zero-wrench success, paired by (grasp, seed)."""
    m = t_w.merge(t_0, on=["task", "grasp", "trial"], suffixes=("_w", "_0"))
    m = m[(m.failure_w != "unreachable") & (m.failure_0 != "unreachable")]
    a, b = m.success_w.to_numpy(bool), m.success_0.to_numpy(bool)
    groups = (m.task + "/" + m.grasp.astype(str)).to_numpy()
    d, lo, hi = paired_bootstrap_diff(a, b, rng, n_boot=n_boot, groups=groups if len(m) else None)
    return {"wrench_effect": d, "wrench_effect_lo": lo, "wrench_effect_hi": hi,
            "wrench_mcnemar_p": mcnemar_exact(a, b)["p"]}  # fmt: skip


def _holding(p: dict, holds: dict) -> dict:
    return {e["evaluation"]: holds[(p["task"], p["plan"], e["evaluation"])] for e in p["entries"]}


def _table1(trials, plans, holds, rng, n_boot) -> pd.DataFrame:
    """Table 1: per task and arm (and the same grasp), then overall per arm."""
    rows, pooled = [], {arm: [] for arm in (*PLANNINGS, SAME)}
    main = trials[trials.plan == "main"]
    for p in (p for p in plans if p["plan"] == "main"):
        task, ok = p["task"], _holding(p, holds)
        t_task = main[main.task == task]
        for arm in (*PLANNINGS, SAME):
            es = [e for e in p["entries"] if _arm_of(e) == arm]
            ids = [e["evaluation"] for e in es if ok[e["evaluation"]]]
            tw = t_task[(t_task.condition == "wrench") & t_task.grasp.isin(ids)]
            t0 = t_task[(t_task.condition == "zero_wrench") & t_task.grasp.isin(ids)]
            pooled[arm].append((tw, t0))
            k = PLANNINGS.index(arm) if arm in PLANNINGS else None
            rows.append({
                "task": task, "planning": arm, "grasps": len(es),
                "does_not_hold": len(es) - len(ids),
                "no_grasp": arm != SAME and not p[ARMS[arm]],
                **_rate(tw), **_rate(t0, "zero_wrench_"), **_wrench_effect(tw, t0, rng, n_boot),
                "unreachable": int((tw.failure == "unreachable").sum()),
                "dissertation_real": TABLE1[task][k] if task in TABLE1 and k is not None
                else np.nan,
                "k0_N": p["k0"], "weight_N": p.get("weight_N", np.nan),
                "k_budget_N": p["k_budget"], "failures": _failures(tw),
                "source": "SIMULATED",
            })  # fmt: skip
    for arm in (*PLANNINGS, SAME):
        tw = pd.concat([x[0] for x in pooled[arm]]) if pooled[arm] else main.iloc[:0]
        t0 = pd.concat([x[1] for x in pooled[arm]]) if pooled[arm] else main.iloc[:0]
        k = PLANNINGS.index(arm) if arm in PLANNINGS else None
        known = [TABLE1[r["task"]][k] for r in rows if r["planning"] == arm
                 and r["task"] in TABLE1 and k is not None]  # fmt: skip
        mine = [r for r in rows if r["planning"] == arm]
        rows.append({
            "task": "overall", "planning": arm, "grasps": sum(r["grasps"] for r in mine),
            "does_not_hold": sum(r["does_not_hold"] for r in mine),
            "no_grasp": sum(bool(r["no_grasp"]) for r in mine),
            **_rate(tw), **_rate(t0, "zero_wrench_"), **_wrench_effect(tw, t0, rng, n_boot),
            "unreachable": int((tw.failure == "unreachable").sum()),
            "dissertation_real": np.mean(known) if known else np.nan,
            "k0_N": np.nan, "weight_N": np.nan, "k_budget_N": np.nan,
            "failures": _failures(tw),
            "source": "SIMULATED",
        })  # fmt: skip
    return pd.DataFrame(rows)


def _best_same(p: dict) -> bool:
    """Both rankings chose the same best grasp (one candidate is rank 0 of both arms)."""
    return any(e["rank_task"] == 0 and e["rank_epsilon"] == 0 for e in p["entries"])


def _verdict(c: dict, best_same: bool, n_pairs: int) -> str:
    if n_pairs == 0:
        return "same grasp" if best_same else "not comparable (no pair of distinct holding grasps)"
    if c["diff_lo"] > 0:
        return "task-based better"
    if c["diff_hi"] < 0:
        return "epsilon-based better"
    return "no difference detected"


def _comparison(trials, plans, holds, rng, n_boot) -> pd.DataFrame:
    """Task-based vs epsilon-based on rank-matched pairs of distinct holding grasps."""
    rows, acc = [], {"w": [], "0": [], "q": []}
    main = trials[trials.plan == "main"]
    for p in (p for p in plans if p["plan"] == "main"):
        task = p["task"]
        t = main[main.task == task]
        pairs = pair_grasps(p["entries"], _holding(p, holds))
        best_same = _best_same(p)
        w = _pairs_outcomes(t, pairs, "wrench", task)
        z = _pairs_outcomes(t, pairs, "zero_wrench", task)
        q = _quads(t, pairs, task)
        acc["w"].append(w)
        acc["0"].append(z)
        acc["q"].append(q)
        c, c0 = _compare(*w, rng, n_boot), _compare(*z, rng, n_boot)
        k = TABLE1.get(task)
        rows.append({
            "task": task, "best_grasps": "coincide" if best_same else "distinct",
            "pairs_of_grasps": len(pairs), **c, "zero_wrench_difference": c0["difference"],
            "zero_wrench_diff_lo": c0["diff_lo"], "zero_wrench_diff_hi": c0["diff_hi"],
            **_attributable(*q, rng, n_boot),
            "dissertation_difference": (k[0] - k[1]) if k else np.nan,
            "here": _verdict(c, best_same, len(pairs)), "source": "SIMULATED",
        })  # fmt: skip

    def cat(parts, n):
        return [np.concatenate([x[i] for x in parts]) if parts else np.zeros(0) for i in range(n)]

    wa, wb, wg = cat(acc["w"], 3)
    za, zb, zg = cat(acc["0"], 3)
    c = _compare(wa.astype(bool), wb.astype(bool), wg, rng, n_boot)
    c0 = _compare(za.astype(bool), zb.astype(bool), zg, rng, n_boot)
    known = [TABLE1[p["task"]] for p in plans if p["plan"] == "main" and p["task"] in TABLE1]
    rows.append({
        "task": "overall",
        "best_grasps": f"{sum(r['best_grasps'] == 'coincide' for r in rows)} of {len(rows)} "
        "coincide",
        "pairs_of_grasps": sum(r["pairs_of_grasps"] for r in rows), **c,
        "zero_wrench_difference": c0["difference"], "zero_wrench_diff_lo": c0["diff_lo"],
        "zero_wrench_diff_hi": c0["diff_hi"], **_attributable(*cat(acc["q"], 2), rng, n_boot),
        "dissertation_difference": np.mean([x[0] - x[1] for x in known]) if known else np.nan,
        "here": _verdict(c, False, sum(r["pairs_of_grasps"] for r in rows)),
        "source": "SIMULATED",
    })  # fmt: skip
    return pd.DataFrame(rows)


def _sens_slip(trials, plans, holds, grid, rng, n_boot) -> pd.DataFrame:
    """The comparison re-judged at each slip tolerance (no re-simulation)."""
    rows = []
    for pos_mm, deg in grid:
        t = judged(trials, pos_mm, deg)
        for p in (p for p in plans if p["plan"] == "main"):
            tt = t[(t.plan == "main") & (t.task == p["task"])]
            pairs = pair_grasps(p["entries"], _holding(p, holds))
            rows.append({"slip_tol_mm": pos_mm, "slip_tol_deg": deg, "task": p["task"],
                         **_compare(*_pairs_outcomes(tt, pairs, "wrench", p["task"]), rng,
                                    n_boot),
                         "zero_wrench_task_based": _pairs_outcomes(tt, pairs, "zero_wrench")[0]
                         .mean() if pairs else np.nan,
                         "zero_wrench_epsilon_based": _pairs_outcomes(tt, pairs, "zero_wrench")[1]
                         .mean() if pairs else np.nan, "source": "SIMULATED"})  # fmt: skip
    return pd.DataFrame(rows)


def _sens_runs(trials, plans, holds, cfg, rng, n_boot) -> pd.DataFrame:
    """The top pairs' comparison at each pose scale and mu (re-simulated, fewer seeds)."""
    sens, rows = cfg.sensitivity, []
    n = int(sens.seeds)
    for p in plans:
        pairs = pair_grasps(p["entries"], _holding(p, holds))[: int(sens.grasps)]
        t = trials[(trials.plan == p["plan"]) & (trials.task == p["task"])]
        scales = [float(s) for s in sens.pose_scale] if p["plan"] == "main" else [1.0]
        if p["plan"] == "main" and 1.0 not in scales:
            scales.append(1.0)
        for s in sorted(scales):
            cond = "wrench" if (s == 1.0) else f"pose_x{s:g}"
            c = _compare(*_pairs_outcomes(t, pairs, cond, p["task"], n), rng, n_boot)
            z = _pairs_outcomes(t, pairs, "zero_wrench", p["task"], n) if s == 1.0 else None
            zero = {"zero_wrench_task_based": z[0].mean() if z is not None and len(z[0])
                    else np.nan, "zero_wrench_epsilon_based": z[1].mean()
                    if z is not None and len(z[1]) else np.nan}  # fmt: skip
            best_same = _best_same(p)
            rows.append({"task": p["task"], "plan": p["plan"], "mu": p["mu"],
                         "k_scale": p["k_scale"], "pose_scale": s,
                         "position_mm": 1e3 * float(cfg.perturbation.position) * s,
                         "angle_deg": float(cfg.perturbation.angle_deg) * s,
                         "k_budget_N": p["k_budget"], "best_grasps":
                         "coincide" if best_same else "distinct", "pairs_of_grasps": len(pairs),
                         **c, **zero, "here": _verdict(c, best_same, len(pairs)),
                         "source": "SIMULATED"})  # fmt: skip
    return pd.DataFrame(rows)


def _grasp_rows(plans, holds, holds_rows) -> pd.DataFrame:
    rows = []
    for p in plans:
        for e in p["entries"]:
            g = e["grasp"]
            h = holds_rows[(p["task"], p["plan"], e["evaluation"])]
            rows.append({"task": p["task"], "plan": p["plan"], "mu": p["mu"],
                         "k_scale": p["k_scale"], "planning": _arm_of(e),
                         "rank_task": e["rank_task"], "rank_epsilon": e["rank_epsilon"],
                         "evaluation": e["evaluation"],
                         "epsilon": float(g.epsilon), "coverage": float(g.coverage),
                         "palm_contact": bool(g.palm_contact), "contacts": len(g.contacts),
                         "k0_N": p["k0"], "k_budget_N": p["k_budget"],
                         "squeeze_at_20N": p.get("squeeze_at_calibration", {}).get(
                             e["evaluation"], np.nan),
                         "tip_force_N": _grasp_params({}, p, e).get("tip_force", np.nan),
                         "holds": holds[(p["task"], p["plan"], e["evaluation"])],
                         "holds_failure": h["failure"], "holds_max_slip_mm": h["max_slip_mm"],
                         "evaluations": p["evaluations"], "plan_s": p["seconds"]})  # fmt: skip
        if not p["entries"]:
            rows.append({"task": p["task"], "plan": p["plan"], "mu": p["mu"],
                         "planning": "no grasp", "evaluations": p["evaluations"],
                         "plan_s": p["seconds"]})  # fmt: skip
    return pd.DataFrame(rows)


TRIAL_COLUMNS = ["task", "plan", "mu", "condition", "grasp", "arm", "rank_task", "rank_epsilon",
                 "shared", "trial", "disturbance", "success", "failure", "phase", "max_slip_mm",
                 "max_slip_deg", "position_error_mm"]  # fmt: skip


def _primary(rows: list, cfg) -> pd.DataFrame:
    """The trials judged at ``slip.primary`` (``*_recorded``: at the recording tolerance)."""
    t = pd.DataFrame(rows) if rows else pd.DataFrame(columns=TRIAL_COLUMNS)
    t = t.astype({"success": bool})
    pos_mm, deg = (float(x) for x in cfg.slip.primary)
    t["success_recorded"], t["failure_recorded"] = t.success, t.failure
    return judged(t, pos_mm, deg)


def _check(cfg, params: dict) -> None:
    try:
        check_execution_params(params, [cfg.slip.primary, *cfg.slip.grid])
    except ExecutionInputError as err:
        raise SystemExit(f"taskgrasp: error: {err}") from None


@hydra.main(config_path="../conf", config_name="experiment/task_execution", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from taskgrasp.planning.inputs import default_ref
    from taskgrasp.tasks.spec import load_task

    t0 = time.perf_counter()
    with tracked_run(cfg) as run:
        run.label_source("simulated")
        params = OmegaConf.to_container(cfg.params, resolve=True)
        _check(cfg, params)
        store = DatasetStore(paths.datasets_root())
        refs = {k: cfg.datasets[k] or default_ref(k) for k in ("twc", "tms")}
        tables = {}
        for k, ref in refs.items():
            name, version = ref.split("@")
            tables[k] = store.load(
                run.use_dataset(store, OmegaConf.create({"name": name, "version": version})).ref
            )
        unknown = sorted(set(cfg.run_tasks or []) - set(cfg.tasks))
        if unknown:
            raise SystemExit(f"taskgrasp: error: run_tasks {unknown} have no entry in tasks; "
                             f"tasks: {', '.join(cfg.tasks)}")  # fmt: skip
        tasks = list(cfg.run_tasks or cfg.tasks)
        tools = {task: load_task(task).tool for task in tasks}
        dists = {task: _disturbances(tables["twc"], tables["tms"], task, bool(cfg.follow_motion),
                                     str(cfg.mode)) for task in tasks}  # fmt: skip
        pert = OmegaConf.to_container(cfg.perturbation, resolve=True)
        mus = [("main", float(cfg.mu))] + [(f"mu={float(m):g}", float(m))
                                          for m in cfg.sensitivity.mu
                                          if float(m) != float(cfg.mu)]  # fmt: skip
        planning = OmegaConf.to_container(cfg.planning, resolve=True)
        jobs = [dict(task=task, tool=tools[task], grasp_type=cfg.tasks[task], hand=cfg.hand,
                     planning=planning, seed=int(cfg.seed), mu=mu, plan=label)
                for label, mu in mus for task in tasks]  # fmt: skip
        t_plan = time.perf_counter()
        planned = run_jobs(plan_job, jobs, int(cfg.n_jobs))
        for p in planned:  # the weight the lift before the task asks of the budget
            p["weight_N"] = float(get_object(tools[p["task"]]).mass * 9.81)
        plans = _variants(cfg, planned)
        plan_wall = time.perf_counter() - t_plan
        t_exec = time.perf_counter()
        cres = run_units(_calibration_units(cfg, plans, tools, params), int(cfg.n_jobs))
        _calibrate(plans, {(r.rows[0]["task"], r.rows[0]["plan"], r.rows[0]["grasp"]): r.rows[0]
                           for r in cres})  # fmt: skip
        hres = run_units(_holds_units(cfg, plans, tools, params), int(cfg.n_jobs))
        holds_rows = {(r.rows[0]["task"], r.rows[0]["plan"], r.rows[0]["grasp"]): r.rows[0]
                      for r in hres}  # fmt: skip
        pos_mm, deg = (float(x) for x in cfg.slip.primary)
        holds = {k: bool(rethreshold([v["success"]], [v["max_slip_mm"]], [v["max_slip_deg"]],
                                     pos_mm, deg)[0]) for k, v in holds_rows.items()}  # fmt: skip
        units = _task_units(cfg, plans, tools, params, pert, dists, holds)
        results = run_units(units, int(cfg.n_jobs))
        exec_wall = time.perf_counter() - t_exec
        trials = _primary([r for res in results for r in res.rows], cfg)
        rng = np.random.default_rng(unit_seed(int(cfg.seed), "bootstrap"))
        n_boot = int(cfg.bootstrap)
        table1 = _table1(trials, plans, holds, rng, n_boot)
        comparison = _comparison(trials, plans, holds, rng, n_boot)
        grid = [tuple(float(x) for x in g) for g in cfg.slip.grid]
        run.log_table(table1, "table1_task_execution")
        run.log_table(comparison, "task_vs_epsilon")
        run.log_table(_sens_slip(trials, plans, holds, grid, rng, n_boot), "sensitivity_slip")
        run.log_table(_sens_runs(trials, plans, holds, cfg, rng, n_boot),
                      "sensitivity_pose_mu")  # fmt: skip
        grasps = _grasp_rows(plans, holds, holds_rows)
        run.log_table(grasps, "planned_grasps")
        run.log_table(trials, "trials")
        fails = (trials[~trials.success].groupby(["task", "arm", "condition", "failure", "phase"])
                 .size().rename("trials").reset_index())  # fmt: skip
        run.log_table(fails, "failure_reasons")
        n = len(trials) + len(hres)
        exec_s = sum(r.seconds for r in results) + sum(r.seconds for r in hres)
        ov = table1[table1.task == "overall"].set_index("planning")
        co = comparison.set_index("task").loc["overall"]
        metrics = {
            "task_based_success": ov.success_sim["task-based"],
            "epsilon_based_success": ov.success_sim["epsilon-based"],
            "task_based_zero_wrench": ov.zero_wrench_success_sim["task-based"],
            "epsilon_based_zero_wrench": ov.zero_wrench_success_sim["epsilon-based"],
            "task_based_wrench_effect": ov.wrench_effect["task-based"],
            "epsilon_based_wrench_effect": ov.wrench_effect["epsilon-based"],
            "paired_difference": co.difference, "paired_difference_lo": co.diff_lo,
            "paired_difference_hi": co.diff_hi, "mcnemar_p": co.mcnemar_p,
            "wrench_attributable_difference": co.wrench_attributable_difference,
            "grasps_not_holding": int(grasps.holds.eq(False).sum()),
            "trials": n, "seconds_per_trial": exec_s / max(n, 1),
            "plan_seconds": plan_wall, "execution_seconds": exec_wall,
            "wall_seconds": time.perf_counter() - t0,
        }  # fmt: skip
        for task in tasks:
            s = table1[table1.task == task].set_index("planning").success_sim
            metrics[f"{task}_task_based"] = s["task-based"]
            metrics[f"{task}_epsilon_based"] = s["epsilon-based"]
        run.log_metrics({k: float(v) for k, v in metrics.items()})
        shown = table1[table1.planning != SAME]
        labels = [f"{r.task}\n{r.planning}" for r in shown.itertuples()]
        run.log_figure(plot_success_bars(labels, shown.success_sim, shown.dissertation_real,
                                         ours_label="ours (SIMULATED)",
                                         theirs_label="dissertation (real robot)",
                                         title="Task execution success (Table 1)"),
                       "task_success_bars")  # fmt: skip
        main_w = [r for r in results if r.rows and r.rows[0]["condition"] == "wrench"
                  and r.rows[0]["plan"] == "main"]  # fmt: skip
        traces = pick_traces([t for r in main_w for t in r.traces])
        p = ExecutionParams(**params)
        run.log_figure(
            plot_slip_traces(
                traces, pos_tol=p.pos_tol, angle_tol_deg=p.angle_tol_deg, title="task execution"
            ),
            "task_slip_over_time",
        )
        strips = {f"{r.name} (trial {r.frames_trial})": r.frames for r in main_w if r.frames}
        if strips:
            run.log_figure(plot_frame_strip(strips, "task-based grasp"), "task_frames")
        with pd.option_context("display.width", 200, "display.max_columns", 40):
            print(grasps.to_string(index=False, float_format="%.3f"))
            print(table1.to_string(index=False, float_format="%.2f"))
            print(comparison.to_string(index=False, float_format="%.3f"))
        print(
            f"{n} trials, {exec_s / max(n, 1):.2f} s/trial executing, planning {plan_wall:.1f} s,"
            f" executing {exec_wall:.1f} s, wall {time.perf_counter() - t0:.1f} s"
        )


if __name__ == "__main__":
    main()
