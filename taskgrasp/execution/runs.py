"""Trials of planned grasps executed in dynamics: the units of Tables 1 and 5 (SIMULATED).

A *unit* is one planned grasp executed ``trials`` times, each trial with its own seeded
:class:`~taskgrasp.execution.executor.Perturbation` draw: a lift-and-hold on a table (Table 5) or a
recorded task replayed after the lift (Table 1). Units are independent, so they run in worker
processes (each with its own pybullet clients).

Grasps come from :func:`taskgrasp.planning.plan` (the thumb-constrained planner). The
task-based and epsilon-based grasps of a task come from **one** search ranked two ways (task
wrench coverage ``Q`` vs epsilon), as in dissertation 4.4: "the grasps were searched and
evaluated by the epsilon quality measure and our proposed quality measure".
"""

from __future__ import annotations

import time
import zlib
from dataclasses import dataclass, field

import numpy as np

from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object
from taskgrasp.planning import plan
from taskgrasp.planning.evaluate import table_support
from taskgrasp.planning.plan import PlannedGrasp
from taskgrasp.planning.select import rank as rank_grasps

from .executor import ExecutionParams, Executor, Perturbation

__all__ = [
    "TABLE1",
    "TABLE5",
    "TABLE5_TYPES",
    "Unit",
    "UnitResult",
    "pick_reachable",
    "plan_task_grasps",
    "run_unit",
    "run_units",
    "unit_seed",
]

#: Dissertation Table 1: success rate (task-based, epsilon-based) on the real robot, 10 trials.
TABLE1 = {
    "mouse_sliding": (0.60, 0.40),
    "plug_insertion": (0.80, 0.70),
    "bulb_screwing": (0.70, 0.20),
}
#: Dissertation Table 5: lift success per object on the real robot (10 trials each, 79% overall).
TABLE5 = {
    "beer_bottle": 1.0, "headphones": 1.0, "mug": 0.8, "frying_pan": 0.9, "square_bowl": 0.7,
    "cup": 1.0, "power_drill": 0.8, "torus": 0.7, "onion": 0.6, "spoon": 0.4,
}  # fmt: skip
TABLE5_OVERALL = 0.79
#: Grasp types of Table 5's objects: power except the bowl, tape and onion (precision) and the
#: spoon (pinch), dissertation 6.4.3. The ring-shaped tape is the library's ``torus``.
TABLE5_TYPES = {
    "beer_bottle": "power", "headphones": "power", "mug": "power", "frying_pan": "power",
    "square_bowl": "precision", "cup": "power", "power_drill": "power", "torus": "precision",
    "onion": "precision", "spoon": "lateral_pinch",
}  # fmt: skip


def unit_seed(seed: int, *names) -> list[int]:
    """A seed sequence of ``seed`` and the crc32 of each name (independent per unit)."""
    return [int(seed)] + [zlib.crc32(str(n).encode()) for n in names]


@dataclass
class Unit:
    """One planned grasp and how to execute it.

    ``disturbances``: ``None`` for lift trials, else one
    :class:`~taskgrasp.execution.executor.TaskDisturbance` per trial (cycled).
    """

    name: str
    hand: str
    object: str
    grasp: object
    trials: int
    seed: list
    support: str = "table"
    perturbation: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    disturbances: list | None = None
    meta: dict = field(default_factory=dict)
    render: tuple | None = None
    frames: int = 0


@dataclass
class UnitResult:
    """Rows (one per trial, with the unit's ``meta``), traces and frames of one unit."""

    name: str
    rows: list
    traces: list
    frames: list
    seconds: float
    frames_trial: int = -1


def run_unit(unit: Unit) -> UnitResult:
    """Execute ``unit.trials`` trials of ``unit.grasp`` (trial ``i`` draws from a generator
    seeded by ``unit.seed + [i]``). Frames (``unit.frames``) are kept of the first successful
    trial, else of trial 0 (``frames_trial``)."""

    t0 = time.perf_counter()
    hand = HANDS[unit.hand]()
    obj = get_object(unit.object)
    pert = Perturbation(**unit.perturbation)
    rows, traces, frames = [], [], []
    frames_ok, frames_trial = False, -1
    with Executor(hand, ExecutionParams(**unit.params), render=unit.render) as ex:
        for i in range(unit.trials):
            draw = pert.sample(np.random.default_rng(unit.seed + [i]))
            dist = None
            if unit.disturbances:
                dist = unit.disturbances[i % len(unit.disturbances)]
            # frames of every trial until one succeeds (the strip shows a whole execution)
            want = unit.frames if not (frames and frames_ok) else 0
            res = ex.execute(obj, unit.grasp, draw=draw, disturbance=dist, support=unit.support,
                             frames=want)  # fmt: skip
            row = {**unit.meta, "unit": unit.name, "trial": i,
                   "disturbance": dist.name if dist is not None else ""}  # fmt: skip
            row.update(res.summary())
            rows.append(row)
            traces.append({"unit": unit.name, "trial": i, "times": res.times,
                           "position": res.slip_position, "angle": res.slip_angle,
                           "phase": res.phase_trace, "success": res.success,
                           "failure": res.failure})  # fmt: skip
            if res.frames and not frames_ok:
                frames, frames_ok = res.frames, res.success
                frames_trial = i
    return UnitResult(unit.name, rows, traces, frames, time.perf_counter() - t0, frames_trial)


def run_units(units: list, n_jobs: int = 1, progress: bool = False) -> list:
    """:func:`run_unit` of each unit, in ``n_jobs`` spawned processes (results in order)."""
    if n_jobs <= 1 or len(units) <= 1:
        it = units
        if progress:
            from tqdm.auto import tqdm

            it = tqdm(units, desc="execution units", disable=None)
        return [run_unit(u) for u in it]
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(min(n_jobs, len(units)), mp_context=mp.get_context("spawn")) as pool:
        return list(pool.map(run_unit, units))


def pick_reachable(hand, obj, grasps, support: str = "table"):
    """``(index, grasp)`` of the first of ``grasps`` whose pre-grasp does not overlap the object
    or the table at the nominal pose (a robot would not try an approach from under the table),
    or ``(None, None)``."""

    with Executor(hand) as ex:
        for i, g in enumerate(grasps):
            if ex.reach_failure(obj, g, support=support) is None:
                return i, g
    return None, None


def plan_task_grasps(object_name: str, task: str, *, hand: str = "barrett", grasp_type=None,
                     planner: str = "thumb_refine", max_labels: int | None = None,
                     top_n: int = 5, seed: int = 0, store=None) -> dict:  # fmt: skip
    """The task-based (max coverage) and epsilon-based (max epsilon) grasps of one search.

    Returns ``{"coverage": [PlannedGrasp-like, ...], "epsilon": [...], "evaluations": n,
    "seconds": s}``, best first.
    """

    t0 = time.perf_counter()
    res = plan(object_name, hand, task=task, grasp_type=grasp_type, planner=planner,
               rank="coverage", top_n=top_n, seed=seed, max_labels=max_labels,
               store=store)  # fmt: skip
    good = [e for e in res.evaluations if e.scored and e.force_closure]
    out = {"coverage": list(res.grasps), "evaluations": res.n_evaluations}
    order = rank_grasps(good, "epsilon")[:top_n]
    out["epsilon"] = [
        PlannedGrasp(
            hand=res.grasps[0].hand if res.grasps else hand,
            object=object_name,
            task=task,
            grasp_type=grasp_type,
            rank=r,
            T_object_wrist=good[i].T_object_wrist,
            q_start=good[i].q_start,
            q=good[i].q,
            contacts=good[i].contacts,
            epsilon=good[i].epsilon,
            volume=good[i].volume,
            coverage=good[i].coverage,
            effort=float("nan"),
            force_closure=good[i].force_closure,
            palm_contact=good[i].palm_contact,
            evaluation=good[i].index,
            meta=dict(good[i].meta),
        )  # fmt: skip
        for r, i in enumerate(order)
    ]
    out["seconds"] = time.perf_counter() - t0
    return out


# ---------------------------------------------------------------------------- jobs
def _grasp_row(g) -> dict:
    return {
        "epsilon": float(g.epsilon), "coverage": float(g.coverage),
        "palm_contact": bool(g.palm_contact), "contacts": len(g.contacts),
    }  # fmt: skip


def lift_job(args: dict) -> dict:
    """Plan one object (no task, rank epsilon) and lift the first reachable grasp.

    ``args``: ``object``, ``grasp_type``, ``hand``, ``planning`` (plan keywords), ``trials``,
    ``seed``, ``perturbation``, ``params``, ``render``, ``frames``. Returns ``{"plan": row,
    "result": UnitResult or None}``.
    """

    name, gtype = args["object"], args["grasp_type"]
    t0 = time.perf_counter()
    # the planner knows the table the object rests on (its design frame, z up, as executed)
    res = plan(name, args["hand"], task=None, grasp_type=gtype, rank="epsilon", seed=args["seed"],
               support=table_support(get_object(name)), **args["planning"])  # fmt: skip
    plan_s = time.perf_counter() - t0
    row = {"object": name, "grasp_type": gtype, "planned": len(res.grasps),
           "evaluations": res.n_evaluations, "plan_s": plan_s}  # fmt: skip
    idx, g = pick_reachable(HANDS[args["hand"]](), get_object(name), res.grasps, "table")
    row["chosen_rank"] = -1 if idx is None else idx
    if g is None:
        row["note"] = (
            "the planner returned no force-closure grasp"
            if not res.grasps
            else "no planned grasp reachable from above the table"
        )
        return {"plan": row, "result": None}
    row.update(_grasp_row(g))
    unit = Unit(name, args["hand"], name, g, args["trials"], unit_seed(args["seed"], name),
                "table", args["perturbation"], args["params"],
                meta={"object": name, "grasp_type": gtype},
                render=args.get("render"), frames=args.get("frames", 0))  # fmt: skip
    return {"plan": row, "result": run_unit(unit)}


def task_job(args: dict) -> dict:
    """Plan one task's tool once, rank by coverage and by epsilon, execute both grasps.

    ``args``: ``task``, ``tool``, ``grasp_type``, ``hand``, ``planning``, ``trials``, ``seed``,
    ``perturbation``, ``params``, ``disturbances`` (list of TaskDisturbance), ``render``,
    ``frames``. Returns ``{"plans": [rows], "results": [UnitResult, ...]}``.
    """
    task, tool = args["task"], args["tool"]
    planned = plan_task_grasps(tool, task, hand=args["hand"], grasp_type=args["grasp_type"],
                               seed=args["seed"], **args["planning"])  # fmt: skip
    plans, results = [], []
    for by, label in (("coverage", "task-based"), ("epsilon", "epsilon-based")):
        grasps = planned[by]
        row = {"task": task, "tool": tool, "planning": label, "ranked_by": by,
               "evaluations": planned["evaluations"], "plan_s": planned["seconds"]}  # fmt: skip
        if not grasps:
            row["note"] = "the search found no force-closure grasp"
            plans.append(row)
            continue
        g = grasps[0]
        row.update(_grasp_row(g))
        plans.append(row)
        unit = Unit(f"{task}/{label}", args["hand"], tool, g, args["trials"],
                    unit_seed(args["seed"], task), "none", args["perturbation"], args["params"],
                    disturbances=args["disturbances"],
                    meta={"task": task, "planning": label},
                    render=args.get("render"), frames=args.get("frames", 0))  # fmt: skip
        results.append(run_unit(unit))
    return {"plans": plans, "results": results}


def run_jobs(fn, jobs: list, n_jobs: int = 1) -> list:
    """``fn(job)`` for each job, in ``n_jobs`` spawned processes (results in job order)."""
    if n_jobs <= 1 or len(jobs) <= 1:
        return [fn(j) for j in jobs]
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(min(n_jobs, len(jobs)), mp_context=mp.get_context("spawn")) as pool:
        return list(pool.map(fn, jobs))
