"""Distances between trajectories (point sets): Hausdorff (eqs. 6.2-6.4) and mean variants.

For trajectories ``X`` (shape (n, d)) and ``Y`` (shape (m, d)):

- directed Hausdorff ``d_h(X, Y) = max_{x in X} min_{y in Y} ||x - y||`` (eqs. 6.2, 6.3);
- Hausdorff ``D_H(X, Y) = max(d_h(X, Y), d_h(Y, X))`` (eq. 6.4);
- modified Hausdorff (Dubuisson & Jain 1994): the max over m of ``mean_{x in X} min_y ||x - y||``
  in both directions, a mean-of-nearest variant that one outlying frame cannot dominate;
- mean pairwise distance ``mean_{x, y} ||x - y||`` (the variant the dissertation names).

Time is ignored: a trajectory is the set of its frames, so the distances are invariant to
speed. Squared distances are summed coordinate by coordinate in order, and the square root is
taken last, exactly as :func:`scipy.spatial.distance.directed_hausdorff` does, so the results
are bit-identical to it.

:func:`pairwise_trajectory_distances` computes all pairs among N trajectories (or train x test)
with a compiled (numba), parallel version of the early-break algorithm of Taha & Hanbury (2015)
that scipy's ``directed_hausdorff`` implements one pair at a time (scipy visits the points in a
random order; here a few spread-out frames come first, then the frames in order, each search
starting where the previous one ended: no random draw, and the order changes only the speed,
never the result). Without numba a blocked numpy version computes the same numbers, slowly.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

try:  # numba is a dependency; the numpy fallback keeps the module importable without it
    import numba

    _HAVE_NUMBA = True
except ImportError:  # pragma: no cover - exercised only where numba is missing
    numba = None
    _HAVE_NUMBA = False

__all__ = [
    "METRICS",
    "directed_hausdorff_distance",
    "hausdorff_distance",
    "mean_pairwise_distance",
    "modified_hausdorff_distance",
    "pairwise_trajectory_distances",
]

_N_SEED = 12  # frames per trajectory visited first by the early-break search
_BLOCK = 2048  # rows of X per block in the numpy implementations (memory ~ BLOCK * m * 8 B)


def _as_points(X, name: str) -> np.ndarray:
    arr = np.ascontiguousarray(X, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[0] < 1:
        raise ValueError(
            f"{name} must be a trajectory of shape (n_frames, n_channels) with n_frames >= 1; "
            f"got shape {arr.shape}."
        )
    return arr


def _sq_dists(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """Squared distances, shape (len(X), len(Y)), summed over coordinates in order."""
    d = np.zeros((X.shape[0], Y.shape[0]))
    for k in range(X.shape[1]):
        diff = X[:, k, None] - Y[None, :, k]
        d += diff * diff
    return d


def _nearest_sq(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """``min_y ||x - y||^2`` for every x, shape (len(X),)."""
    return np.concatenate(
        [_sq_dists(X[i : i + _BLOCK], Y).min(axis=1) for i in range(0, len(X), _BLOCK)]
    )


def directed_hausdorff_distance(X, Y) -> float:
    """Directed Hausdorff distance ``max_x min_y ||x - y||`` (eq. 6.2).

    Parameters
    ----------
    X, Y : array_like, shapes (n, d) and (m, d)
        Trajectories (frames as rows), same units.

    Returns
    -------
    float
        Same units as the inputs; equals ``scipy.spatial.distance.directed_hausdorff(X, Y)[0]``.
    """
    X, Y = _as_points(X, "X"), _as_points(Y, "Y")
    _check_dims(X, Y)
    return float(math.sqrt(_nearest_sq(X, Y).max()))


def hausdorff_distance(X, Y) -> float:
    """Hausdorff distance ``max(d_h(X, Y), d_h(Y, X))`` between two trajectories (eq. 6.4)."""
    return max(directed_hausdorff_distance(X, Y), directed_hausdorff_distance(Y, X))


def modified_hausdorff_distance(X, Y) -> float:
    """``max(mean_x min_y ||x - y||, mean_y min_x ||x - y||)`` (Dubuisson & Jain 1994)."""
    X, Y = _as_points(X, "X"), _as_points(Y, "Y")
    _check_dims(X, Y)
    return float(max(np.sqrt(_nearest_sq(X, Y)).mean(), np.sqrt(_nearest_sq(Y, X)).mean()))


def mean_pairwise_distance(X, Y) -> float:
    """Mean Euclidean distance over all pairs of frames ``mean_{x, y} ||x - y||``."""
    X, Y = _as_points(X, "X"), _as_points(Y, "Y")
    _check_dims(X, Y)
    total = sum(np.sqrt(_sq_dists(X[i : i + _BLOCK], Y)).sum() for i in range(0, len(X), _BLOCK))
    return float(total / (len(X) * len(Y)))


def _check_dims(X: np.ndarray, Y: np.ndarray) -> None:
    if X.shape[1] != Y.shape[1]:
        raise ValueError(
            f"trajectories must have the same number of channels; got {X.shape[1]} and "
            f"{Y.shape[1]}. Project both with the same fitted transformer."
        )


#: Pairwise trajectory distances by name: name -> function(X, Y) -> float.
METRICS: dict[str, Callable[[np.ndarray, np.ndarray], float]] = {
    "hausdorff": hausdorff_distance,
    "modified_hausdorff": modified_hausdorff_distance,
    "mean_pairwise": mean_pairwise_distance,
}
_METRIC_CODES = {"hausdorff": 0, "modified_hausdorff": 1, "mean_pairwise": 2}


# --------------------------------------------------------------------------------------------
# All pairs
# --------------------------------------------------------------------------------------------


def _pack(trajectories: Sequence[np.ndarray], what: str) -> tuple[np.ndarray, np.ndarray, int]:
    trajs = [_as_points(t, f"{what}[{i}]") for i, t in enumerate(trajectories)]
    if not trajs:
        return np.zeros((0, 1)), np.zeros(1, dtype=np.int64), 0
    dims = {t.shape[1] for t in trajs}
    if len(dims) > 1:
        raise ValueError(
            f"all trajectories in {what} must have the same number of channels; found "
            f"{sorted(dims)}."
        )
    packed = np.concatenate(trajs)
    offsets = np.zeros(len(trajs) + 1, dtype=np.int64)
    offsets[1:] = np.cumsum([len(t) for t in trajs])
    return np.ascontiguousarray(packed), offsets, dims.pop()


def pairwise_trajectory_distances(
    A: Sequence[np.ndarray],
    B: Sequence[np.ndarray] | None = None,
    metric: str = "hausdorff",
    backend: str = "auto",
) -> np.ndarray:
    """Distance matrix between trajectories.

    Parameters
    ----------
    A : sequence of array_like, each shape (n_i, d)
        Trajectories (e.g. test trajectories).
    B : sequence of array_like, each shape (m_j, d), optional
        Second set (e.g. training trajectories). None: all pairs within ``A`` (symmetric, zero
        diagonal; each unordered pair is computed once).
    metric : {"hausdorff", "modified_hausdorff", "mean_pairwise"}
        See :data:`METRICS`.
    backend : {"auto", "numba", "numpy"}
        "auto": numba when installed. Both give identical numbers.

    Returns
    -------
    numpy.ndarray, shape (len(A), len(B))
        Distances in the units of the inputs. For ``metric="hausdorff"`` entry ``(i, j)``
        equals ``max(directed_hausdorff(A[i], B[j])[0], directed_hausdorff(B[j], A[i])[0])``
        of scipy exactly.
    """
    if metric not in _METRIC_CODES:
        raise ValueError(
            f"unknown trajectory metric {metric!r}; expected one of {sorted(_METRIC_CODES)}."
        )
    if backend not in ("auto", "numba", "numpy"):
        raise ValueError(f"backend must be 'auto', 'numba' or 'numpy'; got {backend!r}.")
    if backend == "numba" and not _HAVE_NUMBA:
        raise ImportError("backend='numba' needs numba: pip install numba (or backend='numpy').")
    use_numba = _HAVE_NUMBA and backend != "numpy"
    symmetric = B is None
    P, offA, dA = _pack(A, "A")
    if symmetric:
        Q, offB, dB = P, offA, dA
    else:
        Q, offB, dB = _pack(B, "B")
    nA, nB = len(offA) - 1, len(offB) - 1
    if nA == 0 or nB == 0:
        return np.zeros((nA, nB))
    if dA != dB:
        raise ValueError(
            f"A and B must have the same number of channels; A has {dA} and B has {dB}. "
            "Project both with the same fitted transformer."
        )
    if use_numba:
        return _pairwise_numba(P, offA, Q, offB, _METRIC_CODES[metric], symmetric)
    function = METRICS[metric]
    out = np.zeros((nA, nB))
    for a in range(nA):
        X = P[offA[a] : offA[a + 1]]
        for b in range(a + 1 if symmetric else 0, nB):
            out[a, b] = function(X, Q[offB[b] : offB[b + 1]])
            if symmetric:
                out[b, a] = out[a, b]
    return out


if _HAVE_NUMBA:

    @numba.njit(cache=True, nogil=True)
    def _directed_sq_nb(P, a0, a1, Q, b0, b1):  # pragma: no cover - compiled
        """Early-break directed Hausdorff, squared (scipy's arithmetic, exact same value).

        First ``_N_SEED`` frames spread over X (from the final pose back) raise the running
        maximum ``cmax``; then every frame of X in order. For each x the scan over Y starts at
        the frame that ended the previous scan (consecutive frames of a trajectory have close
        nearest neighbours) and stops as soon as some y is closer than ``sqrt(cmax)``: such an
        x cannot raise the maximum. The visiting order changes the speed, never the result.
        """
        dim = P.shape[1]
        n, m = a1 - a0, b1 - b0
        n_seed = min(_N_SEED, n)
        cmax = 0.0
        jstart = 0
        for ii in range(n_seed + n):
            i = a1 - 1 - (ii * n) // n_seed if ii < n_seed else a0 + ii - n_seed
            cmin = np.inf
            jbest = jstart
            broke = False
            for jj in range(m):
                j = jstart + jj
                if j >= m:
                    j -= m
                d = 0.0
                for k in range(dim):
                    diff = P[i, k] - Q[b0 + j, k]
                    d += diff * diff
                if d < cmax:
                    broke = True
                    jstart = j
                    break
                if d < cmin:
                    cmin = d
                    jbest = j
            if not broke:
                jstart = jbest
                if cmin >= cmax:
                    cmax = cmin
        return cmax

    @numba.njit(cache=True, nogil=True)
    def _modified_nb(P, a0, a1, Q, b0, b1):  # pragma: no cover - compiled
        """max(mean_x min_y ||x-y||, mean_y min_x ||x-y||)."""
        dim = P.shape[1]
        n, m = a1 - a0, b1 - b0
        colmin = np.full(m, np.inf)
        row_total = 0.0
        for i in range(a0, a1):
            rmin = np.inf
            for j in range(b0, b1):
                d = 0.0
                for k in range(dim):
                    diff = P[i, k] - Q[j, k]
                    d += diff * diff
                if d < rmin:
                    rmin = d
                if d < colmin[j - b0]:
                    colmin[j - b0] = d
            row_total += math.sqrt(rmin)
        col_total = 0.0
        for j in range(m):
            col_total += math.sqrt(colmin[j])
        return max(row_total / n, col_total / m)

    @numba.njit(cache=True, nogil=True, fastmath=False)
    def _mean_pairwise_nb(P, a0, a1, Q, b0, b1):  # pragma: no cover - compiled
        """mean_{x, y} ||x - y||."""
        dim = P.shape[1]
        total = 0.0
        for i in range(a0, a1):
            for j in range(b0, b1):
                d = 0.0
                for k in range(dim):
                    diff = P[i, k] - Q[j, k]
                    d += diff * diff
                total += math.sqrt(d)
        return total / ((a1 - a0) * (b1 - b0))

    @numba.njit(cache=True, parallel=True)
    def _pairwise_kernel(P, offA, Q, offB, code, symmetric):  # pragma: no cover - compiled
        nA, nB = offA.shape[0] - 1, offB.shape[0] - 1
        out = np.zeros((nA, nB))
        for r in numba.prange(nA):
            # interleave short and long rows of the triangle so the threads share the work
            a = r // 2 if r % 2 == 0 else nA - 1 - r // 2
            start = a + 1 if symmetric else 0
            for b in range(start, nB):
                if code == 0:
                    h1 = _directed_sq_nb(P, offA[a], offA[a + 1], Q, offB[b], offB[b + 1])
                    h2 = _directed_sq_nb(Q, offB[b], offB[b + 1], P, offA[a], offA[a + 1])
                    value = math.sqrt(max(h1, h2))
                elif code == 1:
                    value = _modified_nb(P, offA[a], offA[a + 1], Q, offB[b], offB[b + 1])
                else:
                    value = _mean_pairwise_nb(P, offA[a], offA[a + 1], Q, offB[b], offB[b + 1])
                out[a, b] = value
                if symmetric:
                    out[b, a] = value
        return out


def _pairwise_numba(P, offA, Q, offB, code, symmetric) -> np.ndarray:
    return _pairwise_kernel(P, offA, Q, offB, code, symmetric)
