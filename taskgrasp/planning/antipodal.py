"""Antipodal planning for the parallel jaw: pad placements on opposite sides of the object.

The parallel jaw has no thumb and no eigengrasps, so the thumb-constrained planners cannot place
it. This planner samples where its two pads can squeeze the object (the antipodal sampling of
grasp planners for two-finger grippers, e.g. Dex-Net's) and prices every candidate with the same
:class:`~taskgrasp.planning.evaluate.Evaluator` path as the other hands (autograsp closes the
jaws, contacts, epsilon, coverage), one evaluation per candidate:

1. **Surface points** (:func:`surface_points`): area-weighted on the object's convex parts (the
   collision geometry the simulation closes on), kept where they lie on the surface of the
   parts' union (not inside another part), with the part's outward face normal.
2. **Opposite side** (:func:`ray_exit`): a ray from each point along its inward normal ``-n``
   through the union of the parts; where it leaves the union is the opposite contact ``q`` with
   outward normal ``n_q`` (exact for the convex parts: each part is an intersection of
   half-spaces, the ray's interval in it follows from the face planes).
3. **Antipodal test** (:func:`antipodal_pairs`): the pad at ``p`` pushes along ``a = -n``,
   inside its friction cone by construction; the pad at ``q`` pushes along ``-a``, which must
   lie inside the cone of half-angle ``atan(mu)`` about the inward normal ``-n_q``:
   ``a . n_q >= cos(atan(mu))``. The width ``|q - p|`` must fit the open jaw with
   ``clearance`` on each side.
4. **Wrist poses** (:func:`jaw_poses`): the pads' centres on the pair (the closing axis ``x``
   along ``a``, the pad centre point on the pair's midpoint), the approach direction ``z``
   turned about the pair axis to ``n_approach`` angles (a random offset per pair). A pose
   whose open hand overlaps the object is screened out by a distance query (no evaluation,
   as the thumb planners' palm snap); the rest are evaluated, most antipodal pairs first.

Contacts: a jaw pad is a rubber patch. Two hard point contacts can never be force closure (they
cannot resist a torque about the line through them: the wrench space is degenerate), so the
pads are scored as **soft fingers** (:func:`pad_evaluator`): the hard-finger friction pyramid
plus a torsional moment ``|tau_n| <= gamma f_n`` about the normal, ``gamma =``
:data:`PAD_TORSION` (the torsional limit of a uniformly pressed disc of radius
:data:`PAD_PATCH_RADIUS`, ``gamma = 2/3 mu r``; an estimate of the contact patch, not measured).
Everything else is the other hands' scoring.

Grasp types: the jaw's only palm link is its body, so power types (palm contact required) make
no sense; precision (no palm contact) or no type are accepted.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from taskgrasp.recognition.type_mapping import BARRETT_TYPES
from taskgrasp.sim.autograsp import CONTACT_TOL
from taskgrasp.sim.client import get_client

from .evaluate import Evaluation, Evaluator
from .thumb import PlanningInputError

__all__ = [
    "PAD_PATCH_RADIUS",
    "PAD_TORSION",
    "AntipodalPair",
    "pad_evaluator",
    "antipodal_pairs",
    "antipodal_search",
    "antipodal_wrist_poses",
    "check_jaw_type",
    "jaw_poses",
    "ray_exit",
    "surface_points",
]

#: Radius (m) of the pad's contact patch assumed for its torsional friction (an estimate).
PAD_PATCH_RADIUS = 0.005
#: Soft-finger torsional coefficient of a jaw pad at mu = 0.9 (m): 2/3 mu r.
PAD_TORSION = 2.0 / 3.0 * 0.9 * PAD_PATCH_RADIUS


def check_jaw_type(grasp_type: str | None) -> None:
    """Refuse a grasp type the parallel jaw cannot make (power types need a palm contact)."""
    if grasp_type is not None and BARRETT_TYPES[grasp_type].palm_contact:
        raise PlanningInputError(
            f"grasp type {grasp_type!r} needs a palm contact; the parallel jaw has no palm "
            "(only its body, which must not touch). Use grasp_type=precision or None."
        )


def _planes(part) -> tuple[np.ndarray, np.ndarray]:
    """Outward face normals (k, 3) and offsets (k,) of a convex part: inside = ``N x <= b``."""
    N = np.asarray(part.face_normals, float)
    b = np.einsum("ij,ij->i", N, np.asarray(part.triangles, float)[:, 0])
    return N, b


def surface_points(obj, rng: np.random.Generator, n: int, *, tol: float = 1e-4):
    """Area-weighted points on the surface of the union of ``obj.parts``.

    Draws ``n`` points on the parts' faces (area-weighted) and keeps those not inside another
    part by more than ``tol`` (m), so fewer than ``n`` may come back.

    Returns
    -------
    points : (k, 3) array
        Object frame, m.
    normals : (k, 3) array
        Outward unit normals (the part's face normal).
    """
    tris = np.concatenate([np.asarray(p.triangles, float) for p in obj.parts])
    normals = np.concatenate([np.asarray(p.face_normals, float) for p in obj.parts])
    owner = np.concatenate([np.full(len(p.faces), k) for k, p in enumerate(obj.parts)])
    area = np.concatenate([np.asarray(p.area_faces, float) for p in obj.parts])
    face = rng.choice(len(tris), size=n, p=area / area.sum())
    u, v = rng.random(n), rng.random(n)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    t = tris[face]
    pts = t[:, 0] + u[:, None] * (t[:, 1] - t[:, 0]) + v[:, None] * (t[:, 2] - t[:, 0])
    keep = np.ones(n, bool)
    for k, part in enumerate(obj.parts):
        if len(obj.parts) == 1:
            break
        N, b = _planes(part)
        inside = np.max(pts @ N.T - b, axis=1) < -tol
        keep &= ~(inside & (owner[face] != k))
    return pts[keep], normals[face][keep]


def ray_exit(planes, origin, direction, *, eps: float = 1e-7):
    """Where a ray starting on (or just inside) a union of convex parts leaves it.

    Parameters
    ----------
    planes : list of (N (k, 3), b (k,))
        Each part's outward face normals and offsets (inside = ``N x <= b``).
    origin : (3,) array
        Start point, on the union's surface or inside it (m).
    direction : (3,) array
        Unit direction into the object.

    Returns
    -------
    (t, normal) or None
        Distance (m) to the exit and the outward unit normal of the face it leaves through;
        None when the ray starts outside every part.
    """
    o, d = np.asarray(origin, float), np.asarray(direction, float)
    spans = []
    for N, b in planes:
        nd, gap = N @ d, b - N @ o
        ahead = nd > 1e-12
        behind = nd < -1e-12
        if np.any(~ahead & ~behind & (gap < -eps)):
            continue  # parallel to a face and outside it
        t_out = gap[ahead] / nd[ahead]
        t_in = gap[behind] / nd[behind]
        lo = t_in.max() if len(t_in) else -np.inf
        hi, face = (t_out.min(), N[ahead][np.argmin(t_out)]) if len(t_out) else (np.inf, None)
        if hi > lo + eps:
            spans.append((lo, hi, face))
    end, normal = None, None
    grown = True
    while grown:  # grow the connected span of the union that holds the start
        grown = False
        for lo, hi, face in spans:
            reach = eps if end is None else end + eps
            if lo <= reach and hi > (0.0 if end is None else end) + eps:
                end, normal, grown = hi, face, True
    if end is None or not np.isfinite(end):
        return None
    return float(end), normal


@dataclass(frozen=True)
class AntipodalPair:
    """Two opposite contacts the jaw's pads can squeeze (object frame, m).

    ``p``/``q`` are the contacts, ``n_p``/``n_q`` their outward normals; ``axis`` points from
    ``p`` to ``q`` (``-n_p``); ``cone`` (rad) is the angle between ``-axis`` and ``-n_q`` (0 =
    perfectly antipodal; at most ``atan(mu)``).
    """

    p: np.ndarray
    q: np.ndarray
    n_p: np.ndarray
    n_q: np.ndarray
    axis: np.ndarray
    width: float
    cone: float


def antipodal_pairs(obj, rng: np.random.Generator, n_points: int, *, mu: float,
                    max_width: float, min_width: float = 0.002) -> list[AntipodalPair]:  # fmt: skip
    """Antipodal pairs from ``n_points`` surface samples, most antipodal first.

    A sample ``p`` (outward normal ``n_p``) pairs with the exit ``q`` of the ray from ``p``
    along ``-n_p`` (:func:`ray_exit`) when ``-n_p . n_q >= cos(atan(mu))`` (the squeeze
    direction lies inside both friction cones; at ``p`` it is the inward normal) and
    ``min_width <= |q - p| <= max_width`` (m). Sorted by ``cone`` (then sampling order).
    """
    pts, nrm = surface_points(obj, rng, n_points)
    planes = [_planes(p) for p in obj.parts]
    cos_cone = np.cos(np.arctan(mu))
    out = []
    for p, n in zip(pts, nrm, strict=True):
        hit = ray_exit(planes, p - 1e-6 * n, -n)
        if hit is None:
            continue
        t, n_q = hit
        axis = -n
        c = float(axis @ n_q)  # the squeeze at q is -axis; its angle to the inward -n_q
        if c < cos_cone or not min_width <= t <= max_width:
            continue
        out.append(AntipodalPair(p, p + t * axis, n, n_q, axis, float(t),
                                 float(np.arccos(min(1.0, c)))))  # fmt: skip
    order = sorted(range(len(out)), key=lambda k: out[k].cone)
    return [out[k] for k in order]


def _pad_height(hand) -> float:
    """Height (m) of the pad centres above the wrist along the approach axis (open hand)."""
    q = hand.upper.copy()
    return float(hand.frame_pose(q, "left_pad")[2, 3])


def jaw_poses(hand, pair: AntipodalPair, angles) -> list[np.ndarray]:
    """Wrist poses ``T_object_wrist`` (4, 4) centring the pads on ``pair``: the closing axis
    (wrist x) along ``pair.axis``, the pads' centre point on the pair's midpoint, the approach
    (wrist z) perpendicular to the axis at each angle of ``angles`` (rad) about it."""
    x = pair.axis / np.linalg.norm(pair.axis)
    ref = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    u = np.cross(x, ref)
    u /= np.linalg.norm(u)
    w = np.cross(x, u)
    mid = 0.5 * (pair.p + pair.q)
    h = _pad_height(hand)
    out = []
    for a in angles:
        z = np.cos(a) * u + np.sin(a) * w
        T = np.eye(4)
        T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
        T[:3, 3] = mid - h * z
        out.append(T)
    return out


def _open_collides(hand, obj, T, q, tol: float = CONTACT_TOL) -> bool:
    client = get_client()
    lh, ob = client.hand(hand), client.object(obj)
    lh.set_wrist(T)
    lh.set_q(q)
    return lh.gap(ob, 2 * tol) < -tol


def antipodal_wrist_poses(
    hand,
    obj,
    rng: np.random.Generator,
    n: int,
    *,
    mu: float = 0.9,
    clearance: float = 0.005,
    n_points: int | None = None,
    max_rounds: int = 10,
) -> np.ndarray:
    """Up to ``n`` wrist poses of the open parallel jaw centred on antipodal pairs.

    Each pair of :func:`antipodal_pairs` (most antipodal first, ``n_points`` surface samples
    per round, default ``2 n``) gets one approach angle drawn uniformly in ``[0, 2 pi)`` about
    its axis (:func:`jaw_poses`); a pose whose open hand (``hand.upper``) overlaps the object
    is skipped, as in :func:`antipodal_search`. Rounds repeat until ``n`` poses or
    ``max_rounds``. Used to benchmark candidate evaluation with candidates that are real
    two-pad grasps (a palm pose sampler gives the jaw almost none).

    Parameters
    ----------
    hand : HandModel
        The parallel jaw.
    obj : ObjectModel
    rng : numpy.random.Generator
        Surface samples and approach angles.
    n : int
        Poses wanted.
    mu : float
        Friction of the antipodal test.
    clearance : float
        Room (m) between each open pad and its contact (pairs wider than the stroke minus
        ``2 clearance`` are skipped).

    Returns
    -------
    (k, 4, 4) array
        ``T_object_wrist`` poses (m), ``k <= n``, in pair order.
    """
    if hand.name != "parallel_jaw":
        raise PlanningInputError(
            f"antipodal wrist poses place a parallel jaw; found hand {hand.name!r}."
        )
    q_open = hand.upper.copy()
    max_width = float(hand.extra["stroke"]) - 2 * clearance
    out: list[np.ndarray] = []
    for _ in range(max_rounds):
        pairs = antipodal_pairs(obj, rng, n_points or 2 * n, mu=mu, max_width=max_width)
        for pair in pairs:
            T = jaw_poses(hand, pair, [rng.uniform(0.0, 2 * np.pi)])[0]
            if _open_collides(hand, obj, T, q_open):
                continue
            out.append(T)
            if len(out) >= n:
                return np.array(out)
    return np.array(out).reshape(-1, 4, 4)


def pad_evaluator(hand, obj, grasp_type, task=None, **kwargs) -> Evaluator:
    """An :class:`Evaluator` that scores the jaw's two pads as soft fingers (rubber patches,
    torsional friction :data:`PAD_TORSION`); other keywords as the Evaluator's."""
    return Evaluator(hand, obj, grasp_type, task, torsional_friction=PAD_TORSION, **kwargs)


def antipodal_search(
    evaluator: Evaluator,
    rng: np.random.Generator,
    *,
    budget: int = 500,
    n_points: int = 400,
    n_approach: int = 6,
    clearance: float = 0.005,
    max_rounds: int = 10,
    progress: Callable[[int], None] | None = None,
) -> list[Evaluation]:
    """Antipodal candidates of a parallel jaw, evaluated until ``budget`` evaluations.

    Parameters
    ----------
    evaluator : Evaluator
        Of the parallel jaw (use :func:`pad_evaluator` for soft pads); its ``mu`` is the
        antipodal test's friction.
    rng : numpy.random.Generator
        Surface samples and approach offsets.
    budget : int
        Evaluations at most.
    n_points : int
        Surface samples per round (rounds repeat until the budget is spent or ``max_rounds``).
    n_approach : int
        Approach angles per pair, evenly spaced about its axis from a random offset.
    clearance : float
        Room (m) between each open pad and its contact: pairs wider than the stroke minus
        ``2 clearance`` are skipped.

    Returns
    -------
    list of Evaluation
        In evaluation order; ``meta`` holds ``pair`` (round, index), ``approach`` (rad),
        ``width`` (m), ``cone`` (rad) and ``phase`` = ``antipodal``.
    """
    hand, obj = evaluator.hand, evaluator.obj
    if hand.name != "parallel_jaw":
        raise PlanningInputError(
            f"planner antipodal places a parallel jaw; found hand {hand.name!r}. Use "
            "planner=thumb_refine for the Barrett and Shadow hands."
        )
    check_jaw_type(evaluator.grasp_type)
    q_open = hand.upper.copy()
    max_width = float(hand.extra["stroke"]) - 2 * clearance
    out: list[Evaluation] = []
    for r in range(max_rounds):
        pairs = antipodal_pairs(obj, rng, n_points, mu=evaluator.mu, max_width=max_width)
        for k, pair in enumerate(pairs):
            start = rng.uniform(0.0, 2 * np.pi)
            angles = start + 2 * np.pi * np.arange(n_approach) / n_approach
            for a, T in zip(angles, jaw_poses(hand, pair, angles), strict=True):
                if _open_collides(hand, obj, T, q_open):
                    continue
                meta = dict(pair=(r, k), approach=float(a % (2 * np.pi)), width=pair.width,
                            cone=pair.cone, phase="antipodal")  # fmt: skip
                out.append(evaluator(T, q_open, **meta))
                if progress is not None:
                    progress(1)
                if len(out) >= budget:
                    return out
    return out
