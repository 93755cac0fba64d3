"""Evaluate one grasp, or many grasps against one task wrench set, on several cores.

The per-grasp work is qhull plus a few BLAS calls, all of which release the GIL, so the default
backend is a thread pool (no pickling, no worker start-up); a process pool is available for
comparison (``backend="processes"``). BLAS is limited to one thread inside the batch (also on
the serial path) so that workers do not oversubscribe the cores and every path computes the
same floating-point operations: the parallel result is identical to the serial one.
"""

from __future__ import annotations

import math
import multiprocessing
import os
from collections.abc import Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor
from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np

from ._validate import positive_float, positive_int, wrenches6
from .coverage import CoverageCurve, coverage_curve
from .errors import DegenerateGraspError, WrenchInputError
from .grasp_matrix import primitive_wrenches
from .gws import GraspWrenchSpace

__all__ = [
    "BatchEvaluation",
    "GraspEvaluation",
    "evaluate_grasp",
    "evaluate_grasps",
    "evaluate_wrench_space",
]


@dataclass(frozen=True, eq=False)
class GraspEvaluation:
    """The standard quality set of one grasp (L1 unit GWS).

    Attributes
    ----------
    force_closure : bool
    epsilon_l1 : float
        Signed epsilon (N per N of total normal force).
    volume : float
        6-D volume of the L1 GWS.
    n_facets : int
        Distinct facet hyperplanes.
    k_min : float
        Smallest scale covering every task wrench (N); +inf if none.
    coverage : float
        Q(k) at the requested k; NaN when no k was requested.
    curve : CoverageCurve
        Q(k) for every k.
    """

    force_closure: bool
    epsilon_l1: float
    volume: float
    n_facets: int
    k_min: float
    coverage: float
    curve: CoverageCurve


def evaluate_wrench_space(primitive, task_wrenches, *, k: float | None = None) -> GraspEvaluation:
    """Hull, epsilon, volume and the coverage curve from primitive wrenches.

    Parameters
    ----------
    primitive : array_like, shape (n, e, 6)
        Primitive wrenches per contact (see
        :func:`~taskgrasp.wrench.grasp_matrix.primitive_wrenches`).
    task_wrenches : array_like, shape (L, 6)
        Task wrench cluster (N, object frame, same torque scaling).
    k : float, optional
        Scale at which to report Q (N), e.g. :func:`~taskgrasp.wrench.metrics.k0`.

    Returns
    -------
    GraspEvaluation

    Raises
    ------
    DegenerateGraspError
        When the GWS is not full-dimensional.
    """
    gws = GraspWrenchSpace.from_primitive_wrenches(primitive, norm="l1")
    return _evaluate_gws(gws, wrenches6(task_wrenches), k)


def evaluate_grasp(
    points,
    normals,
    task_wrenches,
    *,
    char_length: float,
    com=(0.0, 0.0, 0.0),
    mu=1.0,
    m: int = 8,
    torsional_friction: float | None = None,
    k: float | None = None,
    check_inward: bool = True,
) -> GraspEvaluation:
    """:func:`evaluate_wrench_space` from contact points (m) and inward unit normals (n, 3)."""
    w = primitive_wrenches(
        points,
        normals,
        char_length=char_length,
        com=com,
        mu=mu,
        m=m,
        torsional_friction=torsional_friction,
        check_inward=check_inward,
    )
    return evaluate_wrench_space(w, task_wrenches, k=k)


def _evaluate_gws(gws: GraspWrenchSpace, w: np.ndarray, k: float | None) -> GraspEvaluation:
    curve = coverage_curve(gws, w)
    return GraspEvaluation(
        force_closure=gws.force_closure,
        epsilon_l1=gws.epsilon,
        volume=gws.volume,
        n_facets=gws.n_facets,
        k_min=curve.k_min,
        coverage=float("nan") if k is None else curve(k),
        curve=curve,
    )


@dataclass(frozen=True, eq=False)
class BatchEvaluation:
    """Metrics of G grasps, one entry per grasp in input order.

    Attributes
    ----------
    force_closure : ndarray of bool, shape (G,)
    epsilon_l1, volume, k_min, coverage : ndarray, shape (G,)
        NaN for degenerate grasps (see ``reason``); ``coverage`` is NaN when no k was given.
    n_facets : ndarray of int, shape (G,)
        -1 for degenerate grasps.
    reason : ndarray of str (object), shape (G,)
        ``""`` for evaluated grasps, else ``"<code>: <message>"`` from DegenerateGraspError.
    curves : list of CoverageCurve or None, optional
        Per-grasp curves when requested (None entries for degenerate grasps).
    """

    force_closure: np.ndarray
    epsilon_l1: np.ndarray
    volume: np.ndarray
    k_min: np.ndarray
    coverage: np.ndarray
    n_facets: np.ndarray
    reason: np.ndarray
    curves: list | None = None

    def __len__(self) -> int:
        return len(self.force_closure)

    def to_rows(self) -> list[dict]:
        """One dict per grasp (for tables / logging)."""
        keys = ("force_closure", "epsilon_l1", "volume", "k_min", "coverage", "n_facets", "reason")
        return [
            {
                key: getattr(self, key)[i].item() if key != "reason" else self.reason[i]
                for key in keys
            }
            for i in range(len(self))
        ]


_Row = tuple  # (fc, eps, vol, kmin, cov, n_facets, reason, curve)


def _evaluate_chunk(grasps, w, params, k, keep_curves, offset, blas_threads=None) -> list[_Row]:
    with _blas_limit(blas_threads):
        return [
            _evaluate_one(p, n, w, params, k, keep_curves, offset + j)
            for j, (p, n) in enumerate(grasps)
        ]


def _evaluate_one(p, n, w, params, k, keep_curves, index) -> _Row:
    try:
        prim = primitive_wrenches(p, n, **params)
        ev = _evaluate_gws(GraspWrenchSpace.from_primitive_wrenches(prim, norm="l1"), w, k)
    except DegenerateGraspError as exc:
        nan = float("nan")
        return (False, nan, nan, nan, nan, -1, f"{exc.reason}: {exc}", None)
    except WrenchInputError as exc:
        raise WrenchInputError(f"grasps[{index}]: {exc}") from exc
    return (
        ev.force_closure,
        ev.epsilon_l1,
        ev.volume,
        ev.k_min,
        ev.coverage,
        ev.n_facets,
        "",
        ev.curve if keep_curves else None,
    )


_CONTROLLER = None


def _blas_limit(n: int | None):
    """Context limiting BLAS to ``n`` threads in this process (None: no change)."""
    global _CONTROLLER
    if n is None:
        return nullcontext()
    if _CONTROLLER is None:
        try:
            from threadpoolctl import ThreadpoolController
        except ImportError:  # pragma: no cover - threadpoolctl ships with scikit-learn
            return nullcontext()
        _CONTROLLER = ThreadpoolController()
    return _CONTROLLER.limit(limits=n, user_api="blas")


def evaluate_grasps(
    grasps: Sequence,
    task_wrenches,
    *,
    char_length: float,
    com=(0.0, 0.0, 0.0),
    mu=1.0,
    m: int = 8,
    torsional_friction: float | None = None,
    k: float | None = None,
    check_inward: bool = True,
    workers: int = 1,
    backend: str = "threads",
    chunk_size: int | None = None,
    executor: Executor | None = None,
    return_curves: bool = False,
    blas_threads: int | None = 1,
) -> BatchEvaluation:
    """Evaluate many grasps against one task wrench set.

    Parameters
    ----------
    grasps : sequence of (points, normals)
        Each ``points`` and ``normals`` of shape (n_i, 3) (m; inward unit normals), object
        frame; ``n_i`` may differ between grasps.
    task_wrenches : array_like, shape (L, 6)
        Task wrench cluster (N, object frame, torque / char_length).
    char_length, com, mu, m, torsional_friction, check_inward
        Contact model shared by all grasps (see
        :func:`~taskgrasp.wrench.grasp_matrix.primitive_wrenches`).
    k : float, optional
        Scale for the ``coverage`` column (N), e.g. ``k0(task_wrenches, f_max)``.
    workers : int
        Parallel workers (1 = serial in this thread, unless ``executor`` is given).
    backend : {"threads", "processes"}
        Pool made for ``workers > 1`` when no ``executor`` is given. Threads are the default:
        qhull and BLAS release the GIL. Processes use the ``forkserver`` start method
        (``spawn`` off POSIX), which re-imports the main module: a calling script needs the
        ``if __name__ == "__main__":`` guard; starting the pool costs a few hundred ms.
    chunk_size : int, optional
        Grasps per task; default ``ceil(G / (4 * workers))``.
    executor : concurrent.futures.Executor, optional
        A pool you own and reuse across calls (e.g. a ``ProcessPoolExecutor``, which then
        pays its start-up once); ``workers`` only sets the default chunking.
    return_curves : bool
        Keep every grasp's :class:`CoverageCurve`.
    blas_threads : int or None
        BLAS threads during the batch (1: no oversubscription, bit-identical paths;
        None: leave BLAS alone). Threads and the serial path set it once in this process
        for the whole call; process workers set it per chunk.

    Returns
    -------
    BatchEvaluation
        Identical (bit for bit) for every ``workers``/``backend``/``chunk_size``.
    """
    w = wrenches6(task_wrenches)
    workers = positive_int(workers, "workers", minimum=1)
    if backend not in ("threads", "processes"):
        raise WrenchInputError(f"backend: expected 'threads' or 'processes'; found {backend!r}.")
    if k is not None:
        k = positive_float(k, "k")
    params = dict(
        char_length=char_length,
        com=com,
        mu=mu,
        m=m,
        torsional_friction=torsional_friction,
        check_inward=check_inward,
    )
    grasps = list(grasps)
    G = len(grasps)
    if chunk_size is None:
        chunk_size = max(1, math.ceil(G / (4 * workers)))
    chunk_size = positive_int(chunk_size, "chunk_size", minimum=1)
    chunks = [(grasps[s : s + chunk_size], s) for s in range(0, G, chunk_size)]

    def run(ex: Executor, in_worker_blas: int | None):
        futs = [
            ex.submit(_evaluate_chunk, c, w, params, k, return_curves, s, in_worker_blas)
            for c, s in chunks
        ]
        return [f.result() for f in futs]

    if executor is not None:
        is_proc = isinstance(executor, ProcessPoolExecutor)
        with nullcontext() if is_proc else _blas_limit(blas_threads):
            parts = run(executor, blas_threads if is_proc else None)
    elif workers == 1 or G <= 1:
        with _blas_limit(blas_threads):
            parts = [_evaluate_chunk(c, w, params, k, return_curves, s) for c, s in chunks]
    elif backend == "threads":
        with _blas_limit(blas_threads), ThreadPoolExecutor(max_workers=workers) as ex:
            parts = run(ex, None)
    else:
        ctx = multiprocessing.get_context("forkserver" if os.name == "posix" else "spawn")
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as ex:
            parts = run(ex, blas_threads)
    rows = [r for part in parts for r in part]
    col = list(zip(*rows, strict=True)) if rows else [()] * 8
    return BatchEvaluation(
        force_closure=np.array(col[0], dtype=bool),
        epsilon_l1=np.array(col[1], dtype=np.float64),
        volume=np.array(col[2], dtype=np.float64),
        k_min=np.array(col[3], dtype=np.float64),
        coverage=np.array(col[4], dtype=np.float64),
        n_facets=np.array(col[5], dtype=np.int64),
        reason=np.array(col[6], dtype=object),
        curves=list(col[7]) if return_curves else None,
    )
