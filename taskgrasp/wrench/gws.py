"""The grasp wrench space (GWS) as a polytope: facets, force closure, membership, gauge.

Two unit GWS of Ferrari & Canny (1992), both in the object frame, torque divided by the
characteristic length (so a wrench is in newtons per newton of normal force):

``"l1"``
    ``conv(union_i W_i)``, ``W_i`` the primitive (pyramid-edge) wrenches of contact ``i``: the
    wrenches produced with total normal force exactly 1 (dissertation eq. 4.5). Eq. 4.5 is
    written with ``<= 1``, which adds the origin to the hull; for a force-closure grasp the
    origin is interior and both sets are identical. Without the added origin, a grasp that is
    not force closure has the origin outside (or on) the hull, so the signed epsilon becomes
    negative instead of a misleading 0.
``"linf"``
    The wrenches with every contact's normal force ``<= 1`` and at least one equal to 1. For a
    force-closure grasp this equals GraspIt!'s ``sum_i conv({0} u W_i)`` (Minkowski sum; the
    origin is interior so it is not a vertex). It is computed as
    ``conv(W_L1 u (vertices of that Minkowski sum) minus the all-zero-force vertex)``; a
    non-force-closure grasp then has the origin outside or on the boundary, as for L1.

The hull is ``{x : N x <= b}`` with unit outward normals ``N`` (K, 6) and offsets ``b`` (K,).

Gauge
-----
The gauge of a wrench ``w`` is the smallest ``k >= 0`` with ``w in k * GWS`` (``0 * GWS = {0}``),
i.e. the total normal force (N) the grasp needs to resist ``w``. Facet ``j`` requires
``n_j . w <= k b_j``: facets with ``b_j > 0`` bound ``k`` from below, facets with ``b_j < 0``
(origin outside) from above, and facets through the origin (``|b_j| <= tol``) require
``n_j . w <= 0``. So ``{k : w in k GWS}`` is an interval ``[lo, hi]`` (``hi = inf`` for
force-closure grasps); the gauge is ``lo``, and **+inf when the interval is empty**: ``w`` is
outside the cone ``{k x : k > 0, x in GWS}`` and no scale of this grasp resists it.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
from scipy.optimize import nnls

from ._validate import float_array, positive_float, wrenches6
from .errors import DegenerateGraspError, WrenchInputError
from .grasp_matrix import primitive_wrenches
from .hull import (
    check_full_rank,
    convex_hull_facets,
    min_facet_offset,
    minkowski_sum_vertices,
    origin_separation,
    qhull_hull,
)

__all__ = [
    "MEMBERSHIP_RTOL",
    "ORIGIN_RTOL",
    "GraspWrenchSpace",
    "gauge_intervals",
    "l1_epsilon",
    "min_norm_point",
]

#: A facet with ``|b_j| <= ORIGIN_RTOL * scale`` passes through the origin (``scale`` = largest
#: norm of the hull's generating points). Force closure requires every ``b_j`` above this.
ORIGIN_RTOL = 1e-12

#: Membership tolerance: ``w in k GWS`` iff ``N w - k b <= MEMBERSHIP_RTOL * k * scale``.
MEMBERSHIP_RTOL = 1e-9

# Wrench-by-facet block size. rows * K * 6 stays below OpenBLAS's multithreading threshold
# (65536 * 4 multiply-adds), so every block product runs single-threaded: waking BLAS threads for
# these thin (inner dimension 6) products was measured 1.3-25x slower on 2 cores, and the block
# (320 KiB) stays in L2.
_CHUNK_ELEMENTS = 40_960

NORMS = ("l1", "linf", "points")


class GraspWrenchSpace:
    """A full-dimensional grasp wrench space polytope and its facet equations.

    Construct with :meth:`from_contacts` or :meth:`from_primitive_wrenches`; the plain
    constructor takes the generating points directly (``norm="points"``, e.g. an analytic
    polytope).

    Parameters
    ----------
    points : array_like, shape (p, 6)
        Wrenches whose convex hull is the GWS (N, object frame, torque / char_length).
    norm : {"points", "l1", "linf"}
        How the points were generated (recorded; metrics use it to pick the right hull).
    primitive : ndarray, shape (n, e, 6), optional
        Primitive wrenches per contact, kept so the other norm's GWS can be built.
    char_length : float, optional
        Torque scale (m) used to build the wrenches; recorded, not used.

    Attributes
    ----------
    points : ndarray, shape (p, 6)
    normals : ndarray, shape (K, 6)
        Unit outward facet normals (distinct hyperplanes).
    offsets : ndarray, shape (K,)
        Signed distances of the facet hyperplanes from the origin: GWS = ``{x : N x <= b}``.
    volume : float
        6-D volume, N^6 per (N of normal force)^6.
    scale : float
        Largest norm of the generating points (N); sets the tolerances.
    hull : scipy.spatial.ConvexHull

    Raises
    ------
    DegenerateGraspError
        When the points span fewer than 6 affine dimensions or qhull fails.
    """

    def __init__(
        self,
        points,
        *,
        norm: str = "points",
        primitive: np.ndarray | None = None,
        char_length: float | None = None,
    ) -> None:
        if norm not in NORMS:
            raise WrenchInputError(f"norm: expected one of {NORMS}; found {norm!r}.")
        pts = float_array(points, "points", (6,))
        facets = convex_hull_facets(pts, what=f"{norm} grasp wrench space")
        self.points = pts
        self.normals = facets.normals
        self.offsets = facets.offsets
        self.volume = facets.volume
        self.hull = facets.hull
        self.norm = norm
        self.primitive = primitive
        self.char_length = char_length
        self.scale = float(np.sqrt(np.max(np.einsum("ij,ij->i", pts, pts))))

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_primitive_wrenches(
        cls,
        primitive,
        *,
        norm: str = "l1",
        char_length: float | None = None,
        max_points: int = 20_000,
    ) -> GraspWrenchSpace:
        """Build the L1 or L-infinity GWS from per-contact primitive wrenches.

        Parameters
        ----------
        primitive : array_like, shape (n, e, 6)
            ``e`` edge wrenches per contact (unit normal force), e.g. from
            :func:`~taskgrasp.wrench.grasp_matrix.primitive_wrenches`.
        norm : {"l1", "linf"}
        char_length : float, optional
            Recorded torque scale (m).
        max_points : int
            Cap on the candidate points of any step of the L-infinity Minkowski sum. The
            L-infinity GWS is intrinsically large: with 8-edge pyramids, 3 contacts give ~7e4
            facets (~1 s), 4 contacts ~5e5 facets (~11 s), 5 contacts ~2e6 facets (~100 s,
            29k candidates: over the default cap, so it raises
            :class:`~taskgrasp.wrench.errors.WrenchSpaceTooLargeError`). Use fewer pyramid
            edges or the L1 GWS for larger grasps.

        Raises
        ------
        DegenerateGraspError
            ``reason="too_few_contacts"`` for fewer than two contacts; see the class.
        """
        w = _checked_primitive(primitive, norm)
        flat = w.reshape(-1, 6)
        if norm == "l1":
            pts = flat
        elif norm == "linf":
            sets = [np.vstack([np.zeros((1, 6)), wi]) for wi in w]
            mink = minkowski_sum_vertices(sets, max_points=max_points)
            mink = mink[np.any(mink != 0.0, axis=1)]  # drop the all-zero-force vertex
            pts = np.vstack([flat, mink])
        else:
            raise WrenchInputError(f"norm: expected 'l1' or 'linf'; found {norm!r}.")
        return cls(pts, norm=norm, primitive=w, char_length=char_length)

    @classmethod
    def from_contacts(
        cls,
        points,
        normals,
        *,
        char_length: float,
        com=(0.0, 0.0, 0.0),
        mu=1.0,
        m: int = 8,
        torsional_friction: float | None = None,
        tangents=None,
        phase=0.0,
        normalize: bool = False,
        check_inward: bool = True,
        norm: str = "l1",
    ) -> GraspWrenchSpace:
        """Build the GWS of point contacts (see
        :func:`~taskgrasp.wrench.grasp_matrix.primitive_wrenches` for the parameters)."""
        w = primitive_wrenches(
            points,
            normals,
            char_length=char_length,
            com=com,
            mu=mu,
            m=m,
            torsional_friction=torsional_friction,
            tangents=tangents,
            phase=phase,
            normalize=normalize,
            check_inward=check_inward,
        )
        return cls.from_primitive_wrenches(w, norm=norm, char_length=char_length)

    def with_norm(self, norm: str) -> GraspWrenchSpace:
        """The GWS of the same contacts under another norm (cached)."""
        if norm == self.norm:
            return self
        cache = self.__dict__.setdefault("_other_norms", {})
        if norm not in cache:
            if self.primitive is None:
                raise WrenchInputError(
                    f"this GWS was built from raw points (norm={self.norm!r}); the {norm!r} GWS "
                    "needs the per-contact primitive wrenches. Build it with "
                    "GraspWrenchSpace.from_contacts or from_primitive_wrenches."
                )
            cache[norm] = GraspWrenchSpace.from_primitive_wrenches(
                self.primitive, norm=norm, char_length=self.char_length
            )
        return cache[norm]

    # ------------------------------------------------------------------ properties
    @property
    def n_facets(self) -> int:
        """Number of distinct facet hyperplanes K."""
        return len(self.offsets)

    @property
    def origin_tol(self) -> float:
        """Offsets with ``|b| <= origin_tol`` are facets through the origin (N)."""
        return ORIGIN_RTOL * self.scale

    @property
    def force_closure(self) -> bool:
        """Origin strictly inside the GWS (every ``b_j > origin_tol``)."""
        return bool(np.min(self.offsets) > self.origin_tol)

    @cached_property
    def epsilon(self) -> float:
        """Signed epsilon quality (N per N of normal force).

        ``min_j b_j`` (radius of the largest origin-centred ball inside) when the origin is
        inside or on the boundary; ``-distance(origin, GWS)`` when it is outside. Positive iff
        force closure (up to :data:`ORIGIN_RTOL`); ``0.0`` means the origin is on the boundary.
        """
        bmin = float(np.min(self.offsets))
        if bmin >= 0.0:
            return bmin
        return -float(np.linalg.norm(self.closest_point_to_origin))

    @cached_property
    def closest_point_to_origin(self) -> np.ndarray:
        """Point of the GWS nearest the origin, shape (6,) (the origin itself when inside)."""
        if np.min(self.offsets) >= 0.0:
            return np.zeros(6)
        return min_norm_point(self.normals, self.offsets)

    @cached_property
    def _polar_T(self) -> np.ndarray:
        # (6, K) columns n_j / b_j: the gauge of a force-closure GWS is max_j (n_j/b_j) . w
        return np.ascontiguousarray((self.normals / self.offsets[:, None]).T)

    # ------------------------------------------------------------------ queries
    def contains(self, wrenches, k: float = 1.0, *, rtol: float = MEMBERSHIP_RTOL):
        """Membership ``w in k * GWS`` of many wrenches at once (facet test, O(K L)).

        Parameters
        ----------
        wrenches : array_like, shape (L, 6) or (6,)
            Wrenches in N, object frame, torque / char_length.
        k : float
            Scale of the GWS (N of total normal force for L1), > 0.
        rtol : float
            Tolerance: ``n_j . w - k b_j <= rtol * k * scale`` for every facet.

        Returns
        -------
        ndarray of bool, shape (L,) (or bool for a single wrench)
        """
        single = np.ndim(wrenches) == 1
        w = wrenches6(wrenches, "wrenches")
        k = positive_float(k, "k")
        tol = rtol * k * self.scale
        kb = k * self.offsets
        out = np.empty(len(w), dtype=bool)
        nt = np.ascontiguousarray(self.normals.T)
        step = max(1, _CHUNK_ELEMENTS // self.n_facets)
        for s in range(0, len(w), step):
            d = w[s : s + step] @ nt
            d -= kb
            out[s : s + step] = np.max(d, axis=1) <= tol
        return bool(out[0]) if single else out

    def gauge_interval(self, wrenches):
        """Scales ``[lo, hi]`` of the GWS that contain each wrench.

        Parameters
        ----------
        wrenches : array_like, shape (L, 6)

        Returns
        -------
        lo, hi : ndarray, shape (L,)
            ``w in k GWS`` iff ``lo <= k <= hi``. ``hi = inf`` for force-closure grasps;
            ``lo = hi = inf`` when no scale contains ``w``.
        """
        w = wrenches6(wrenches, "wrenches")
        return gauge_intervals(self, w)

    def gauge(self, wrenches):
        """Smallest k >= 0 with ``w in k * GWS``; +inf when no scale contains ``w``.

        Parameters
        ----------
        wrenches : array_like, shape (L, 6) or (6,)

        Returns
        -------
        ndarray, shape (L,) (or float for a single wrench)
            In N of total normal force (L1) per N of wrench; positively homogeneous:
            ``gauge(c w) = c gauge(w)`` for ``c > 0``.
        """
        single = np.ndim(wrenches) == 1
        lo, _ = self.gauge_interval(wrenches)
        return float(lo[0]) if single else lo

    def __repr__(self) -> str:
        return (
            f"GraspWrenchSpace(norm={self.norm!r}, n_points={len(self.points)}, "
            f"n_facets={self.n_facets}, volume={self.volume:.6g}, "
            f"epsilon={self.epsilon:.6g}, force_closure={self.force_closure})"
        )


def _checked_primitive(primitive, norm: str) -> np.ndarray:
    """Primitive wrenches as a float (n, e, 6) array of at least two contacts, or raise."""
    w = np.asarray(primitive, dtype=np.float64)
    if w.ndim != 3 or w.shape[2] != 6:
        raise WrenchInputError(
            f"primitive: expected shape (n_contacts, n_edges, 6); found {w.shape}."
        )
    if not np.all(np.isfinite(w)):
        raise WrenchInputError("primitive: expected finite wrenches; found NaN or inf.")
    if w.shape[0] < 2:
        raise DegenerateGraspError(
            f"{norm} grasp wrench space: {w.shape[0]} contact(s); one point contact spans "
            "at most a 3-D (hard finger) or 4-D (soft finger) wrench subspace, so no "
            "6-D GWS exists. At least 2 contacts are needed (2 soft or 3+ hard fingers "
            "for force closure).",
            reason="too_few_contacts",
            rank=None,
        )
    return w


def l1_epsilon(primitive, *, char_length: float | None = None) -> tuple[float, bool]:
    """Signed L1 epsilon and force closure of primitive wrenches, the hull only when needed.

    Equal to ``GraspWrenchSpace.from_primitive_wrenches(primitive, norm="l1")``'s
    ``(epsilon, force_closure)``, with the same errors, but a grasp whose origin is certainly
    outside the L1 GWS (not force closure) skips the 6-D qhull:
    :func:`~taskgrasp.wrench.hull.origin_separation` gives the distance ``delta`` of the origin
    from the hull of the same points exactly (least-distance programming), and the epsilon is
    ``-delta``. That is the same quantity the hull path computes
    (``-||min_norm_point(facets)||``) by another exact route, so the two agree to rounding
    (1e-12 absolute on our test grasps), not bit for bit. A force-closure grasp (or one within
    ``SEPARATION_RTOL`` of the boundary) builds the hull as before: its epsilon is bit for bit
    the hull's. One more difference: a non-closure grasp whose hull qhull cannot build (both
    option sets failing, full rank) gets its separation instead of ``reason="qhull"``.

    A grasp that needs the hull is not built as a :class:`GraspWrenchSpace`: the rank is
    tested once, and the epsilon (the smallest facet offset when it is >= 0) comes from
    :func:`~taskgrasp.wrench.hull.min_facet_offset` on the same qhull hull, which
    deduplicates only the facets near the minimum; epsilon and force closure are the
    GraspWrenchSpace's bit for bit (tested). A negative smallest offset (the origin outside,
    within ``SEPARATION_RTOL`` of the hull) builds the GraspWrenchSpace for its nearest point.

    Parameters
    ----------
    primitive : array_like, shape (n, e, 6)
        Primitive wrenches per contact (N per N of normal force, object frame, torque /
        char_length).
    char_length : float, optional
        Recorded on the hull when one is built (m).

    Returns
    -------
    epsilon : float
        N per N of total normal force; negative = not force closure.
    force_closure : bool

    Raises
    ------
    DegenerateGraspError
        As :meth:`GraspWrenchSpace.from_primitive_wrenches` (too few contacts, rank
        deficient, qhull failure of a grasp that needed the hull).
    """
    w = _checked_primitive(primitive, "l1")
    pts = w.reshape(-1, 6)
    what = "l1 grasp wrench space"
    rank = check_full_rank(pts, what)
    delta = origin_separation(pts)
    if delta is not None:
        return -delta, False
    # the origin inside or near the boundary: the GWS's epsilon is its smallest facet offset
    bmin = min_facet_offset(qhull_hull(pts, what=what, rank=rank))
    if bmin >= 0.0:
        scale = float(np.sqrt(np.max(np.einsum("ij,ij->i", pts, pts))))
        return bmin, bool(bmin > ORIGIN_RTOL * scale)
    gws = GraspWrenchSpace.from_primitive_wrenches(w, norm="l1", char_length=char_length)
    return float(gws.epsilon), bool(gws.force_closure)


def gauge_intervals(gws: GraspWrenchSpace, w: np.ndarray):
    """Gauge intervals ``[lo, hi]`` of validated wrenches ``w`` (L, 6); see the module doc."""
    b = gws.offsets
    tol = gws.origin_tol
    L, K = len(w), len(b)
    lo = np.empty(L)
    hi = np.full(L, np.inf)
    step = max(1, _CHUNK_ELEMENTS // K)
    if np.min(b) > tol:  # force closure: lo = max_j (n_j . w) / b_j
        pt = gws._polar_T
        buf = np.empty((min(step, L), K))
        for s in range(0, L, step):
            blk = buf[: min(step, L - s)]
            np.matmul(w[s : s + step], pt, out=blk)
            np.max(blk, axis=1, out=lo[s : s + step])
        np.maximum(lo, 0.0, out=lo)
        return lo, hi
    nt = np.ascontiguousarray(gws.normals.T)
    pos, neg = b > tol, b < -tol
    zer = ~(pos | neg)
    wn = np.linalg.norm(w, axis=1)
    for s in range(0, L, step):
        d = w[s : s + step] @ nt
        sl = slice(s, s + len(d))
        lo[sl] = np.max(d[:, pos] / b[pos], axis=1, initial=0.0)
        if np.any(neg):
            hi[sl] = np.min(d[:, neg] / b[neg], axis=1)
        bad = lo[sl] > hi[sl]
        if np.any(zer):
            bad |= np.max(d[:, zer], axis=1) > ORIGIN_RTOL * wn[sl]
        lo[sl][bad] = np.inf
        hi[sl][bad] = np.inf
    return lo, hi


def min_norm_point(normals: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """Point of ``{x : N x <= b}`` nearest the origin (exact; Lawson & Hanson's LDP via NNLS).

    Parameters
    ----------
    normals : ndarray, shape (K, d)
    offsets : ndarray, shape (K,)

    Returns
    -------
    ndarray, shape (d,)
    """
    d = normals.shape[1]
    E = np.vstack([-normals.T, -offsets[None, :]])  # G = -N, h = -b:  G x >= h
    f = np.zeros(d + 1)
    f[-1] = 1.0
    u, _ = nnls(E, f, maxiter=50 * E.shape[1])
    r = E @ u - f
    if abs(r[-1]) < 1e-300:
        raise DegenerateGraspError(
            "min_norm_point: the facet system is infeasible (empty polytope).", reason="qhull"
        )
    return -r[:d] / r[-1]
