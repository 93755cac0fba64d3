"""The GraspIt!-style baseline: simulated annealing over the wrist pose and the hand's posture.

This is the unconstrained planner the thumb-constrained search is compared with (dissertation
6.3 and 6.5; Ciocarlie & Allen's eigengrasp planner in GraspIt!). It knows nothing of thumb
placements or grasp types: it searches the full wrist pose (position in a ball around the
object + orientation) and two posture amplitudes, and every pose it tries is closed and scored
by one :class:`~taskgrasp.planning.evaluate.Evaluator` call, so its evaluation budget compares
directly with the grid's and coarse-to-fine's.

Search space (8-D)
------------------
- wrist position ``p`` (3,), object frame, m, kept in the ball ``|p| <= L + reach`` (``L`` the
  object's characteristic length, ``reach`` the farthest fingertip from the wrist at the open
  posture): outside it no link can touch the object;
- wrist orientation ``R`` (3, 3), perturbed by a random rotation vector;
- two posture amplitudes (:func:`posture_space`): the Barrett hand has no eigengrasp matrix,
  so its two are those of GraspIt!'s Barrett eigengrasps, the spread and a pre-grasp flexion of
  all three fingers; eigengrasp hands (Shadow) use amplitudes 1 (flexion) and 2 (abduction).
  The flexion is a *pre-grasp*: autograsp closes the fingers from it.

Energy (GraspIt!'s AUTO_GRASP_QUALITY energy, guided by contact distances)
--------------------------------------------------------------------------
Each candidate is closed by the Evaluator (autograsp) and scored:

- a force-closure grasp has energy ``-epsilon`` (< 0; lower is better);
- anything else (not force closure, no contact, start pose in collision, degenerate, wrong
  grasp type) has the *contact energy* of its pre-grasp (:func:`contact_energy`, >= 0): the
  mean gap of the palm and fingertip links to the object in units of ``L``, a penalty on
  overlaps and a term for the palm not facing the object. GraspIt!'s plain quality energy is
  flat (zero) away from force closure; the distance term gives the search a slope toward the
  object, as its "guided" energies do. The distance queries cost no evaluation.

Annealing
---------
- temperature ``T_k = t0 exp(-cooling k / (n - 1))`` over the ``n`` steps of a chain, so the
  last step is at ``t0 exp(-cooling)`` whatever the budget. GraspIt! cools as
  ``T0 exp(-c k^(1/D))`` over tens of thousands of steps; with budgets of hundreds a plain
  exponential over the budget is the same idea at our scale (:func:`temperature`);
- neighbours: Gaussian steps whose widths shrink as ``(T / t0)^(1/nbr_dims)``
  (:func:`step_scale`), as GraspIt!'s neighbourhood narrows with the temperature;
- Metropolis acceptance (:func:`acceptance_probability`): downhill always, uphill with
  probability ``exp(-dE / T)``;
- ``restarts`` extra chains split the budget, each from a fresh random start facing the
  object and with its own schedule (default: chains of about ``CHAIN_LENGTH`` = 250
  evaluations, :func:`default_restarts`).

:func:`random_search` is the no-annealing baseline over the same space and budget.
"""

from __future__ import annotations

import math
import numbers
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from taskgrasp.sim.autograsp import approach, palm_direction, sample_palm_poses, wrist_from_palm
from taskgrasp.sim.client import get_client

from .evaluate import Evaluation, Evaluator
from .thumb import PlanningInputError

__all__ = [
    "AnnealSpace",
    "PostureSpace",
    "acceptance_probability",
    "anneal",
    "anneal_space",
    "contact_energy",
    "default_restarts",
    "energy",
    "metropolis_accept",
    "posture_space",
    "random_search",
    "step_scale",
    "temperature",
]

#: Fraction of the closing range the pre-grasp flexion may take (the rest is autograsp's).
PREGRASP_FRACTION = 0.5
#: Contact-energy weights: overlap (per L of penetration) and palm misalignment.
W_OVERLAP = 10.0
W_ALIGN = 0.5
#: Extra energy of a closed grasp rejected by a grasp-type rule (pushes away from it).
W_TYPE = 1.0
#: Evaluations per chain when ``restarts=None``: one chain converges in about this many on
#: our primitives (Barrett, budget 1000: 4 chains beat 1 on sphere and cylinder).
CHAIN_LENGTH = 250


# ---------------------------------------------------------------------------- posture
@dataclass(frozen=True, eq=False)
class PostureSpace:
    """Two posture amplitudes of a hand and how they map to a pre-grasp joint vector.

    Attributes
    ----------
    names : tuple of str
    lower, upper : (2,) arrays
        Amplitude bounds (rad for the Barrett spread / flexion motor; eigengrasp amplitudes,
        rad of joint-space length, for eigengrasp hands).
    """

    hand: object
    names: tuple
    lower: np.ndarray
    upper: np.ndarray

    def posture(self, a) -> np.ndarray:
        """(n_joints,) pre-grasp joint vector at amplitudes ``a`` (2,), clipped to the limits."""
        h = self.hand
        a = np.clip(np.asarray(a, dtype=float), self.lower, self.upper)
        if h.eigengrasps is None:  # Barrett: spread + flexion of every finger (clutch 1 : c)
            q = h.zero()
            c = float(h.extra["coupling"])
            for k in (1, 2, 3):
                q[h.joint_index(f"f{k}_proximal")] = a[1]
                q[h.joint_index(f"f{k}_distal")] = a[1] * c
            q[h.joint_index("f1_spread")] = a[0]
            q[h.joint_index("f2_spread")] = a[0]
            return h.clip(q)
        return h.eigengrasp_posture(a)


def _eigen_interval(origin, e, lower, upper) -> tuple:
    """Amplitudes ``[lo, hi]`` over which ``origin + a e`` stays inside the limits for every
    joint that ``e`` moves."""
    moved = np.abs(e) > 1e-12
    t1 = (lower[moved] - origin[moved]) / e[moved]
    t2 = (upper[moved] - origin[moved]) / e[moved]
    return float(np.max(np.minimum(t1, t2))), float(np.min(np.maximum(t1, t2)))


def posture_space(hand) -> PostureSpace:
    """The two posture DOFs the annealer searches for ``hand`` (see the module docstring).

    Barrett: ``(spread, flexion)`` with the spread in its joint range and the flexion motor in
    ``[0, PREGRASP_FRACTION x flex_motor_max]``. Eigengrasp hands: amplitude 1 in
    ``[0, PREGRASP_FRACTION x hi]`` and amplitude 2 over ``[lo, hi]``, with ``[lo, hi]`` the
    amplitudes keeping every joint the eigengrasp moves inside its limits.
    """
    if hand.eigengrasps is None:
        if hand.name != "barrett_bh8_280":
            raise PlanningInputError(
                f"hand {hand.name!r}: the annealer needs eigengrasps or the Barrett hand's "
                "spread + flexion; this hand has neither."
            )
        i = hand.joint_index("f1_spread")
        flex = PREGRASP_FRACTION * float(hand.extra["flex_motor_max"])
        return PostureSpace(
            hand,
            ("spread", "flexion"),
            np.array([hand.lower[i], 0.0]),
            np.array([hand.upper[i], flex]),
        )
    E = np.asarray(hand.eigengrasps, dtype=float)
    if E.shape[0] < 2:
        raise PlanningInputError(
            f"hand {hand.name!r}: the annealer searches 2 eigengrasp amplitudes; the hand has "
            f"{E.shape[0]}."
        )
    o = np.asarray(hand.eigengrasp_origin, dtype=float)
    lo1, hi1 = _eigen_interval(o, E[0], hand.lower, hand.upper)
    lo2, hi2 = _eigen_interval(o, E[1], hand.lower, hand.upper)
    return PostureSpace(
        hand,
        ("eigengrasp1", "eigengrasp2"),
        np.array([max(lo1, 0.0), lo2]),
        np.array([PREGRASP_FRACTION * hi1, hi2]),
    )


# ---------------------------------------------------------------------------- search space
@dataclass(frozen=True, eq=False)
class AnnealSpace:
    """The annealer's search space for one hand and object.

    Attributes
    ----------
    posture : PostureSpace
    radius : float
        m; wrist positions lie in the ball ``|p| <= radius`` about the object origin.
    length : float
        m; the object's characteristic length ``L`` (scale of steps and contact energy).
    pivot : (3,) array
        m, wrist frame; the palm centre at the open posture, the point orientation steps
        rotate about (rotating about the wrist origin would swing the Shadow hand's palm,
        33 cm from its wrist, by 5 cm per 0.15 rad).
    """

    posture: PostureSpace
    radius: float
    length: float
    pivot: np.ndarray

    def pose(self, p, R) -> np.ndarray:
        """(4, 4) ``T_object_wrist`` from a position (3,) and a rotation (3, 3)."""
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = p
        return T


def anneal_space(hand, obj) -> AnnealSpace:
    """:class:`AnnealSpace` of ``hand`` on ``obj``."""
    reach = float(np.max(np.linalg.norm(hand.fingertip_positions(hand.zero()), axis=1)))
    L = float(obj.characteristic_length)
    pivot = hand.frame_pose(hand.zero(), "palm_center")[:3, 3].copy()
    return AnnealSpace(posture_space(hand), L + reach, L, pivot)


# ---------------------------------------------------------------------------- annealing rules
def temperature(step: int, n_steps: int, t0: float, cooling: float) -> float:
    """``t0 exp(-cooling step / (n_steps - 1))``: ``t0`` at step 0, ``t0 e^-cooling`` at the
    last step of a chain of ``n_steps`` (a 1-step chain stays at ``t0``)."""
    return float(t0 * math.exp(-cooling * step / max(n_steps - 1, 1)))


def step_scale(T: float, t0: float, nbr_dims: float) -> float:
    """Neighbourhood width factor ``(T / t0)^(1/nbr_dims)`` in ``(0, 1]``."""
    return float((T / t0) ** (1.0 / nbr_dims))


def acceptance_probability(e_current: float, e_new: float, T: float) -> float:
    """Metropolis: 1 for ``e_new <= e_current``, else ``exp(-(e_new - e_current) / T)``
    (0 at ``T = 0``)."""
    if not (math.isfinite(e_current) and math.isfinite(e_new)) or not T >= 0:
        raise PlanningInputError(
            f"acceptance: expected finite energies and a temperature >= 0; found "
            f"e_current={e_current}, e_new={e_new}, T={T}."
        )
    d = e_new - e_current
    if d <= 0:
        return 1.0
    if T == 0:
        return 0.0
    return math.exp(-d / T)


def metropolis_accept(e_current: float, e_new: float, T: float, u: float) -> bool:
    """Accept the move given a uniform draw ``u`` in ``[0, 1)``: ``u < p``."""
    return bool(u < acceptance_probability(e_current, e_new, T))


# ---------------------------------------------------------------------------- energy
def contact_energy(hand, obj, T_object_wrist, q, *, client=None) -> float:
    """Contact energy of an open-hand pose (>= 0, dimensionless; costs no evaluation).

    ``mean(max(g, 0)) / L + W_OVERLAP sum(max(-g, 0)) / L + W_ALIGN (1 - cos a) / 2`` over
    the gaps ``g`` (m) of the palm links and fingertip links to the object, with ``a`` the
    angle between the palm's approach axis and the direction from the palm to the object
    origin (the centre of our primitives). Gaps beyond ``2 L + 5 cm`` count as that.
    """
    client = client or get_client()
    lh, ob = client.hand(hand), client.object(obj)
    lh.set_wrist(T_object_wrist)
    lh.set_q(q)
    L = float(obj.characteristic_length)
    query = 2 * L + 0.05
    links = list(
        dict.fromkeys(
            tuple(hand.palm_links) + tuple(hand.frame_map[f].link for f in hand.fingertip_frames)
        )
    )
    g = np.array([lh.gap(ob, query, name) for name in links])
    e = float(np.mean(np.maximum(g, 0.0)) / L + W_OVERLAP * np.sum(np.maximum(-g, 0.0)) / L)
    T_palm = np.asarray(T_object_wrist) @ hand.frame_pose(q, "palm_center", check=False)
    to_obj = -T_palm[:3, 3]  # toward the object origin
    n = np.linalg.norm(to_obj)
    cos_a = float(T_palm[:3, 2] @ to_obj / n) if n > 1e-9 else 1.0
    return e + W_ALIGN * (1.0 - cos_a) / 2.0


def energy(e: Evaluation, contact: Callable[[], float]) -> float:
    """Annealing energy of an evaluation: ``-epsilon`` for force closure, else the contact
    energy ``contact()`` (+ ``W_TYPE`` when a grasp-type rule rejected a closed grasp)."""
    if e.scored and e.force_closure and np.isfinite(e.epsilon):
        return -float(e.epsilon)
    extra = W_TYPE if e.rejected in ("palm_required", "palm_forbidden") else 0.0
    return float(contact()) + extra


# ---------------------------------------------------------------------------- planners
def _check_int(name: str, value, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise PlanningInputError(f"{name} must be an integer >= {minimum}; found {value!r}.")
    return int(value)


def _check_float(name: str, value, *, positive: bool) -> float:
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or (value <= 0 if positive else value < 0):
        rel = "> 0" if positive else ">= 0"
        raise PlanningInputError(f"{name} must be a finite number {rel}; found {value!r}.")
    return float(value)


def _check_evaluator(evaluator) -> None:
    if not isinstance(evaluator, Evaluator):
        raise PlanningInputError(
            "expected a taskgrasp.planning.evaluate.Evaluator (Evaluator(hand, obj, None)); "
            f"found {type(evaluator).__name__}."
        )


def _facing_start(space: AnnealSpace, obj, rng: np.random.Generator):
    """A random start facing the object (GraspIt!'s hand placed by the object): palm toward
    the object origin from a random direction with random roll and posture, moved along its
    approach axis until a link touches (``approach``, distance queries only), then backed off
    by a random standoff in [0, 1 cm]. A pose whose approach misses stays at the ball's edge."""
    ps = space.posture
    hand = ps.hand
    a = rng.uniform(ps.lower, ps.upper)
    q0 = ps.posture(a)
    T_palm = sample_palm_poses(obj, rng, 1, standoff=space.radius - space.length)[0]
    T = wrist_from_palm(hand, T_palm, q0)
    standoff = float(rng.uniform(0.0, 0.01))
    hit = approach(hand, obj, T, q0, max_distance=2 * space.radius)
    if hit is not None:
        T = hit
        T[:3, 3] -= standoff * (T[:3, :3] @ palm_direction(hand, q0))
    p = T[:3, 3]
    r = np.linalg.norm(p)
    if r > space.radius:
        p = p * (space.radius / r)
    return p, T[:3, :3].copy(), a


def _neighbour(space: AnnealSpace, rng, p, R, a, s: float, sigmas):
    """Gaussian step of width ``s x sigmas`` from ``(p, R, a)``: a rotation about the palm
    centre (:attr:`AnnealSpace.pivot`), a translation, and a posture step. The position is
    projected back into the ball and the amplitudes reflected into their bounds."""
    sp, sr, sa = sigmas
    dR = Rotation.from_rotvec(rng.normal(0.0, sr * s, 3)).as_matrix()
    c = p + R @ space.pivot  # palm centre, object frame
    R2 = dR @ R
    p2 = c + dR @ (p - c) + rng.normal(0.0, sp * s, 3)
    r = np.linalg.norm(p2)
    if r > space.radius:
        p2 = p2 * (space.radius / r)
    lo, hi = space.posture.lower, space.posture.upper
    a2 = a + rng.normal(0.0, 1.0, len(a)) * sa * s * (hi - lo)
    a2 = np.where(a2 < lo, 2 * lo - a2, a2)
    a2 = np.clip(np.where(a2 > hi, 2 * hi - a2, a2), lo, hi)
    return p2, R2, a2


def default_restarts(budget: int) -> int:
    """``max(0, budget // CHAIN_LENGTH - 1)``: extra chains so each gets ``CHAIN_LENGTH`` to
    ``2 CHAIN_LENGTH`` evaluations (one chain below ``2 CHAIN_LENGTH``)."""
    return max(0, int(budget) // CHAIN_LENGTH - 1)


def _split(budget: int, chains: int) -> list:
    base, extra = divmod(budget, chains)
    return [base + (1 if c < extra else 0) for c in range(chains)]


def anneal(
    evaluator: Evaluator,
    *,
    budget: int,
    seed: int,
    t0: float = 0.1,
    cooling: float = 7.0,
    restarts: int | None = None,
    nbr_dims: float = 3.0,
    position_step: float = 0.15,
    rotation_step: float = 0.15,
    posture_step: float = 0.25,
    progress: Callable[[int], None] | None = None,
) -> list[Evaluation]:
    """GraspIt!-style simulated annealing; every candidate costs one evaluation.

    Parameters
    ----------
    evaluator : Evaluator
        Usually ``Evaluator(hand, obj, None)`` (the unconstrained baseline).
    budget : int
        Evaluations to spend (>= ``restarts + 1``); exactly this many Evaluator calls are made.
    seed : int
        Seeds all random draws (same seed -> identical evaluations).
    t0, cooling : float
        Start temperature (energy units: epsilon / contact energy) and cooling exponent
        (:func:`temperature`); defaults 0.1 and 7 (final ``T = t0 e^-7 ~ 1e-4``).
    restarts : int or None
        Extra independent chains; the budget is split evenly between ``restarts + 1`` chains.
        ``None``: :func:`default_restarts` (chains of about 250 evaluations).
    nbr_dims : float
        Neighbourhood shrink exponent (:func:`step_scale`).
    position_step, rotation_step, posture_step : float
        Step widths at ``t0``: position in units of ``L`` (m / L), rotation (rad), amplitudes
        as a fraction of their range.
    progress : callable, optional
        Called with 1 after each evaluation (e.g. ``tqdm.update``).

    Returns
    -------
    list of Evaluation
        All ``budget`` evaluations in order; ``meta`` holds ``planner="anneal"``, ``step``
        (0-based over the run), ``chain``, ``chain_step``, ``temperature``, ``energy``,
        ``accepted`` (the Metropolis decision; the first step of a chain is always accepted),
        ``current_energy`` (of the chain's state after the decision), ``position`` (3,),
        ``rotvec`` (3,), ``posture`` (2,) amplitudes and ``elapsed`` (s since the call began,
        after this evaluation; for time-to-best).
    """
    _check_evaluator(evaluator)
    budget = _check_int("budget", budget, 1)
    seed = _check_int("seed", seed, 0)
    if restarts is None:
        restarts = default_restarts(budget)
    restarts = _check_int("restarts", restarts, 0)
    if budget < restarts + 1:
        raise PlanningInputError(
            f"budget ({budget}) must be at least restarts + 1 ({restarts + 1}): every chain "
            "needs one evaluation. Raise the budget or lower restarts."
        )
    t0 = _check_float("t0", t0, positive=True)
    cooling = _check_float("cooling", cooling, positive=False)
    nbr_dims = _check_float("nbr_dims", nbr_dims, positive=True)
    sigmas = tuple(
        _check_float(n, v, positive=True)
        for n, v in (
            ("position_step", position_step),
            ("rotation_step", rotation_step),
            ("posture_step", posture_step),
        )
    )
    hand, obj = evaluator.hand, evaluator.obj
    space = anneal_space(hand, obj)
    sigmas = (sigmas[0] * space.length, sigmas[1], sigmas[2])
    rng = np.random.default_rng(seed)
    start = time.perf_counter()
    out: list[Evaluation] = []
    for chain, n in enumerate(_split(budget, restarts + 1)):
        cur = None  # (p, R, a, energy)
        for k in range(n):
            T = temperature(k, n, t0, cooling)
            if cur is None:
                p, R, a = _facing_start(space, obj, rng)
            else:
                p, R, a = _neighbour(space, rng, *cur[:3], step_scale(T, t0, nbr_dims), sigmas)
            q0 = space.posture.posture(a)
            W = space.pose(p, R)
            e = evaluator(
                W,
                q0,
                planner="anneal",
                step=len(out),
                chain=chain,
                chain_step=k,
                temperature=T,
                position=p.copy(),
                rotvec=Rotation.from_matrix(R).as_rotvec(),
                posture=a.copy(),
            )
            E = energy(e, lambda W=W, q0=q0: contact_energy(hand, obj, W, q0))
            u = rng.random()  # drawn every step so the random stream does not depend on E
            accepted = cur is None or metropolis_accept(cur[3], E, T, u)
            if accepted:
                cur = (p, R, a, E)
            e.meta.update(
                energy=E,
                accepted=accepted,
                current_energy=cur[3],
                elapsed=time.perf_counter() - start,
            )
            out.append(e)
            if progress is not None:
                progress(1)
    return out


def random_search(
    evaluator: Evaluator,
    *,
    budget: int,
    seed: int,
    facing: bool = False,
    progress: Callable[[int], None] | None = None,
) -> list[Evaluation]:
    """The no-annealing baseline: ``budget`` independent random candidates of the annealer's
    space, one evaluation each.

    ``facing=False`` draws uniformly: position uniform in the ball, orientation uniform on
    SO(3), amplitudes uniform. ``facing=True`` draws the annealer's chain starts instead
    (palm toward the object, just outside its bounding sphere). ``meta`` holds
    ``planner="random"``, ``step``, ``position``, ``rotvec``, ``posture`` and ``elapsed`` (s).
    """
    _check_evaluator(evaluator)
    budget = _check_int("budget", budget, 1)
    seed = _check_int("seed", seed, 0)
    obj = evaluator.obj
    space = anneal_space(evaluator.hand, obj)
    ps = space.posture
    rng = np.random.default_rng(seed)
    start = time.perf_counter()
    out = []
    for k in range(budget):
        if facing:
            p, R, a = _facing_start(space, obj, rng)
        else:
            d = rng.normal(size=3)
            p = d / np.linalg.norm(d) * space.radius * rng.random() ** (1 / 3)
            R = Rotation.random(random_state=rng).as_matrix()
            a = rng.uniform(ps.lower, ps.upper)
        e = evaluator(
            space.pose(p, R),
            ps.posture(a),
            planner="random",
            step=k,
            position=p.copy(),
            rotvec=Rotation.from_matrix(R).as_rotvec(),
            posture=a.copy(),
        )
        e.meta["elapsed"] = time.perf_counter() - start
        out.append(e)
        if progress is not None:
            progress(1)
    return out
