"""Statistics of execution trials: rate CIs, exact McNemar, paired bootstrap (issue #13).

The trials of Tables 1 and 5 are Bernoulli outcomes (success / failure). Two arms executed
under the **same** seeded perturbations (paired seeds, :mod:`taskgrasp.execution.runs`) are
compared on their paired outcomes:

- :func:`rate_ci`: the Wilson score interval (or Clopper-Pearson) of one success rate,
  ``scipy.stats.binomtest(k, n).proportion_ci``.
- :func:`mcnemar_exact`: the exact McNemar test: under H0 (no difference) the discordant pairs
  (``b`` = arm A succeeds and B fails, ``c`` = the reverse) split 1:1, so the two-sided p-value
  is ``binomtest(b, b + c, 0.5)``.
- :func:`paired_bootstrap_diff`: a percentile bootstrap CI of the paired success difference
  ``mean(a) - mean(b)``, resampling pairs with a seeded Generator (optionally within strata,
  e.g. one stratum per grasp pair, so every resample keeps every grasp).

The trials of one grasp share the grasp, so these intervals are conditional on the executed
grasps (the grasps themselves are not a random sample of a population of grasps).
"""

from __future__ import annotations

import numpy as np
from scipy.stats import binomtest

__all__ = ["bootstrap_mean_ci", "mcnemar_exact", "paired_bootstrap_diff", "rate_ci"]


def _bool(x, name: str) -> np.ndarray:
    a = np.asarray(x)
    if a.ndim != 1 or not (a.dtype == bool or np.isin(a, (0, 1)).all()):
        raise ValueError(f"{name} must be a 1-D array of booleans (or 0/1); found {a!r:.80}")
    return a.astype(bool)


def rate_ci(k: int, n: int, level: float = 0.95, method: str = "wilson") -> tuple:
    """``(rate, lo, hi)`` of ``k`` successes in ``n`` trials.

    Parameters
    ----------
    k, n : int
        Successes and trials (``0 <= k <= n``); ``n = 0`` gives NaNs.
    level : float
        Confidence level of the interval.
    method : {"wilson", "exact"}
        Wilson score interval, or Clopper-Pearson (``exact``), as in ``scipy.stats.binomtest``.
    """
    k, n = int(k), int(n)
    if n < 0 or not 0 <= k <= max(n, 0):
        raise ValueError(f"rate_ci: expected 0 <= k <= n; found k={k}, n={n}")
    if n == 0:
        return (float("nan"),) * 3
    ci = binomtest(k, n).proportion_ci(confidence_level=level, method=method)
    return k / n, float(ci.low), float(ci.high)


def mcnemar_exact(a, b) -> dict:
    """Exact McNemar test of paired outcomes ``a`` and ``b`` (booleans, one per pair).

    Returns ``{"pairs", "b", "c", "p"}``: ``b`` = pairs where ``a`` succeeded and ``b`` failed,
    ``c`` = the reverse, ``p`` = two-sided ``binomtest(b, b + c, 0.5)`` p-value (1.0 when
    there is no discordant pair).
    """
    a, b_ = _bool(a, "a"), _bool(b, "b")
    if a.shape != b_.shape:
        raise ValueError(f"mcnemar_exact: a and b must pair up; found {a.shape} and {b_.shape}")
    nb, nc = int(np.sum(a & ~b_)), int(np.sum(~a & b_))
    p = 1.0 if nb + nc == 0 else float(binomtest(nb, nb + nc, 0.5).pvalue)
    return {"pairs": len(a), "b": nb, "c": nc, "p": p}


def paired_bootstrap_diff(
    a,
    b,
    rng: np.random.Generator,
    *,
    n_boot: int = 2000,
    level: float = 0.95,
    groups=None,
) -> tuple:
    """``(diff, lo, hi)``: ``mean(a) - mean(b)`` of paired outcomes and its percentile
    bootstrap CI.

    Parameters
    ----------
    a, b : (n,) bool
        Paired outcomes (pair ``i`` = the same seed, and the same grasp pair).
    rng : numpy.random.Generator
        Seeded source of the resamples.
    n_boot : int
        Resamples.
    level : float
        Confidence level.
    groups : (n,) array, optional
        Strata: pairs are resampled within each group (each resample keeps every group's
        size); default one group.
    """
    a, b_ = _bool(a, "a"), _bool(b, "b")
    if a.shape != b_.shape:
        raise ValueError(
            f"paired_bootstrap_diff: a and b must pair up; found {a.shape} and {b_.shape}"
        )
    if len(a) == 0:
        return (float("nan"),) * 3
    return bootstrap_mean_ci(
        a.astype(float) - b_.astype(float), rng, n_boot=n_boot, level=level, groups=groups
    )


def bootstrap_mean_ci(
    d,
    rng: np.random.Generator,
    *,
    n_boot: int = 2000,
    level: float = 0.95,
    groups=None,
) -> tuple:
    """``(mean, lo, hi)`` of per-pair values ``d`` (n,) and their percentile bootstrap CI,
    resampling within ``groups`` (see :func:`paired_bootstrap_diff`); NaNs for ``n = 0``."""
    d = np.asarray(d, float)
    if d.ndim != 1 or not np.isfinite(d).all():
        raise ValueError(f"bootstrap_mean_ci: expected a finite 1-D array; found {d!r:.80}")
    if len(d) == 0:
        return (float("nan"),) * 3
    if n_boot < 1 or not 0 < level < 1:
        raise ValueError(f"bootstrap: n_boot >= 1 and 0 < level < 1; found {n_boot}, {level}")
    g = np.zeros(len(d), int) if groups is None else np.asarray(groups)
    if len(g) != len(d):
        raise ValueError(f"groups must have one entry per pair ({len(d)}); found {len(g)}")
    g = np.unique(g, return_inverse=True)[1].ravel()
    boots = np.zeros(n_boot)
    for k in np.unique(g):
        dk = d[g == k]
        idx = rng.integers(0, len(dk), size=(n_boot, len(dk)))
        boots += dk[idx].sum(axis=1)
    boots /= len(d)
    alpha = (1.0 - level) / 2.0
    lo, hi = np.quantile(boots, [alpha, 1.0 - alpha])
    return float(d.mean()), float(lo), float(hi)
