"""``plan``: object + task + hand + human cues -> ranked grasps (the planner's front door).

    from taskgrasp.planning import plan
    result = plan("mug", "barrett", task="mug_lift_pour", grasp_type="power", rank="coverage")
    result.grasps[0].T_object_wrist

Planners (:data:`PLANNERS`): ``thumb_grid`` (every thumb label x the 5-degree grid,
dissertation 6.3), ``thumb_refine`` (coarse-to-fine over the same grid, far fewer
evaluations), ``graspit_sa`` (the unconstrained GraspIt!-style simulated-annealing baseline;
``budget`` evaluations), ``antipodal`` (the parallel jaw: antipodal pad placements, ``budget``
evaluations). All are charged one evaluation per candidate.
"""

from __future__ import annotations

import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field

import numpy as np
from tqdm.auto import tqdm

from taskgrasp import paths
from taskgrasp.data.store import DatasetStore
from taskgrasp.kinematics.effort import grasp_motion_effort
from taskgrasp.models.hands import HANDS
from taskgrasp.models.objects import OBJECTS, get_object, resolve_object
from taskgrasp.models.objects.labels import ThumbLabels
from taskgrasp.recognition.type_mapping import BARRETT_TYPES, HUMAN_TO_BARRETT

from .annealing import anneal
from .antipodal import PAD_TORSION, antipodal_search, check_jaw_type
from .evaluate import Evaluation, Evaluator, TaskWrenches
from .finalists import rescore_finalists
from .inputs import load_arm, load_task, load_task_motion, resolve_labels
from .request import check_values
from .search import (
    WIDENING_PHASES,
    coarse_to_fine,
    grid_search,
    more_label_batches,
    score_key,
    spread_stage,
)
from .select import rank as rank_grasps
from .thumb import PlanningInputError, SearchGrid

__all__ = [
    "HAND_PLANNERS",
    "PLANNERS",
    "PlanInputs",
    "PlanResult",
    "PlannedGrasp",
    "build_evaluator",
    "check_request",
    "closed_grasps",
    "default_grid",
    "failure_advice",
    "motion_effort",
    "plan",
    "planned_grasps",
    "resolve_inputs",
    "resolve_type",
    "search",
]

PLANNERS = ("thumb_grid", "thumb_refine", "graspit_sa", "antipodal")
#: The planners that search from thumb labels.
THUMB_PLANNERS = ("thumb_grid", "thumb_refine")

#: Planners of each hand (the thumb planners need a thumb; the antipodal one a parallel jaw).
HAND_PLANNERS = {
    "barrett": ("thumb_grid", "thumb_refine", "graspit_sa"),
    "shadow": ("thumb_grid", "thumb_refine", "graspit_sa"),
    "parallel_jaw": ("antipodal",),
}

#: Hand registry keys by model name (for worker processes and tables).
_HAND_KEYS = {"barrett_bh8_280": "barrett", "shadow_hand": "shadow", "parallel_jaw": "parallel_jaw"}


@dataclass(frozen=True, eq=False)
class PlannedGrasp:
    """One ranked grasp (all poses in the object frame, metres and radians).

    ``label``/``sign``/``pitch``/``flexion``/``spread`` are the thumb-constrained coordinates
    (-1/NaN for the unconstrained baseline); ``effort`` is ``Q_e`` (NaN when not computed or
    unreachable); ``evaluation`` is the candidate's position in the planner's evaluation order.
    """

    hand: str
    object: str
    task: str | None
    grasp_type: str | None
    rank: int
    T_object_wrist: np.ndarray
    q_start: np.ndarray
    q: np.ndarray
    contacts: object
    epsilon: float
    volume: float
    coverage: float
    effort: float
    force_closure: bool
    palm_contact: bool
    evaluation: int
    meta: dict = field(default_factory=dict)

    @classmethod
    def from_evaluation(cls, e: Evaluation, *, hand: str, object: str, task: str | None,
                        grasp_type: str | None, rank: int,
                        effort: float = float("nan")) -> PlannedGrasp:  # fmt: skip
        """The planned grasp of a scored candidate ``e``, ranked ``rank``."""
        return cls(hand, object, task, grasp_type, rank, e.T_object_wrist, e.q_start, e.q,
                   e.contacts, e.epsilon, e.volume, e.coverage, float(effort), e.force_closure,
                   e.palm_contact, e.index, dict(e.meta))  # fmt: skip

    @property
    def label(self) -> int:
        return int(self.meta.get("label", -1))

    #: A planned grasp is a closed grasp (the renderers read ``failure`` like a GraspResult's).
    failure = None


@dataclass(eq=False)
class PlanResult:
    """Everything a plan produced.

    Attributes
    ----------
    grasps : list of PlannedGrasp
        The top ``top_n`` force-closure grasps, best first.
    evaluations : list of Evaluation
        Every evaluated candidate in evaluation order (the budget spent is its length).
    seconds : float
        Wall time of the search (s), selection and effort included.
    task_wrenches : TaskWrenches or None
    config : dict
        The plan's arguments (for provenance).
    obj : ObjectModel or None
        The object planned on (its mesh, frames and, for imported objects, file digest).
    labels : ThumbLabels or None
        The thumb labels the thumb planners searched (None for the other planners).
    """

    object: str
    hand: str
    task: str | None
    grasp_type: str | None
    planner: str
    rank: str
    grasps: list
    evaluations: list
    seconds: float
    task_wrenches: TaskWrenches | None = None
    config: dict = field(default_factory=dict)
    obj: object = None
    labels: ThumbLabels | None = None

    @property
    def n_evaluations(self) -> int:
        return len(self.evaluations)

    @property
    def evaluations_to_best(self) -> int:
        """Evaluations spent until the best grasp (by this plan's ranking) was first seen."""
        return self.grasps[0].evaluation + 1 if self.grasps else -1

    def rejections(self) -> Counter:
        """Why candidates got no score (plus ``not_force_closure`` and ``ok``)."""
        c = Counter()
        for e in self.evaluations:
            c[e.rejected or ("ok" if e.force_closure else "not_force_closure")] += 1
        return c

    def table(self):
        """The ranked grasps as a DataFrame (one row per grasp)."""
        import pandas as pd

        rows = []
        for g in self.grasps:
            m = g.meta
            rows.append(
                dict(rank=g.rank, label=g.label, sign=m.get("sign", 0),
                     pitch_deg=np.rad2deg(m.get("pitch", np.nan)),
                     flexion=m.get("flexion", np.nan), spread=m.get("spread", np.nan),
                     epsilon=g.epsilon, volume=g.volume, coverage=g.coverage, effort=g.effort,
                     palm=g.palm_contact, contacts=len(g.contacts), evaluation=g.evaluation)
            )  # fmt: skip
        return pd.DataFrame(rows)


def resolve_type(grasp_type: str | None) -> str | None:
    """A robot grasp type from a robot or human type name (Table 3)."""
    if grasp_type is None or grasp_type in BARRETT_TYPES:
        return grasp_type
    if grasp_type in HUMAN_TO_BARRETT:
        return HUMAN_TO_BARRETT[grasp_type]
    raise PlanningInputError(
        f"grasp type {grasp_type!r} is unknown; robot types: {', '.join(BARRETT_TYPES)}; "
        f"human types: {', '.join(HUMAN_TO_BARRETT)}"
    )


def _grid_chunk(args) -> list[Evaluation]:
    """Worker: stage 1 of the grid for some labels (a fresh process, its own pybullet)."""
    hand_key, obj, grasp_type, task, labels, grid, ids, both, sphere, support, mu, m = args
    ev = Evaluator(HANDS[hand_key](), obj, grasp_type, task, support=support, mu=mu, m=m)
    return grid_search(ev, labels, grid, label_ids=ids, both_directions=both,
                       search_spread=sphere, stage1_only=True)  # fmt: skip


def _parallel_grid(ev, labels, grid, ids, both, sphere, n_jobs, bar) -> list[Evaluation]:
    import multiprocessing as mp

    hand_key = _HAND_KEYS[ev.hand.name]
    chunks = [ids[i : i + 4] for i in range(0, len(ids), 4)]
    args = [(hand_key, ev.obj, ev.grasp_type, ev.task, labels, grid, c, both, sphere, ev.support,
             ev.mu, ev.m) for c in chunks]  # fmt: skip
    out = []
    with ProcessPoolExecutor(n_jobs, mp_context=mp.get_context("spawn")) as pool:
        for chunk in pool.map(_grid_chunk, args):
            out += chunk
            if bar is not None:
                bar.update(len(chunk))
    for i, e in enumerate(out):  # one evaluation order, as if run in one process
        e.index = i
    ev.n_evaluations = len(out)
    return out


def _effort(grasps, motion, arm) -> np.ndarray:
    out = np.full(len(grasps), np.nan)
    for i, g in enumerate(grasps):
        r = grasp_motion_effort(
            arm.spec, motion.times, motion.T_task_object, g.T_object_wrist,
            T_base_task=arm.T_base_task, T_flange_wrist=arm.T_flange_wrist,
            hand=arm.hand_payload, tool_mass=motion.tool_mass, wrench_object=motion.wrench,
            weights=list(arm.weights), max_step=arm.max_step,
        )  # fmt: skip
        out[i] = r.q_e if r.feasible else np.nan
    return out


# ---------------------------------------------------------------------------- stages
# plan() is the composition of the functions below, in this order.


@dataclass(frozen=True, eq=False)
class PlanInputs:
    """What one plan works on, resolved from its arguments (stage 2 of :func:`plan`).

    Attributes
    ----------
    object : str
        The object's library name (its thumb labels and task demonstrations go by it).
    hand_name : str
        The hand's registry key (``barrett``, ``shadow``).
    store : DatasetStore
        Where the labels, task wrenches and motions are read.
    obj : ObjectModel
        The object (object frame = world frame of the search).
    hand : HandModel
        A fresh model of the hand.
    robot_type : str or None
        The robot grasp type (a human type mapped by Table 3); None = unconstrained.
    f_max : float
        Hand force cap of k0 (N; ``inf`` = no cap).
    task_wrenches : TaskWrenches or None
        The task's down-sampled wrench cluster (None without a task).
    grid : SearchGrid
        The thumb grid of the thumb-constrained planners.
    labels : ThumbLabels or None
        The thumb labels of the thumb planners (None: read by :func:`search` from the store).
    labels_source : str
        Where the labels came from (a dataset ref, ``auto (...)``, ``transfer from ...``).
    """

    object: str
    hand_name: str
    store: DatasetStore
    obj: object
    hand: object
    robot_type: str | None
    f_max: float
    task_wrenches: TaskWrenches | None
    grid: SearchGrid
    labels: ThumbLabels | None = None
    labels_source: str = ""

    @property
    def sphere(self) -> bool:
        """Whether the grasp type is a sphere type (the thumb search also varies spread)."""
        return self.robot_type is not None and self.robot_type.endswith("sphere")


def check_request(
    object: str,
    hand: str,
    task: str | None,
    *,
    planner: str,
    rank: str | None,
    arm: str | None,
    top_n: int,
    n_jobs: int,
    budget: int,
    known_object: bool,
    grasp_type: str | None = None,
) -> str:
    """Stage 1: refuse a request that cannot be planned, before anything is loaded.

    Parameters
    ----------
    object, hand, task, planner, rank, arm, top_n, n_jobs, budget, grasp_type
        As in :func:`plan`.
    known_object : bool
        Whether the caller gave its own object model (then ``object`` only names it).

    Returns
    -------
    str
        The ranking to use: ``rank``, else ``coverage`` with a task and ``epsilon`` without.

    Raises
    ------
    PlanningInputError
        Naming the unknown object, hand or planner, a planner the hand cannot use (the
        parallel jaw plans with ``antipodal`` only, the hands with a thumb with the others), a
        power type for the parallel jaw (it has no palm), a count below 1, or an effort
        ranking without a task and an arm.
    """
    if not known_object and object not in OBJECTS:
        raise PlanningInputError(f"object {object!r} is unknown; objects: {', '.join(OBJECTS)}")
    if hand not in HAND_PLANNERS:
        raise PlanningInputError(
            f"hand {hand!r} is not plannable; hands: {', '.join(HAND_PLANNERS)}"
        )
    if planner not in PLANNERS:
        raise PlanningInputError(f"planner {planner!r} is unknown; planners: {', '.join(PLANNERS)}")
    if planner not in HAND_PLANNERS[hand]:
        why = "it has no thumb" if hand == "parallel_jaw" else "it is not a parallel jaw"
        raise PlanningInputError(
            f"planner {planner!r} cannot plan hand {hand!r} ({why}); use planner="
            f"{' or planner='.join(HAND_PLANNERS[hand])}"
        )
    if hand == "parallel_jaw" and grasp_type is not None:
        check_jaw_type(resolve_type(grasp_type))
    if top_n < 1 or n_jobs < 1 or budget < 1:
        raise PlanningInputError("top_n, n_jobs and budget must be >= 1")
    rank = rank or ("coverage" if task else "epsilon")
    if rank in ("weighted", "serial") and (arm is None or task is None):
        raise PlanningInputError(
            f"rank={rank} needs the motion effort: give a task and arm=puma560 (or another)"
        )
    return rank


def default_grid(hand: str) -> SearchGrid:
    """The thumb grid of ``hand``: 5-degree steps for the Barrett hand; eigengrasp amplitudes
    0..2 (flexion) and 0..1 (spread) in steps of 0.1 for the Shadow hand."""
    if hand == "barrett":
        return SearchGrid()
    return SearchGrid(flexion=(0.0, 2.0), flexion_step=0.1, spread=(0.0, 1.0), spread_step=0.1,
                      stage1_spread=0.5)  # fmt: skip


def resolve_inputs(
    object: str,
    hand: str,
    task: str | None,
    grasp_type: str | None,
    *,
    store=None,
    obj=None,
    f_max: float | None = None,
    twc_samples: int = 500,
    seed: int = 0,
    twc_ref: str | None = None,
    grid: SearchGrid | None = None,
    task_from: str | None = None,
    labels=None,
    labels_ref: str | None = None,
    planner: str | None = None,
) -> PlanInputs:
    """Stage 2: the object and hand models, the robot grasp type, the force cap and the task
    wrenches (read from the ``twc`` dataset, down-sampled to ``twc_samples`` with ``seed``).

    Arguments as in :func:`plan`; ``store`` defaults to the project's datasets folder, ``obj``
    to the library's model of ``object``, ``f_max`` to the hand's (else no cap), ``grid`` to
    :func:`default_grid`. For a thumb ``planner`` the thumb labels are resolved here too
    (:func:`~taskgrasp.planning.inputs.resolve_labels`), so a missing or foreign label set
    is refused before the search.
    """
    store = store or DatasetStore(paths.datasets_root())
    obj = obj if obj is not None else get_object(object)
    model = HANDS[hand]()
    robot_type = resolve_type(grasp_type)
    if f_max is None:
        f_max = float((model.extra or {}).get("f_max", np.inf))
    wrenches = None
    if task:
        wrenches = load_task(store, task, obj, f_max=f_max, n=twc_samples, seed=seed,
                             ref=twc_ref, task_from=task_from)  # fmt: skip
    grid = grid if grid is not None else default_grid(hand)
    found, source = None, ""
    if planner in THUMB_PLANNERS:
        found, source = resolve_labels(store, obj, labels, labels_ref=labels_ref, seed=seed)
    return PlanInputs(object, hand, store, obj, model, robot_type, f_max, wrenches, grid, found,
                      source)  # fmt: skip


def build_evaluator(
    inputs: PlanInputs, planner: str, *, support=None, mu: float = 0.9, m: int = 8
) -> Evaluator:
    """Stage 3: the evaluator every candidate goes through (closing, contacts, epsilon,
    coverage). ``graspit_sa`` searches without a grasp-type rule; the parallel jaw's pads are
    soft fingers (:data:`~taskgrasp.planning.antipodal.PAD_TORSION`); ``support``, ``mu`` and
    ``m`` as in :func:`plan`."""
    robot_type = None if planner == "graspit_sa" else inputs.robot_type
    torsion = PAD_TORSION if inputs.hand_name == "parallel_jaw" else None
    return Evaluator(inputs.hand, inputs.obj, robot_type, inputs.task_wrenches,
                     support=support, mu=mu, m=m, torsional_friction=torsion)  # fmt: skip


def search(
    ev: Evaluator,
    inputs: PlanInputs,
    planner: str,
    *,
    budget: int = 2000,
    seed: int = 0,
    labels_ref: str | None = None,
    max_labels: int | None = None,
    both_directions: bool = True,
    n_jobs: int = 1,
    progress: bool = False,
    widen: bool = True,
    widen_budget: float | None = None,
) -> list[Evaluation]:
    """Stage 4: run the planner and return every evaluated candidate in evaluation order.

    ``graspit_sa`` anneals ``budget`` evaluations, ``antipodal`` (the parallel jaw) evaluates
    up to ``budget`` antipodal pad placements
    (:func:`~taskgrasp.planning.antipodal.antipodal_search`, soft pads); the thumb planners
    search the grid over the thumb labels of the object (at most ``max_labels``, evenly
    spread), ``thumb_grid`` in ``n_jobs`` processes. Arguments as in :func:`plan`.

    ``thumb_refine`` widens when it finds no force closure (``widen``,
    :func:`~taskgrasp.planning.search.coarse_to_fine`): near misses, then the labels left out
    by ``max_labels`` in batches of ``max_labels``
    (:func:`~taskgrasp.planning.search.more_label_batches`), then ``widen_budget``
    evaluations of the full grid (default: as many as its first coarse pass).
    """
    bar = None
    if progress:
        desc = f"plan {inputs.object} {inputs.hand_name}"
        bar = tqdm(desc=desc, unit="cand", disable=None, mininterval=0.5)
    tick = bar.update if bar is not None else None
    grid, sphere = inputs.grid, inputs.sphere
    if planner == "graspit_sa":
        evals = anneal(ev, budget=budget, seed=seed, progress=tick)
    elif planner == "antipodal":
        check_jaw_type(ev.grasp_type)
        evals = antipodal_search(ev, np.random.default_rng(seed), budget=budget, progress=tick)
    else:
        labels = inputs.labels
        if labels is None:
            labels, _ = resolve_labels(inputs.store, inputs.obj, labels_ref=labels_ref, seed=seed)
        ids = list(range(len(labels)))
        if max_labels is not None and max_labels < len(ids):
            ids = [int(i) for i in np.linspace(0, len(ids) - 1, max_labels).round()]
        if planner == "thumb_refine":
            more = more_label_batches(labels, ids, len(ids)) if widen else []
            evals = coarse_to_fine(ev, labels, grid, label_ids=ids, both_directions=both_directions,
                                   search_spread=sphere, widen=widen, more_labels=more,
                                   widen_budget=widen_budget, progress=tick)  # fmt: skip
        elif n_jobs > 1:
            evals = _parallel_grid(ev, labels, grid, ids, both_directions, sphere, n_jobs, bar)
            if sphere:
                evals += spread_stage(ev, labels, evals, grid, 5, tick)
                for i, e in enumerate(evals):
                    e.index = i
        else:
            evals = grid_search(ev, labels, grid, label_ids=ids, both_directions=both_directions,
                                search_spread=sphere, progress=tick)  # fmt: skip
    if bar is not None:
        bar.close()
    return evals


def closed_grasps(evals: list[Evaluation]) -> list[Evaluation]:
    """Stage 5: the candidates that were scored and are force closure, in evaluation order."""
    return [e for e in evals if e.scored and e.force_closure]


def motion_effort(
    good: list[Evaluation],
    store,
    task: str | None,
    arm: str | None,
    *,
    effort_top: int = 10,
    twc_ref: str | None = None,
    tms_ref: str | None = None,
    obj=None,
    task_from: str | None = None,
) -> tuple[list[Evaluation], np.ndarray]:
    """Stage 6: the motion effort ``Q_e`` of the ``effort_top`` best grasps by coverage.

    Returns
    -------
    grasps : list of Evaluation
        ``good`` itself without an arm or a task; else its ``effort_top`` best by
        :func:`~taskgrasp.planning.search.score_key`, best first.
    effort : (len(grasps),) array
        ``Q_e`` of each (NaN where the motion is unreachable, and everywhere without an arm).
    """
    if arm is None or task is None or not good:
        return good, np.full(len(good), np.nan)
    by_cov = sorted(range(len(good)), key=lambda i: score_key(good[i]), reverse=True)
    top = [good[i] for i in by_cov[:effort_top]]
    motion = load_task_motion(store, task, obj, twc_ref=twc_ref, tms_ref=tms_ref,
                              task_from=task_from)  # fmt: skip
    return top, _effort(top, motion, load_arm(arm))


def planned_grasps(
    good: list[Evaluation],
    effort: np.ndarray,
    inputs: PlanInputs,
    task: str | None,
    *,
    rank: str,
    top_n: int,
    weight: float = 0.5,
    threshold: float = 0.9,
) -> list[PlannedGrasp]:
    """Stage 7: rank ``good`` (:func:`~taskgrasp.planning.select.rank` by ``rank``, with
    ``effort`` for the effort rankings) and keep the ``top_n`` best as PlannedGrasps."""
    order = (
        rank_grasps(good, rank, effort=effort, weight=weight, threshold=threshold) if good else []
    )
    return [
        PlannedGrasp.from_evaluation(
            good[i],
            hand=inputs.hand.name,
            object=inputs.object,
            task=task,
            grasp_type=inputs.robot_type,
            rank=r,
            effort=effort[i],
        )  # fmt: skip
        for r, i in enumerate(order[:top_n])
    ]


def plan(
    object: str,
    hand: str = "barrett",
    task: str | None = None,
    grasp_type: str | None = "power",
    *,
    task_from: str | None = None,
    planner: str | None = None,
    rank: str | None = None,
    top_n: int = 5,
    seed: int = 0,
    grid: SearchGrid | None = None,
    max_labels: int | None = None,
    both_directions: bool = True,
    budget: int = 2000,
    arm: str | None = None,
    effort_top: int = 10,
    weight: float = 0.5,
    threshold: float = 0.9,
    twc_samples: int = 500,
    f_max: float | None = None,
    n_jobs: int = 1,
    store=None,
    twc_ref: str | None = None,
    tms_ref: str | None = None,
    labels_ref: str | None = None,
    labels: ThumbLabels | str | None = None,
    support: tuple | None = None,
    mu: float = 0.9,
    m: int = 8,
    finalist_m: int | None = None,
    finalist_top: int = 10,
    obj=None,
    progress: bool = False,
) -> PlanResult:
    """Plan grasps of ``object`` with ``hand`` for ``task``.

    Parameters
    ----------
    object : str
        A library object (``taskgrasp.models.objects.OBJECTS``), an imported object stored in
        ``store`` (``taskgrasp objects import``; ``name`` or ``name@version``), or a mesh/URDF
        file, imported with the defaults and stored on the way
        (:func:`taskgrasp.models.objects.resolve_object`).
    hand : str
        ``barrett`` or ``shadow`` (``taskgrasp.models.hands.HANDS``).
    task : str, optional
        A task of the ``twc`` dataset demonstrated with this object, or ``wrench:<name|path>``,
        a wrench specification of ``conf/task_wrench/`` built for any object; enables coverage.
    task_from : str, optional
        The library tool a ``twc`` task was demonstrated with, to map that task onto another
        object explicitly (:func:`taskgrasp.tasks.mapping.map_task_wrenches`; never by name).
    grasp_type : str or None
        Robot type (``power``, ``power_sphere``, ``precision``, ``precision_sphere``,
        ``lateral_pinch``) or a human type mapped by Table 3; None = unconstrained.
    planner : str, optional
        One of :data:`PLANNERS`; default ``antipodal`` for the parallel jaw, else
        ``thumb_refine`` (the exhaustive ``thumb_grid`` is 725 candidates per label and thumb
        direction).
    rank : str, optional
        ``epsilon``, ``coverage``, ``weighted`` or ``serial``; default coverage with a task,
        else epsilon.
    top_n : int
        Grasps kept.
    seed : int
        Seeds the TWC down-sampling and the annealer.
    grid : SearchGrid, optional
        Thumb grid (default: 5 degrees, see :class:`SearchGrid`; the Shadow hand's default
        uses eigengrasp amplitudes 0..2 in steps of 0.1).
    max_labels : int, optional
        Use at most this many labels, evenly spread (default: all).
    both_directions : bool
        Also try the thumb along ``-d``.
    budget : int
        Evaluations of ``graspit_sa``.
    arm : str, optional
        ``conf/arm`` name: computes the motion effort Q_e of the ``effort_top`` best grasps
        by coverage (needs the task's motion in the ``tms`` dataset).
    weight, threshold : float
        Of the ``weighted`` and ``serial`` rankings.
    twc_samples : int
        Task wrenches kept by random down-sampling (seeded).
    f_max : float, optional
        Hand force cap of k0 (N); default the hand's ``f_max`` (Barrett 20 N) else no cap.
    n_jobs : int
        Processes of the ``thumb_grid`` stage 1 (labels split in chunks of 4).
    store : DatasetStore, optional
        Default: the project's datasets folder.
    twc_ref, tms_ref, labels_ref : str, optional
        ``name@version`` of the twc, tms and thumb_placements datasets (default: the recipes
        in ``conf/dataset/``).
    labels : ThumbLabels or str, optional
        The thumb labels of the thumb planners: default the object's own (the library's, or
        the latest ``thumb_placements_<name>`` of an imported object); ``auto`` (20 evenly
        spread automatic labels; ``auto:<n>`` for n), ``transfer:<library object>``
        (``transfer`` = the best match), a dataset ref, or labels given
        (:func:`~taskgrasp.planning.inputs.resolve_labels`). Labels off the object's surface
        are refused.
    support : (normal, offset), optional
        A table under the object (object frame, see
        :func:`taskgrasp.planning.evaluate.table_support`): candidates reaching below it are
        rejected.
    mu, m : float, int
        Friction coefficient and friction-pyramid edges of the grasp wrench space (6.4.2:
        0.9 and 8); an execution should use the same ``mu``.
    finalist_m, finalist_top : int or None, int
        Re-score the ``max(finalist_top, top_n, effort_top)`` best force-closure grasps with
        ``finalist_m``-edge pyramids and rank them again (None = off; the
        ``cone_discretisation`` study found the 8-edge ranking picks the 32-edge reference's
        best or a near-tie, see the report).
    obj : ObjectModel, optional
        Use this model instead of the library's (e.g. a scaled object); ``object`` names it.
    progress : bool
        Show a progress bar.

    Notes
    -----
    The stages, in order: :func:`check_request` (refuse before loading anything),
    :func:`resolve_inputs`, :func:`build_evaluator`, :func:`search`, :func:`closed_grasps`,
    optionally :func:`~taskgrasp.planning.finalists.rescore_finalists`,
    :func:`motion_effort`, :func:`planned_grasps`, then the :class:`PlanResult`.
    """
    check_values(task, locals())
    planner = planner or ("antipodal" if hand == "parallel_jaw" else "thumb_refine")
    store = store if store is not None else DatasetStore(paths.datasets_root())
    if obj is None and object not in OBJECTS:  # a stored object or a mesh/URDF file
        obj = resolve_object(store, object)
        object = obj.name
    rank = check_request(
        object,
        hand,
        task,
        planner=planner,
        rank=rank,
        arm=arm,
        top_n=top_n,
        n_jobs=n_jobs,
        budget=budget,
        known_object=obj is not None,
        grasp_type=grasp_type,
    )
    t0 = time.perf_counter()
    inputs = resolve_inputs(
        object,
        hand,
        task,
        grasp_type,
        store=store,
        obj=obj,
        f_max=f_max,
        twc_samples=twc_samples,
        seed=seed,
        twc_ref=twc_ref,
        grid=grid,
        task_from=task_from,
        labels=labels,
        labels_ref=labels_ref,
        planner=planner,
    )
    ev = build_evaluator(inputs, planner, support=support, mu=mu, m=m)
    evals = search(
        ev,
        inputs,
        planner,
        budget=budget,
        seed=seed,
        labels_ref=labels_ref,
        max_labels=max_labels,
        both_directions=both_directions,
        n_jobs=n_jobs,
        progress=progress,
    )
    good = closed_grasps(evals)
    if finalist_m is not None and good:
        good = rescore_finalists(good, inputs.obj, top=max(finalist_top, top_n, effort_top),
                                 m=finalist_m, mu=mu, task=inputs.task_wrenches,
                                 rank="epsilon" if rank == "epsilon" else "coverage")  # fmt: skip
    good, effort = motion_effort(
        good,
        inputs.store,
        task,
        arm,
        effort_top=effort_top,
        twc_ref=twc_ref,
        tms_ref=tms_ref,
        obj=inputs.obj,
        task_from=task_from,
    )
    grasps = planned_grasps(
        good, effort, inputs, task, rank=rank, top_n=top_n, weight=weight, threshold=threshold
    )
    config = dict(object=object, hand=hand, task=task, task_from=task_from,
                  grasp_type=grasp_type, planner=planner,
                  rank=rank, top_n=top_n, seed=seed, max_labels=max_labels,
                  both_directions=both_directions, budget=budget, arm=arm,
                  effort_top=effort_top, weight=weight, threshold=threshold,
                  twc_samples=twc_samples, f_max=inputs.f_max, mu=mu, m=m,
                  finalist_m=finalist_m, finalist_top=finalist_top,
                  grid=inputs.grid.__dict__, twc_ref=twc_ref, tms_ref=tms_ref,
                  labels_ref=labels_ref, labels=inputs.labels_source,
                  support=None if ev.support is None
                  else [ev.support[0].tolist(), ev.support[1]])  # fmt: skip
    return PlanResult(object, inputs.hand.name, task, inputs.robot_type, planner, rank, grasps,
                      evals, time.perf_counter() - t0, inputs.task_wrenches, config,
                      inputs.obj, inputs.labels)  # fmt: skip


def failure_advice(result: PlanResult) -> str:
    """What a plan without a force-closure grasp tried and what to try next (for the CLI).

    Names the evaluations and rejections, the widening phases a ``thumb_refine`` search went
    through (evaluations per ``meta["phase"]``), and the changes that can help: a precision
    type when power candidates missed the palm, more labels (``max_labels``), the
    unconstrained ``graspit_sa`` planner, a larger ``budget`` for the sampling planners.
    """
    rej = result.rejections()
    n = result.n_evaluations
    lines = [f"no force-closure grasp found in {n} evaluations; rejections: {dict(rej)}"]
    phases = Counter(e.meta.get("phase", "-") for e in result.evaluations)
    if any(phases.get(p) for p in WIDENING_PHASES):
        spent = ", ".join(
            f"{p} {phases[p]}" for p in ("coarse", "refine", *WIDENING_PHASES) if phases.get(p)
        )
        lines.append(
            f"the search widened before giving up (evaluations per phase: {spent}): near "
            "misses by closure residual and palm gap, the labels left out by max_labels, "
            "then the full grid within its budget"
        )
    tips = []
    if result.grasp_type is not None and BARRETT_TYPES[result.grasp_type].palm_contact:
        missed = rej.get("palm_required", 0)
        tips.append(
            f"a precision type (grasp_type=precision): {missed} candidates closed without "
            "the palm touching, which a power type needs"
        )
    if result.planner in ("thumb_grid", "thumb_refine"):
        ml = result.config.get("max_labels")
        more = (
            f"max_labels={ml} was given; raise it or leave it unset to use every label"
            if ml
            else "every label was used; label more of the object's surface"
        )
        tips.append(f"more thumb labels ({more})")
        tips.append("planner=graspit_sa (no thumb constraint; budget=... evaluations)")
    else:
        tips.append(f"a larger budget (budget={result.config.get('budget')} was used)")
    if rej.get("initial_collision", 0) > 0.5 * max(n, 1):
        tips.append(
            "most candidates overlapped the object before closing: check the object's size "
            "and units against the hand"
        )
    if result.planner == "antipodal" and n == 0:
        tips.append(
            "no antipodal pair fits the jaw's opening (85 mm) without collision: the object "
            "may be too large for the parallel jaw"
        )
    return "\n".join([*lines, "try: " + "; ".join(tips)])
