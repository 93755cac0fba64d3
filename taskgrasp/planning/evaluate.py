"""One planner evaluation: wrist pose + pre-grasp -> autograsp -> contacts -> scores.

Every planner (thumb grid, coarse-to-fine, the GraspIt!-style annealer) calls the same
:class:`Evaluator`, which counts each call as one evaluation whatever its outcome (a pose in
collision costs an evaluation too), so their budgets compare directly.

Scores of a closed grasp (dissertation chapter 4): the L1 epsilon and the volume of its grasp
wrench space (mu = 0.9, 8-edge pyramids, 6.4.2), and when a task wrench cluster is given the
task coverage ``Q(G, k0)`` (eq. 4.9) at ``k0 = min(max ||f_task||, f_max)`` (eq. 4.10) of the
wrenches the grasp must supply: the **negated** TWC rows (:class:`TaskWrenches`).

Grasp-type constraints (dissertation Table 3): power types need a palm contact, precision
types (and the lateral pinch) forbid one; a candidate of the wrong type is rejected with the
reason ``palm_required`` / ``palm_forbidden`` and gets no score.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from taskgrasp.recognition.type_mapping import BARRETT_TYPES
from taskgrasp.sim.autograsp import autograsp
from taskgrasp.sim.contacts import Contacts
from taskgrasp.wrench import DegenerateGraspError, coverage_curve
from taskgrasp.wrench import k0 as choose_k0

from .thumb import PlanningInputError

__all__ = [
    "REJECTIONS",
    "Evaluation",
    "Evaluator",
    "TaskWrenches",
    "lowest_point",
    "score_contacts",
    "table_support",
]


def _shape_lowest(shape, T_object_shape: np.ndarray, n: np.ndarray) -> float:
    """Smallest ``n . x`` over the points of one collision primitive at ``T_object_shape``."""
    c, R = T_object_shape[:3, 3], T_object_shape[:3, :3]
    if shape.kind == "box":
        return float(n @ c - np.abs(n @ R) @ (np.asarray(shape.size) / 2))
    if shape.kind == "sphere":
        return float(n @ c - shape.size[0])
    r, length = shape.size
    a = float(n @ R[:, 2])  # capsules and cylinders lie along their frame's z
    if shape.kind == "capsule":
        return float(n @ c - abs(a) * length / 2 - r)
    return float(n @ c - abs(a) * length / 2 - r * np.sqrt(max(0.0, 1.0 - a * a)))


def lowest_point(hand, q, T_object_wrist, normal) -> float:
    """Smallest ``normal . x`` (m) over the hand's collision shapes at posture ``q``."""
    n = np.asarray(normal, float)
    T = np.asarray(T_object_wrist, float)
    return min(_shape_lowest(sh, T @ T_b, n) for sh, T_b in hand.shape_poses(q, check=False))


def table_support(obj, R_world_object=None) -> tuple[np.ndarray, float]:
    """The table an object rests on, as ``(normal, offset)`` in the object frame: the free
    half-space is ``normal . x >= offset``. ``R_world_object`` (3, 3) is its resting
    orientation (default: its design frame, z up)."""
    R = np.asarray(obj.T_design_object, float)[:3, :3] if R_world_object is None else R_world_object
    n = np.asarray(R, float).T @ np.array([0.0, 0.0, 1.0])
    return n, float(np.min(np.asarray(obj.mesh.vertices) @ n))


#: Why a candidate has no score: autograsp failures, type violations, no wrench space.
REJECTIONS = (
    "support_collision",
    "initial_collision",
    "no_contact",
    "palm_required",
    "palm_forbidden",
    "degenerate",
)


@dataclass(frozen=True, eq=False)
class TaskWrenches:
    """The wrenches a grasp must supply for a task, ready for coverage.

    A task wrench cluster (TWC) row is the wrench the environment (with gravity and inertia)
    applies **to the tool**; to hold the tool on its course the grasp must apply the
    **opposite** wrench (dissertation 3.2: "the GWS should be able to apply the opposite force
    to resist the disturbance"). This is the one place where that negation happens: build one
    with :meth:`from_twc` from raw TWC rows; every coverage score, ranking and figure of the
    planner uses :attr:`required`.

    Attributes
    ----------
    task : str
    required : (L, 6) array
        ``-[f (N), t / char_length (N)]``: the negated TWC rows, object (tool) frame, torque
        about the object's COM divided by the characteristic length.
    k0 : float
        N, ``min(max ||f||, f_max)`` (eq. 4.10; the sign does not change it).
    source : str
        Data source of the cluster (``simulated`` / ``recorded`` / ``synthetic``).
    """

    task: str
    required: np.ndarray
    k0: float
    source: str = "simulated"

    @classmethod
    def from_twc(cls, task: str, twc, char_length: float, *, f_max: float, source: str):
        """From raw TWC rows: the environment's wrenches on the tool, ``(L, 6)`` in N and N m
        (tool frame, about the COM). Negates them and divides the torques by
        ``char_length`` (m)."""
        w = np.array(twc, dtype=float)
        if w.ndim != 2 or w.shape[1] != 6 or len(w) == 0:
            raise PlanningInputError(f"task {task!r}: expected (L, 6) wrenches; found {w.shape}")
        if not np.isfinite(w).all():
            raise PlanningInputError(f"task {task!r}: the task wrenches contain NaN or inf")
        w[:, 3:] /= char_length
        return cls(task, -w, float(choose_k0(w, f_max)), source)


@dataclass(eq=False)
class Evaluation:
    """The outcome of one evaluated candidate.

    Attributes
    ----------
    T_object_wrist : (4, 4) array
        Wrist pose in the object frame (m).
    q_start, q : (n_joints,) arrays
        Pre-grasp and closed joint vectors (rad).
    contacts : Contacts
        Object-frame contacts after closing.
    rejected : str or None
        ``None`` for a scored grasp, else one of :data:`REJECTIONS`.
    epsilon, volume, coverage : float
        L1 epsilon (negative = not force closure), GWS volume, ``Q(G, k0)`` (NaN without a task
        or when rejected).
    k_min : float
        Smallest k (N) with ``Q(G, k) = 1`` (eq. 4.7; inf if none), NaN without a task.
    force_closure : bool
    palm_contact : bool
    index : int
        Evaluation number within its :class:`Evaluator` (0-based: the budget spent so far).
    meta : dict
        The planner's own coordinates of the candidate (label, pitch, flexion, ...).
    """

    T_object_wrist: np.ndarray
    q_start: np.ndarray
    q: np.ndarray
    contacts: Contacts
    rejected: str | None
    epsilon: float = float("nan")
    volume: float = float("nan")
    coverage: float = float("nan")
    k_min: float = float("nan")
    force_closure: bool = False
    palm_contact: bool = False
    index: int = -1
    meta: dict = field(default_factory=dict)

    @property
    def scored(self) -> bool:
        return self.rejected is None


class Evaluator:
    """Scores candidates of one hand on one object for one grasp type (and task).

    Parameters
    ----------
    hand : HandModel
    obj : ObjectModel
    grasp_type : str or None
        A Barrett type name of :data:`~taskgrasp.recognition.type_mapping.BARRETT_TYPES`
        (the Shadow hand uses the same palm rule), or ``None`` for no type constraint (the
        GraspIt!-style baseline).
    task : TaskWrenches, optional
        Enables the coverage score.
    mu, m : float, int
        Friction coefficient and friction-pyramid edges (6.4.2: 0.9 and 8).
    self_collision : bool
        Passed to autograsp (the Shadow hand needs it).
    support : (normal (3,), offset) , optional
        A supporting plane (a table, :func:`table_support`) in the object frame: a candidate
        whose hand reaches below it, open or closed, is rejected (``support_collision``).
    torsional_friction : float, optional
        Soft-finger torsional friction of every contact, m (None = hard fingers; the parallel
        jaw's rubber pads use :data:`taskgrasp.planning.antipodal.PAD_TORSION`).
    """

    def __init__(
        self,
        hand,
        obj,
        grasp_type: str | None,
        task: TaskWrenches | None = None,
        *,
        mu: float = 0.9,
        m: int = 8,
        self_collision: bool | None = None,
        support: tuple | None = None,
        torsional_friction: float | None = None,
    ):
        if grasp_type is not None and grasp_type not in BARRETT_TYPES:
            raise PlanningInputError(
                f"grasp type {grasp_type!r} is unknown; expected one of "
                f"{', '.join(BARRETT_TYPES)} (human types map to these: "
                "taskgrasp.recognition.type_mapping)."
            )
        self.hand, self.obj, self.task = hand, obj, task
        self.grasp_type = grasp_type
        self.mu, self.m = mu, m
        self.torsional_friction = torsional_friction
        self.self_collision = (
            hand.name == "shadow_hand" if self_collision is None else bool(self_collision)
        )
        self.support = None
        if support is not None:
            n, offset = support
            self.support = (np.asarray(n, float) / np.linalg.norm(n), float(offset))
        self.n_evaluations = 0

    @property
    def needs_palm(self) -> bool:
        """The grasp type requires a palm contact (power types)."""
        return self.grasp_type is not None and BARRETT_TYPES[self.grasp_type].palm_contact

    def _palm_rule(self, palm: bool) -> str | None:
        if self.grasp_type is None:
            return None
        need = BARRETT_TYPES[self.grasp_type].palm_contact
        if need and not palm:
            return "palm_required"
        if not need and palm:
            return "palm_forbidden"
        return None

    def _below_support(self, T_object_wrist, q) -> bool:
        n, offset = self.support
        return lowest_point(self.hand, q, T_object_wrist, n) < offset - 1e-4

    def __call__(self, T_object_wrist, q_start, **meta) -> Evaluation:
        """Evaluate one candidate (costs one evaluation)."""
        index = self.n_evaluations
        self.n_evaluations += 1
        if self.support is not None and self._below_support(T_object_wrist, q_start):
            q0 = np.asarray(q_start, float)
            return Evaluation(np.asarray(T_object_wrist, float), q0, q0, Contacts.empty(),
                              "support_collision", index=index, meta=meta)  # fmt: skip
        res = autograsp(
            self.hand, self.obj, T_object_wrist, q_start, self_collision=self.self_collision
        )
        out = Evaluation(res.T_object_wrist, res.q_start, res.q, res.contacts, res.failure,
                         index=index, meta=meta)  # fmt: skip
        if res.failure is not None:
            return out
        if self.support is not None and self._below_support(res.T_object_wrist, res.q):
            out.rejected = "support_collision"  # a finger closed through the table
            return out
        out.palm_contact = res.contacts.has_palm
        out.rejected = self._palm_rule(out.palm_contact)
        if out.rejected is not None:
            return out
        return score_contacts(out, self.obj.characteristic_length, self.task, mu=self.mu, m=self.m,
                              torsional_friction=self.torsional_friction)  # fmt: skip


def score_contacts(out: Evaluation, char_length: float, task: TaskWrenches | None = None, *,
                   mu: float = 0.9, m: int = 8, phase: float = 0.0,
                   torsional_friction: float | None = None) -> Evaluation:  # fmt: skip
    """Score ``out.contacts`` in place: epsilon, volume, force closure and, with a task, the
    coverage ``Q(G, k0)`` and ``k_min`` of the wrenches the grasp must supply
    (``task.required``). A degenerate wrench space sets ``rejected = "degenerate"``.

    Parameters
    ----------
    out : Evaluation
        A candidate whose contacts (object frame, inward normals) are to be scored.
    char_length : float
        Torque scale of the object, m.
    task : TaskWrenches, optional
    mu, m : float, int
        Friction coefficient and friction-pyramid edges.
    phase : float
        Orientation of the pyramids about each normal, rad (:mod:`taskgrasp.wrench.cones`).
    torsional_friction : float, optional
        Soft-finger torsional friction, m (None = hard fingers).

    Returns
    -------
    Evaluation
        ``out``.
    """
    try:
        gws = out.contacts.wrench_space(char_length, mu=mu, m=m, phase=phase, check_inward=False,
                                        torsional_friction=torsional_friction)  # fmt: skip
    except DegenerateGraspError:
        out.rejected = "degenerate"
        return out
    out.epsilon = float(gws.epsilon)
    out.volume = float(gws.volume)
    out.force_closure = bool(gws.force_closure)
    if task is not None:
        curve = coverage_curve(gws, task.required)
        out.coverage = float(curve(task.k0))
        out.k_min = float(curve.k_min)
    return out
