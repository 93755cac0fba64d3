"""Trials of planned grasps executed in dynamics: the units of Tables 1 and 5 (SIMULATED).

A *unit* is one planned grasp executed under one condition, ``trials`` times: a lift-and-hold
on a table (Table 5), a recorded task replayed after the lift (Table 1), the same replay with
the wrench set to zero (the zero-wrench control), or the *holds* check (one lift and hold with
no perturbation and no task). Units are independent, so they run in worker processes (each
with its own pybullet clients).

**Paired seeds.** Trial ``i`` of every unit of one task (or object) draws its perturbation
from a generator seeded by ``unit_seed(seed, task) + [i]`` and replays demonstration
``i mod n_demonstrations``: seed ``i`` gives every grasp and every condition of the task the
same object pose error and the same recorded task, so outcomes pair up by seed.

Grasps come from :func:`taskgrasp.planning.plan` (the thumb-constrained planner). The
task-based and epsilon-based grasps of a task come from **one** search ranked two ways (task
wrench coverage ``Q`` vs epsilon), as in dissertation 4.4: "the grasps were searched and
evaluated by the epsilon quality measure and our proposed quality measure". Each arm keeps its
top ``n`` distinct candidates (:func:`arm_grasps`); a candidate in both arms' lists is the
*same grasp*, an outcome of its own.

**Slip tolerance.** Each trial records its largest slip (``max_slip_mm``, ``max_slip_deg``,
from the slip trace sampled at ``record_hz``). Executed with a loose *recording* tolerance,
the outcome at any tighter tolerance is ``success and max_slip <= tolerance``
(:func:`rethreshold`): the trace up to the first excess is the same in both runs, so no
re-simulation is needed.
"""

from __future__ import annotations

import time
import zlib
from dataclasses import dataclass, field, replace

import numpy as np

from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import get_object
from taskgrasp.planning import plan
from taskgrasp.planning.evaluate import table_support
from taskgrasp.planning.plan import PlannedGrasp
from taskgrasp.planning.select import rank as rank_grasps

from .executor import (
    ExecutionInputError,
    ExecutionParams,
    Executor,
    Perturbation,
    TaskDisturbance,
)

__all__ = [
    "ARMS",
    "N_FINGERS",
    "TABLE1",
    "TABLE5",
    "TABLE5_TYPES",
    "Unit",
    "UnitResult",
    "arm_grasps",
    "CALIBRATION_TIP_FORCE",
    "budget_tip_force",
    "calibrated_tip_force",
    "check_execution_params",
    "distinct_grasps",
    "judged",
    "lift_job",
    "pair_grasps",
    "pick_reachable",
    "plan_job",
    "plan_task_grasps",
    "rethreshold",
    "run_jobs",
    "run_unit",
    "run_units",
    "unit_seed",
    "zero_wrench",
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
#: The two arms of Table 1 and the ranking behind each.
ARMS = {"task-based": "coverage", "epsilon-based": "epsilon"}
#: Fingers of each hand sharing a force budget ``k`` (Barrett: three fingertips).
N_FINGERS = {"barrett": 3, "shadow": 5, "parallel_jaw": 2}


def unit_seed(seed: int, *names) -> list[int]:
    """A seed sequence of ``seed`` and the crc32 of each name (independent per task/object)."""
    return [int(seed)] + [zlib.crc32(str(n).encode()) for n in names]


def budget_tip_force(k: float, hand: str = "barrett", k_scale: float = 1.0) -> float:
    """Force budget per fingertip, N: ``k_scale * k / n_fingers`` (the hand's total force
    ``k_scale * k``, the scale at which coverage ``Q(G, k)`` was computed)."""
    if not (np.isfinite(k) and k > 0 and np.isfinite(k_scale) and k_scale > 0):
        raise ValueError(f"budget: k and k_scale must be positive; found k={k!r}, {k_scale!r}")
    if hand not in N_FINGERS:
        raise ValueError(f"budget: hand {hand!r} has no finger count; known: {list(N_FINGERS)}")
    return float(k_scale) * float(k) / N_FINGERS[hand]


#: Fingertip force (N) of the calibration hold: the squeeze is linear in the budget
#: (tests/execution/test_executor_wrench.py), so one hold at the hand's own limit gives the
#: squeeze per N of fingertip force of each grasp.
CALIBRATION_TIP_FORCE = 20.0


def calibrated_tip_force(k_total: float, squeeze: float,
                         at: float = CALIBRATION_TIP_FORCE) -> float:  # fmt: skip
    """Fingertip force (N) that makes a grasp's squeeze (total hand-object normal force)
    equal ``k_total``, from its squeeze ``squeeze`` (N) measured at fingertip force ``at``
    (N); NaN when the calibration hold measured no squeeze (the object fell out)."""
    if not (np.isfinite(squeeze) and squeeze > 0):
        return float("nan")
    return float(k_total) * float(at) / float(squeeze)


def check_execution_params(params: dict, slip_tolerances) -> ExecutionParams:
    """Validate an experiment's ExecutionParams overrides before any planning.

    ``params`` must not set ``friction`` (the experiments' ``mu`` sets the planner's and the
    executor's friction together); every ``(mm, deg)`` of ``slip_tolerances`` must lie within
    the recording tolerance ``pos_tol`` / ``angle_tol_deg`` (a trial stops recording beyond
    it, so looser tolerances cannot be judged post hoc). Raises ExecutionInputError.
    """
    if "friction" in params:
        raise ExecutionInputError(
            "params.friction is set by mu (the planner's and the executor's friction); found "
            f"params.friction={params['friction']}. Use mu=... instead."
        )
    p = ExecutionParams(**params)
    rec_mm, rec_deg = 1e3 * p.pos_tol, p.angle_tol_deg
    for mm, deg in slip_tolerances:
        if float(mm) > rec_mm + 1e-9 or float(deg) > rec_deg + 1e-9:
            raise ExecutionInputError(
                f"slip tolerance ({float(mm):g} mm, {float(deg):g} deg) is looser than the "
                f"recording tolerance params.pos_tol={p.pos_tol} m / params.angle_tol_deg="
                f"{p.angle_tol_deg}; raise params.pos_tol / params.angle_tol_deg."
            )
    return p


def zero_wrench(dist: TaskDisturbance) -> TaskDisturbance:
    """The zero-wrench control of ``dist``: the same times and wrist motion (``T_task_tool``),
    the replayed wrench set to zero (gravity and inertia still come from the simulation)."""
    return replace(dist, name=f"{dist.name}/zero-wrench", wrench=np.zeros_like(dist.wrench))


def rethreshold(success, max_slip_mm, max_slip_deg, pos_mm: float, angle_deg: float):
    """(n,) bool: the outcomes at a slip tolerance of ``pos_mm`` / ``angle_deg`` no looser
    than the one the trials were executed with (module docstring). NaN slips (no trace: an
    unreachable trial) keep their outcome."""
    s = np.asarray(success, bool)
    p = np.nan_to_num(np.asarray(max_slip_mm, float), nan=0.0)
    a = np.nan_to_num(np.asarray(max_slip_deg, float), nan=0.0)
    return s & (p <= pos_mm) & (a <= angle_deg)


# ---------------------------------------------------------------------------- units
@dataclass
class Unit:
    """One planned grasp and how to execute it.

    ``perturbation``: keywords of :class:`~taskgrasp.execution.executor.Perturbation`, or
    ``None`` for no error (:meth:`Perturbation.none`, the holds check). ``disturbances``:
    ``None`` for lift trials, else one
    :class:`~taskgrasp.execution.executor.TaskDisturbance` per trial (trial ``i`` replays
    ``disturbances[i % len]``). ``params``: keywords of ExecutionParams (a dict, so new fields
    pass through).
    """

    name: str
    hand: str
    object: str
    grasp: object
    trials: int
    seed: list
    support: str = "table"
    perturbation: dict | None = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    disturbances: list | None = None
    meta: dict = field(default_factory=dict)
    render: tuple | None = None
    frames: int = 0

    def draw(self, i: int):
        """The perturbation of trial ``i`` (the same for every unit with this ``seed``)."""
        if self.perturbation is None:
            return Perturbation.none()
        return Perturbation(**self.perturbation).sample(np.random.default_rng(self.seed + [i]))

    def disturbance(self, i: int):
        """The task replayed in trial ``i`` (None: lift and hold only)."""
        return self.disturbances[i % len(self.disturbances)] if self.disturbances else None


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
    """Execute ``unit.trials`` trials of ``unit.grasp`` (trial ``i``: :meth:`Unit.draw` and
    :meth:`Unit.disturbance`). Frames (``unit.frames``) are kept of the first successful
    trial, else of trial 0 (``frames_trial``)."""
    t0 = time.perf_counter()
    hand = HANDS[unit.hand]()
    obj = get_object(unit.object)
    rows, traces, frames = [], [], []
    frames_ok, frames_trial = False, -1
    with Executor(hand, ExecutionParams(**unit.params), render=unit.render) as ex:
        for i in range(unit.trials):
            draw, dist = unit.draw(i), unit.disturbance(i)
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
    return run_jobs(run_unit, units, n_jobs)


def run_jobs(fn, jobs: list, n_jobs: int = 1) -> list:
    """``fn(job)`` for each job, in ``n_jobs`` spawned processes (results in job order)."""
    if n_jobs <= 1 or len(jobs) <= 1:
        return [fn(j) for j in jobs]
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(min(n_jobs, len(jobs)), mp_context=mp.get_context("spawn")) as pool:
        return list(pool.map(fn, jobs))


def pick_reachable(hand, obj, grasps, support: str = "table"):
    """``(index, grasp)`` of the first of ``grasps`` whose pre-grasp does not overlap the object
    or the table at the nominal pose (a robot would not try an approach from under the table),
    or ``(None, None)``."""
    with Executor(hand) as ex:
        for i, g in enumerate(grasps):
            if ex.reach_failure(obj, g, support=support) is None:
                return i, g
    return None, None


# ---------------------------------------------------------------------------- task grasps
def _same_candidate(a, b) -> bool:
    return bool(
        np.allclose(a.T_object_wrist, b.T_object_wrist, atol=1e-9)
        and np.allclose(a.q, b.q, atol=1e-9)
    )


def distinct_grasps(grasps: list, n: int | None = None) -> list:
    """The first ``n`` of ``grasps`` (best first) with duplicates removed: the same
    evaluation index, or an identical candidate (wrist pose and joints) evaluated twice."""
    out = []
    for g in grasps:
        if any(g.evaluation == h.evaluation or _same_candidate(g, h) for h in out):
            continue
        out.append(g)
        if n is not None and len(out) >= n:
            break
    return out


def plan_task_grasps(object_name: str, task: str, *, hand: str = "barrett", grasp_type=None,
                     planner: str = "thumb_refine", max_labels: int | None = None,
                     top_n: int = 5, seed: int = 0, mu: float = 0.9, m: int = 8,
                     store=None) -> dict:  # fmt: skip
    """The task-based (max coverage) and epsilon-based (max epsilon) grasps of one search.

    Returns ``{"coverage": [PlannedGrasp, ...], "epsilon": [...], "k0": N, "evaluations": n,
    "seconds": s}``, each list best first, distinct (:func:`distinct_grasps`), at most
    ``top_n`` long; ``k0`` is the task's ``min(max ||f||, f_max)`` (eq. 4.10) at which the
    coverage was computed.
    """
    t0 = time.perf_counter()
    res = plan(object_name, hand, task=task, grasp_type=grasp_type, planner=planner,
               rank="coverage", top_n=4 * top_n, seed=seed, max_labels=max_labels,
               store=store, mu=mu, m=m)  # fmt: skip
    good = [e for e in res.evaluations if e.scored and e.force_closure]
    order = rank_grasps(good, "epsilon")[: 4 * top_n] if good else []
    by_eps = [
        PlannedGrasp.from_evaluation(
            good[i], hand=res.hand, object=object_name, task=task, grasp_type=res.grasp_type, rank=r
        )  # fmt: skip
        for r, i in enumerate(order)
    ]
    return {
        "coverage": distinct_grasps(res.grasps, top_n),
        "epsilon": distinct_grasps(by_eps, top_n),
        "k0": float(res.task_wrenches.k0) if res.task_wrenches is not None else float("nan"),
        "evaluations": res.n_evaluations,
        "seconds": time.perf_counter() - t0,
    }


def arm_grasps(planned: dict, n: int) -> list[dict]:
    """The distinct grasps of both arms' top ``n`` (:func:`plan_task_grasps` output).

    Returns one dict per distinct grasp: ``grasp``, ``evaluation``, ``rank_task`` (rank in
    the task-based list, -1 if absent), ``rank_epsilon`` and ``shared`` (in both lists: the
    *same grasp*), ordered task-based first.
    """
    out: list[dict] = []
    for by, key in (("coverage", "rank_task"), ("epsilon", "rank_epsilon")):
        for r, g in enumerate(planned[by][:n]):
            hit = next((e for e in out if e["evaluation"] == g.evaluation
                        or _same_candidate(e["grasp"], g)), None)  # fmt: skip
            if hit is None:
                hit = {"grasp": g, "evaluation": int(g.evaluation), "rank_task": -1,
                       "rank_epsilon": -1}  # fmt: skip
                out.append(hit)
            hit[key] = r
    for e in out:
        e["shared"] = e["rank_task"] >= 0 and e["rank_epsilon"] >= 0
    return out


def plan_job(args: dict) -> dict:
    """Worker: :func:`plan_task_grasps` of ``args["tool"]`` / ``args["task"]`` (keywords
    ``hand``, ``grasp_type``, ``seed``, ``mu``, ``m`` and ``planning``), with ``args``'s
    ``task`` and ``plan`` echoed."""
    planned = plan_task_grasps(args["tool"], args["task"], hand=args["hand"],
                               grasp_type=args["grasp_type"], seed=args["seed"], mu=args["mu"],
                               m=args.get("m", 8), **args["planning"])  # fmt: skip
    return {"task": args["task"], "plan": args["plan"], "mu": args["mu"], **planned}


# ---------------------------------------------------------------------------- lift jobs
def _grasp_row(g) -> dict:
    return {
        "epsilon": float(g.epsilon), "coverage": float(g.coverage),
        "palm_contact": bool(g.palm_contact), "contacts": len(g.contacts),
        "evaluation": int(g.evaluation),
    }  # fmt: skip


def lift_job(args: dict) -> dict:
    """Plan one object (no task, rank epsilon), check that the first reachable grasp holds,
    lift it ``trials`` times.

    ``args``: ``object``, ``grasp_type``, ``hand``, ``planning`` (plan keywords, ``mu``
    among them), ``trials``, ``seed``, ``perturbation``, ``params``, ``render``, ``frames``.
    Returns ``{"plan": row, "holds": UnitResult or None, "result": UnitResult or None}``:
    ``result`` None when no grasp was planned or none is reachable from above the table.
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
        row["outcome"] = "no grasp" if not res.grasps else "unreachable"
        row["note"] = (
            "the planner returned no force-closure grasp"
            if not res.grasps
            else "no planned grasp reachable from above the table"
        )
        return {"plan": row, "holds": None, "result": None}
    row.update(_grasp_row(g))
    seed = unit_seed(args["seed"], name)
    meta = {"object": name, "grasp_type": gtype}
    holds = run_unit(Unit(f"{name}/holds", args["hand"], name, g, 1, seed, "table", None,
                          args["params"], meta={**meta, "condition": "holds"}))  # fmt: skip
    row["holds"] = bool(holds.rows[0]["success"])
    row["outcome"] = "executed" if row["holds"] else "does not hold"
    unit = Unit(name, args["hand"], name, g, args["trials"], seed, "table",
                args["perturbation"], args["params"], meta={**meta, "condition": "lift"},
                render=args.get("render"), frames=args.get("frames", 0))  # fmt: skip
    return {"plan": row, "holds": holds, "result": run_unit(unit)}


def pair_grasps(entries: list[dict], holds: dict | None = None) -> list[tuple]:
    """Rank-matched pairs ``(task-based, epsilon-based)`` of :func:`arm_grasps` entries.

    Each arm's grasps that are not the same grasp (``shared``) and hold (``holds[evaluation]``,
    default all), in rank order; pair ``j`` = the ``j``-th of each arm (the longer arm's
    extra grasps stay unpaired).
    """
    ok = holds or {}

    def arm(key):
        es = [
            e for e in entries if e[key] >= 0 and not e["shared"] and ok.get(e["evaluation"], True)
        ]
        return sorted(es, key=lambda e: e[key])

    return list(zip(arm("rank_task"), arm("rank_epsilon"), strict=False))


def judged(trials, pos_mm: float, angle_deg: float):
    """``trials`` (a DataFrame with ``success_recorded``, ``failure_recorded``,
    ``max_slip_mm``, ``max_slip_deg``) with ``success`` and ``failure`` judged at the slip
    tolerance ``pos_mm`` / ``angle_deg`` (:func:`rethreshold`): a trial that passed the
    recording tolerance but not this one fails as ``slip``."""
    ok = rethreshold(trials.success_recorded, trials.max_slip_mm, trials.max_slip_deg, pos_mm,
                     angle_deg)  # fmt: skip
    rec = trials.failure_recorded.fillna("")
    fail = np.where(ok, "", np.where(rec != "", rec, "slip"))
    return trials.assign(success=ok, failure=fail)
