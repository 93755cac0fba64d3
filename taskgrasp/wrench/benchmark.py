"""Pure timing functions for the ``benchmark_wrench`` experiment (no MLflow, no Hydra).

Each function returns rows (a list of dicts, one per measured configuration) that an
experiment can print and log. Times are medians of ``repeats`` runs of
:func:`time.perf_counter` after one warm-up run, in seconds. Ratios > 1 mean "slower than the
reference named in the key". Random grasps and wrenches come from a seeded
:class:`numpy.random.Generator`.

Workload: point contacts on an ellipsoid (semi-axes 5 x 3 x 2 cm, COM at the centre,
``char_length`` = largest semi-axis), inward normals, 8-edge pyramids, mu = 1 (chapter 4);
only force-closure grasps are kept (rejection sampling). Task wrenches mimic a tool-tip
interaction (the pencil of Fig. 19): forces ~ N((0, 2, 3), diag(1, 1, 1.5)) N applied at a tip
4 cm below the COM, plus a little torque noise.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence

import numpy as np
from scipy.optimize import linprog
from scipy.spatial import ConvexHull

from .batch import evaluate_grasps, evaluate_wrench_space
from .coverage import coverage_curve
from .errors import DegenerateGraspError
from .grasp_matrix import primitive_wrenches
from .gws import GraspWrenchSpace
from .hull import FAST_QHULL_OPTIONS
from .metrics import k0

__all__ = [
    "SEMI_AXES",
    "benchmark_batch",
    "benchmark_coverage_curve",
    "benchmark_evaluation",
    "format_rows",
    "median_time",
    "median_times",
    "random_grasp",
    "random_task_wrenches",
    "run_all",
]

#: Semi-axes (m) of the benchmark ellipsoid; its largest is the characteristic length.
SEMI_AXES = (0.05, 0.03, 0.02)
CHAR_LENGTH = max(SEMI_AXES)


def median_time(fn: Callable[[], object], repeats: int = 7) -> float:
    """Median wall time (s) of ``repeats`` calls of ``fn`` after one warm-up call."""
    return median_times({"t": fn}, repeats)["t"]


def median_times(fns: dict[str, Callable[[], object]], repeats: int = 7) -> dict[str, float]:
    """Median wall times (s) of several callables, run interleaved.

    Each round calls every function once (after one warm-up round), so slow drifts of the
    machine's load affect all of them alike and their ratio stays meaningful.
    """
    for fn in fns.values():
        fn()
    ts: dict[str, list[float]] = {k: [] for k in fns}
    for _ in range(repeats):
        for k, fn in fns.items():
            t = time.perf_counter()
            fn()
            ts[k].append(time.perf_counter() - t)
    return {k: float(np.median(v)) for k, v in ts.items()}


def random_grasp(
    rng: np.random.Generator,
    n_contacts: int,
    *,
    mu: float = 1.0,
    m: int = 8,
    require_force_closure: bool = True,
    max_tries: int = 10_000,
):
    """Random contacts on the benchmark ellipsoid.

    Returns
    -------
    points, normals : ndarray, shape (n, 3)
        Contact points (m) and inward unit normals, object frame (COM at the origin).
    """
    ax = np.asarray(SEMI_AXES)
    for _ in range(max_tries):
        u = rng.standard_normal((n_contacts, 3))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        p = u * ax
        g = p / ax**2
        n = -g / np.linalg.norm(g, axis=1, keepdims=True)
        if not require_force_closure:
            return p, n
        try:
            gws = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH, mu=mu, m=m)
        except DegenerateGraspError:
            continue
        if gws.force_closure:
            return p, n
    raise RuntimeError(f"no force-closure grasp with {n_contacts} contacts in {max_tries} tries")


def random_task_wrenches(rng: np.random.Generator, n: int) -> np.ndarray:
    """Tool-tip task wrenches, shape (n, 6), N, torque / CHAR_LENGTH (see module doc)."""
    f = rng.normal([0.0, 2.0, 3.0], np.sqrt([1.0, 1.0, 1.5]), size=(n, 3))
    tip = np.array([0.0, 0.0, -0.04])
    tau = np.cross(tip, f) + rng.normal(0.0, 0.005, size=(n, 3))
    return np.hstack([f, tau / CHAR_LENGTH])


def _lp_member(V: np.ndarray, w: np.ndarray, k: float) -> bool:
    """w in k conv(V)?  Feasibility of  V^T lam = w, sum lam = k, lam >= 0  (HiGHS)."""
    A = np.vstack([V.T, np.ones(len(V))])
    res = linprog(np.zeros(len(V)), A_eq=A, b_eq=np.append(w, k), bounds=(0, None), method="highs")
    return res.status == 0


def benchmark_evaluation(
    *,
    n_contacts: Sequence[int] = (3, 4, 6, 10),
    n_wrenches: Sequence[int] = (1_000, 10_000),
    m: int = 8,
    mu: float = 1.0,
    repeats: int = 21,
    lp_max_wrenches: int = 200,
    seed: int = 0,
) -> list[dict]:
    """Full evaluation vs bare qhull vs per-wrench LP membership, per grasp.

    Our full evaluation is :func:`~taskgrasp.wrench.batch.evaluate_wrench_space` (qhull facets,
    dedup, force closure, signed epsilon, volume, every task wrench's gauge, sorted Q(k) curve,
    k_min, Q(k0)) on the primitive wrenches; ``t_eval_contacts_s`` adds building them from the
    contacts. The bare hull is ``scipy.spatial.ConvexHull`` on the same points with its default
    options (``t_hull_s``, "the qhull limit") and with the options our hull tries first
    (``t_hull_fast_s``, :data:`~taskgrasp.wrench.hull.FAST_QHULL_OPTIONS`); the second ratio
    is our overhead beyond qhull itself. The reference tests every task wrench for
    ``w in k0 * GWS`` with one :func:`scipy.optimize.linprog` each (Q at one k only, no curve);
    when the set is larger than ``lp_max_wrenches`` it is timed on a random subsample and
    extrapolated linearly (``lp_subsampled`` = True, ``lp_n_measured`` wrenches).
    """
    rng = np.random.default_rng(seed)
    rows = []
    for nc in n_contacts:
        p, n = random_grasp(rng, nc, mu=mu, m=m)
        prim = primitive_wrenches(p, n, char_length=CHAR_LENGTH, mu=mu, m=m)
        V = prim.reshape(-1, 6)
        gws = GraspWrenchSpace(V)
        for L in n_wrenches:
            W = random_task_wrenches(rng, L)
            kk = k0(W, 20.0)
            t = median_times(
                {
                    "hull": lambda V=V: ConvexHull(V),
                    "hull_fast": lambda V=V: ConvexHull(V, qhull_options=FAST_QHULL_OPTIONS),
                    "eval": lambda prim=prim, W=W, kk=kk: evaluate_wrench_space(prim, W, k=kk),
                    "eval_c": lambda p=p, n=n, W=W, kk=kk: evaluate_wrench_space(
                        primitive_wrenches(p, n, char_length=CHAR_LENGTH, mu=mu, m=m), W, k=kk
                    ),
                },
                repeats,
            )
            t_hull, t_eval, t_eval_c = t["hull"], t["eval"], t["eval_c"]
            t_hull_fast = t["hull_fast"]
            n_lp = min(L, lp_max_wrenches)
            sub = W[rng.choice(L, n_lp, replace=False)] if n_lp < L else W
            t0 = time.perf_counter()
            lp = np.array([_lp_member(V, w, kk) for w in sub])
            t_lp_meas = time.perf_counter() - t0
            ours = gws.contains(sub, kk)
            t_lp = t_lp_meas * L / n_lp
            ev = evaluate_wrench_space(prim, W, k=kk)
            rows.append(
                {
                    "benchmark": "evaluation",
                    "n_contacts": nc,
                    "n_edges": m,
                    "n_points": len(V),
                    "n_wrenches": L,
                    "n_facets": gws.n_facets,
                    "force_closure": gws.force_closure,
                    "k0": kk,
                    "coverage_k0": ev.coverage,
                    "t_hull_s": t_hull,
                    "t_hull_fast_s": t_hull_fast,
                    "t_eval_s": t_eval,
                    "t_eval_contacts_s": t_eval_c,
                    "ratio_eval_vs_hull": t_eval / t_hull,
                    "ratio_eval_vs_hull_fast": t_eval / t_hull_fast,
                    "t_lp_s": t_lp,
                    "lp_n_measured": n_lp,
                    "lp_subsampled": n_lp < L,
                    "lp_agreement": float(np.mean(lp == ours)),
                    "ratio_lp_vs_eval": t_lp / t_eval,
                    "repeats": repeats,
                }
            )
    return rows


def benchmark_coverage_curve(
    *,
    n_wrenches: int = 10_000,
    target_facets: int = 1_000,
    repeats: int = 21,
    seed: int = 0,
    max_tries: int = 200,
) -> list[dict]:
    """Time of the whole Q(k) curve for ``n_wrenches`` against a GWS with ~target facets.

    The grasp is the first force-closure random grasp (4-6 contacts) whose distinct facet
    count is within 15 % of ``target_facets`` (else the closest of ``max_tries``). Also times
    one direct membership pass (``gws.contains``, Q at a single k) for comparison.
    """
    rng = np.random.default_rng(seed)
    best = None
    for i in range(max_tries):
        p, n = random_grasp(rng, (4, 5, 6)[i % 3])
        gws = GraspWrenchSpace.from_contacts(p, n, char_length=CHAR_LENGTH)
        err = abs(gws.n_facets - target_facets)
        if best is None or err < best[0]:
            best = (err, gws)
        if err <= 0.15 * target_facets:
            break
    gws = best[1]
    W = random_task_wrenches(rng, n_wrenches)
    kk = k0(W, 20.0)
    t_curve = median_time(lambda: coverage_curve(gws, W), repeats)
    t_contains = median_time(lambda: gws.contains(W, kk), repeats)
    return [
        {
            "benchmark": "coverage_curve",
            "n_wrenches": n_wrenches,
            "n_facets": gws.n_facets,
            "t_curve_s": t_curve,
            "t_single_k_membership_s": t_contains,
            "ratio_curve_vs_single_k": t_curve / t_contains,
            "goal_s": 0.020,
            "repeats": repeats,
        }
    ]


def benchmark_batch(
    *,
    n_grasps: int = 1_000,
    n_contacts: int = 4,
    n_wrenches: int = 1_000,
    workers: int = 2,
    backends: Sequence[str] = ("threads", "processes", "processes_warm"),
    repeats: int = 3,
    seed: int = 0,
) -> list[dict]:
    """Batch of random force-closure grasps: serial vs ``workers`` in each backend.

    The serial run and every backend are timed interleaved in one median (one serial time
    for all rows). Serial is ``workers=1`` (BLAS limited to one thread, as inside the
    pools). ``"processes"`` starts a forkserver pool inside every call (start-up included);
    ``"processes_warm"`` reuses one pool passed as ``executor`` (start-up excluded).
    ``identical`` checks every metric array against the serial result bit for bit (NaN == NaN).
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    rng = np.random.default_rng(seed)
    grasps = [random_grasp(rng, n_contacts) for _ in range(n_grasps)]
    W = random_task_wrenches(rng, n_wrenches)
    kk = k0(W, 20.0)
    kw = dict(char_length=CHAR_LENGTH, k=kk)
    serial = evaluate_grasps(grasps, W, **kw)
    ctx = multiprocessing.get_context("forkserver" if os.name == "posix" else "spawn")
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx)
    par_kws = {
        b: dict(workers=workers, executor=pool)
        if b == "processes_warm"
        else dict(workers=workers, backend=b)
        for b in backends
    }
    try:
        pars = {b: evaluate_grasps(grasps, W, **par_kws[b], **kw) for b in backends}  # warm-up
        # one interleaved median: the serial reference is the same for every backend's row
        fns = {"serial": lambda: evaluate_grasps(grasps, W, **kw)}
        for b in backends:
            fns[b] = lambda par_kw=par_kws[b]: evaluate_grasps(grasps, W, **par_kw, **kw)
        t = median_times(fns, repeats)
    finally:
        pool.shutdown()
    rows = []
    for backend, par in pars.items():
        same = all(
            np.array_equal(getattr(serial, a), getattr(par, a), equal_nan=True)
            for a in ("epsilon_l1", "volume", "k_min", "coverage", "force_closure", "n_facets")
        )
        rows.append(
            {
                "benchmark": "batch",
                "backend": backend,
                "n_grasps": n_grasps,
                "n_contacts": n_contacts,
                "n_wrenches": n_wrenches,
                "workers": workers,
                "cpu_count": os.cpu_count(),
                "t_serial_s": t["serial"],
                "t_parallel_s": t[backend],
                "speedup": t["serial"] / t[backend],
                "grasps_per_s_serial": n_grasps / t["serial"],
                "grasps_per_s_parallel": n_grasps / t[backend],
                "identical": bool(same),
                "repeats": repeats,
            }
        )
    return rows


def run_all(*, seed: int = 0, quick: bool = False) -> dict[str, list[dict]]:
    """Every benchmark; ``quick`` shrinks sizes for a smoke run (numbers not meaningful)."""
    if quick:
        return {
            "evaluation": benchmark_evaluation(
                n_contacts=(3, 4), n_wrenches=(50,), repeats=1, lp_max_wrenches=10, seed=seed
            ),
            "coverage_curve": benchmark_coverage_curve(
                n_wrenches=200, target_facets=300, repeats=1, seed=seed, max_tries=5
            ),
            "batch": benchmark_batch(
                n_grasps=8, n_wrenches=50, repeats=1, seed=seed, backends=("threads",)
            ),
        }
    return {
        "evaluation": benchmark_evaluation(seed=seed),
        "coverage_curve": benchmark_coverage_curve(seed=seed),
        "batch": benchmark_batch(seed=seed),
    }


def format_rows(rows: list[dict], keys: Sequence[str] | None = None) -> str:
    """Plain-text table of rows (floats to 4 significant digits)."""
    if not rows:
        return ""
    keys = list(keys or rows[0].keys())

    def fmt(v):
        if isinstance(v, float):
            return f"{v:.4g}"
        return str(v)

    cells = [[fmt(r.get(k, "")) for k in keys] for r in rows]
    widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
    line = "  ".join(k.ljust(w) for k, w in zip(keys, widths, strict=True))
    out = [line, "  ".join("-" * w for w in widths)]
    out += ["  ".join(c.ljust(w) for c, w in zip(cs, widths, strict=True)) for cs in cells]
    return "\n".join(out)
