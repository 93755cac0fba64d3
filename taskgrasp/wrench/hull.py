"""Convex hulls of wrench points via qhull (:class:`scipy.spatial.ConvexHull`).

Facets are returned as unit outward normals ``N`` (K, 6) and offsets ``b`` (K,) such that the
hull is ``{x : N x <= b}``; ``b_j`` is the signed distance from the origin to facet ``j``'s
hyperplane (positive when the origin is on the inner side). qhull always triangulates its
output ('Qt'), so a non-simplicial facet appears as several simplices with equal equations (up
to rounding); those duplicates are removed (:data:`DEDUP_ATOL`).

qhull options: hulls are first computed with ``"Q0"`` (no pre-merging of nearly coplanar
facets), which is 2-3x faster than scipy's 6-D default ``"Qx"`` (exact pre-merges). Without
merging, qhull *reports* precision problems instead of repairing them; on any such
:class:`~scipy.spatial.QhullError` the hull is recomputed with scipy's default options, and only
if that also fails is the grasp declared degenerate. On 1,000 random, symmetric, duplicated and
nearly-degenerate grasps the ``"Q0"`` hulls that succeeded matched the default hulls' epsilon
and volume to 1e-9 relative (most to the last bit); ``FAST_QHULL_OPTIONS = None`` restores the
default everywhere. Measured again on simulated candidates (issue #18; 60 hulls each of the
Barrett on the sphere and box, the Shadow on the sphere and the soft-padded jaw on the box, a
shared 2-core machine): ``"Qx"`` and ``"Q12"`` take 1.7-2.8x the time of ``"Q0"``, ``"QJ"``
1.2-1.6x and is not exact (joggled input: epsilon off by 3e-10-6e-9 relative), ``"Pp"`` only
silences precision warnings (the same hull in the same time). The points are all hull
vertices (an L1 GWS of pyramid edges has no interior point to drop), and no contact set
repeated among ~900 candidates (none even rounded to 1e-3), so neither a point reduction nor a
hull cache keyed on the contacts would save anything there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import nnls
from scipy.spatial import ConvexHull, QhullError

from .errors import DegenerateGraspError, WrenchSpaceTooLargeError

__all__ = [
    "DEDUP_ATOL",
    "FAST_QHULL_OPTIONS",
    "RANK_RTOL",
    "SEPARATION_RTOL",
    "HullFacets",
    "affine_rank",
    "check_full_rank",
    "convex_hull_facets",
    "extreme_points",
    "min_facet_offset",
    "minkowski_sum_vertices",
    "origin_separation",
    "qhull_hull",
]

#: Singular values below RANK_RTOL * (largest singular value) count as zero in rank tests.
RANK_RTOL = 1e-10

#: Facet equations equal after rounding to this grid (normals; offsets relative to the largest
#: offset) are one hyperplane: qhull triangulates ('Qt') a non-simplicial facet into simplices
#: whose equations agree to rounding. A pair straddling a grid line is kept twice (harmless).
DEDUP_ATOL = 1e-11

#: qhull options tried first (None: scipy's default); scipy's default is the fallback.
FAST_QHULL_OPTIONS: str | None = "Q0"

#: :func:`origin_separation` decides "outside" only beyond ``SEPARATION_RTOL * scale`` of the
#: hull (``scale`` = largest norm of the points); nearer the boundary it leaves the decision to
#: the hull's own tolerances.
SEPARATION_RTOL = 1e-9


@dataclass(frozen=True)
class HullFacets:
    """Facets of a full-dimensional convex hull.

    Attributes
    ----------
    normals : ndarray, shape (K, d)
        Unit outward facet normals.
    offsets : ndarray, shape (K,)
        ``b`` with the hull ``= {x : normals @ x <= offsets}``.
    volume : float
        d-dimensional volume (units of the points to the power d).
    hull : scipy.spatial.ConvexHull
        The qhull result (vertices, simplices, ...), unmodified.
    """

    normals: np.ndarray
    offsets: np.ndarray
    volume: float
    hull: ConvexHull


def affine_rank(points: np.ndarray, rtol: float = RANK_RTOL) -> int:
    """Dimension of the affine hull of ``points`` (p, d)."""
    if len(points) <= 1:
        return 0
    s = np.linalg.svd(points - points.mean(axis=0), compute_uv=False)
    if s[0] == 0.0:
        return 0
    return int(np.sum(s > rtol * s[0]))


def check_full_rank(points: np.ndarray, what: str = "wrench points") -> int:
    """The affine rank of ``points`` (p, d), which must be ``d`` (full-dimensional).

    Raises
    ------
    DegenerateGraspError
        ``reason="rank_deficient"`` when the points span fewer than ``d`` affine dimensions.
    """
    d = points.shape[1]
    rank = affine_rank(points)
    if rank < d:
        raise DegenerateGraspError(
            f"{what}: the {len(points)} points span {rank} of {d} affine dimensions, so their "
            f"hull has zero {d}-D volume: e.g. two hard-finger contacts cannot resist torque "
            "about the line through them, nor can collinear contacts; with all contact normals "
            "parallel every unit-normal-force wrench lies in one hyperplane. Such a grasp is "
            "not force closure. Add contacts, use soft fingers (torsional_friction), or check "
            "the contact normals.",
            reason="rank_deficient",
            rank=rank,
        )
    return rank


def origin_separation(points: np.ndarray, *, rtol: float = SEPARATION_RTOL) -> float | None:
    """Distance of the origin from the convex hull of ``points`` when it is certainly outside.

    Exact, without the hull: the origin is outside ``conv(P)`` iff some ``u`` has
    ``P u >= 1`` (a separating hyperplane), and then the least-norm such ``u`` (least-distance
    programming, solved as NNLS: Lawson & Hanson 1974, ch. 23; the same routine as
    :func:`~taskgrasp.wrench.gws.min_norm_point`) gives the distance ``1 / ||u||`` and the
    nearest point ``u / ||u||^2``. A (p, 7) NNLS costs ~0.1 ms where the 6-D hull of the same
    32 points costs ~3 ms.

    Parameters
    ----------
    points : ndarray, shape (p, d)
        Finite points (e.g. wrenches, N).
    rtol : float
        The origin counts as outside only when the distance exceeds ``rtol`` times the largest
        point norm and the separating ``u`` is verified (``min P u >= 1 - 1e-9``).

    Returns
    -------
    float or None
        The distance (units of the points), or ``None`` when the origin is inside, on the
        boundary or too near it to decide here (the caller then builds the hull).
    """
    p, d = points.shape
    E = np.empty((d + 1, p))
    E[:d] = points.T
    E[d] = 1.0
    f = np.zeros(d + 1)
    f[d] = 1.0
    try:
        w, _ = nnls(E, f, maxiter=50 * p)
    except RuntimeError:  # iteration limit: undecided here
        return None
    r = E @ w - f
    if not r[d] < 0.0:  # r = 0 (E w = f): the origin is a convex combination of the points
        return None
    u = -r[:d] / r[d]
    norm = float(np.linalg.norm(u))
    scale = float(np.sqrt(np.max(np.einsum("ij,ij->i", points, points))))
    if not (np.isfinite(norm) and norm > 0.0) or float(np.min(points @ u)) < 1.0 - 1e-9:
        return None
    distance = 1.0 / norm
    return distance if distance > rtol * scale else None


def convex_hull_facets(points: np.ndarray, *, what: str = "wrench points") -> HullFacets:
    """Facets of the convex hull of full-dimensional points.

    Parameters
    ----------
    points : ndarray, shape (p, d)
        Finite points (validated by the caller).
    what : str
        Name used in error messages.

    Returns
    -------
    HullFacets

    Raises
    ------
    DegenerateGraspError
        ``reason="rank_deficient"`` when the points span fewer than ``d`` affine dimensions
        (zero-volume hull); ``reason="qhull"`` when qhull fails otherwise.
    """
    rank = check_full_rank(points, what)
    d = points.shape[1]
    hull = qhull_hull(points, what=what, rank=rank)
    eq = hull.equations
    keep = _first_of_each(_dedup_keys(eq))
    eq = eq[keep]
    return HullFacets(
        normals=np.ascontiguousarray(eq[:, :d]),
        offsets=-eq[:, d],
        volume=float(hull.volume),
        hull=hull,
    )


def qhull_hull(points: np.ndarray, *, what: str = "wrench points", rank: int) -> ConvexHull:
    """The qhull hull of full-dimensional ``points`` (p, d) whose affine ``rank`` (= d) the
    caller has checked (:func:`check_full_rank`): :data:`FAST_QHULL_OPTIONS` first, scipy's
    default on a precision error, :class:`DegenerateGraspError` (``reason="qhull"``) when both
    fail."""
    try:
        return _qhull(points)
    except QhullError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else repr(exc)
        raise DegenerateGraspError(
            f"{what}: qhull failed on {len(points)} points in {points.shape[1]}-D ({first}). "
            "The points are (nearly) degenerate; perturb or add contacts.",
            reason="qhull",
            rank=rank,
        ) from exc


def _dedup_keys(eq: np.ndarray) -> np.ndarray:
    """Integer keys (K, d + 1) of facet equations ``eq`` on the :data:`DEDUP_ATOL` grid (normals
    absolute, offsets relative to the largest offset): equal keys = one hyperplane."""
    d = eq.shape[1] - 1
    scale = np.ones(d + 1)
    scale[d] = max(float(np.max(np.abs(eq[:, d]))), 1e-300)
    return np.ascontiguousarray(np.round(eq / (DEDUP_ATOL * scale)).astype(np.int64))


def _first_of_each(q: np.ndarray) -> np.ndarray:
    """Sorted indices of the first row of each distinct row of ``q`` (K, c) int64."""
    rows = q.view(np.dtype((np.void, q.dtype.itemsize * q.shape[1]))).ravel()
    _, keep = np.unique(rows, return_index=True)
    keep.sort()
    return keep


def min_facet_offset(hull: ConvexHull) -> float:
    """``min(convex_hull_facets(points).offsets)`` of the same qhull ``hull``, bit for bit,
    deduplicating only the facets near the minimum.

    :func:`convex_hull_facets` keeps the first of each group of facets with equal
    :data:`DEDUP_ATOL` keys, and members of a group differ by less than one grid step ``g``
    (``DEDUP_ATOL`` x the largest offset) in offset. So the kept minimum lies below
    ``b_min + g`` (the kept member of the smallest offset's group), and a facet that is first
    of its group among the facets below ``b_min + 4 g`` but not among all facets has an
    earlier duplicate above ``b_min + 4 g``, hence an offset above ``b_min + 3 g``: the minimum
    over those first members is the kept minimum. Deduplicating the few facets near the
    minimum instead of all of them (~1,000 for 4 contacts x 8 edges in 6-D) saves ~0.4 ms.
    """
    eq = hull.equations
    d = eq.shape[1] - 1
    b = -eq[:, d]
    scale = np.ones(d + 1)  # as _dedup_keys, so the keys of these rows are the same
    scale[d] = max(float(np.max(np.abs(eq[:, d]))), 1e-300)
    near = np.flatnonzero(b <= float(np.min(b)) + 4.0 * DEDUP_ATOL * scale[d])
    q = np.ascontiguousarray(np.round(eq[near] / (DEDUP_ATOL * scale)).astype(np.int64))
    return float(np.min(b[near[_first_of_each(q)]]))


def _qhull(points: np.ndarray) -> ConvexHull:
    if FAST_QHULL_OPTIONS is not None:
        try:
            return ConvexHull(points, qhull_options=FAST_QHULL_OPTIONS)
        except QhullError:
            pass  # precision problem without merging: redo with scipy's default (merging)
    return ConvexHull(points)


def extreme_points(points: np.ndarray) -> np.ndarray:
    """Vertices of the convex hull of ``points`` in their own affine hull (any dimension).

    The points are projected onto the principal axes of their affine hull, so a set spanning
    ``r < d`` dimensions (e.g. one hard-finger contact's wrenches, r = 3) is pruned correctly.

    Parameters
    ----------
    points : ndarray, shape (p, d)

    Returns
    -------
    ndarray, shape (q, d)
        The hull vertices (a subset of the rows of ``points``).
    """
    if len(points) <= 1:
        return points
    centre = points.mean(axis=0)
    x = points - centre
    _, s, vt = np.linalg.svd(x, full_matrices=False)
    r = 0 if s[0] == 0.0 else int(np.sum(s > RANK_RTOL * s[0]))
    if r == 0:
        return points[:1]
    y = x @ vt[:r].T
    if r == 1:
        return points[[int(np.argmin(y[:, 0])), int(np.argmax(y[:, 0]))]]
    try:
        idx = ConvexHull(y).vertices
    except QhullError:  # nearly flat in the projected space: keep everything (conservative)
        return points
    return points[np.sort(idx)]


def minkowski_sum_vertices(sets, *, max_points: int = 20_000) -> np.ndarray:
    """Vertices of the Minkowski sum of convex hulls of point sets.

    Sums incrementally, pruning to extreme points after every summand (a vertex of ``A + B`` is
    a sum of vertices of ``A`` and ``B``).

    Parameters
    ----------
    sets : sequence of ndarray, each shape (p_i, d)
    max_points : int
        Largest candidate set ``|vertices so far| * p_i`` allowed at any step.

    Returns
    -------
    ndarray, shape (q, d)

    Raises
    ------
    WrenchSpaceTooLargeError
        When a step would exceed ``max_points`` candidates.
    """
    acc = np.zeros((1, sets[0].shape[1]))
    for i, s in enumerate(sets):
        n_cand = len(acc) * len(s)
        if n_cand > max_points:
            raise WrenchSpaceTooLargeError(
                f"Minkowski sum: step {i} would test {n_cand} candidate points (> max_points = "
                f"{max_points}). Use the L1 GWS, fewer pyramid edges, or raise max_points."
            )
        acc = extreme_points((acc[:, None, :] + s[None, :, :]).reshape(-1, acc.shape[1]))
    return acc
