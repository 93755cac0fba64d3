"""Sampling a task wrench cluster: the dissertation's random down-sampling, and a KDE option.

The dissertation keeps the TWC non-parametric (the samples themselves, section 3.3.2) and draws
a smaller random subset to cut the cost of the coverage test. Every draw comes from the passed
``numpy.random.Generator``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["downsample", "kde_sample", "weighted_sample"]


def _check(wrenches) -> np.ndarray:
    w = np.asarray(wrenches, dtype=float)
    if w.ndim != 2 or w.shape[1] != 6 or len(w) == 0:
        raise ValueError(f"wrenches: expected a non-empty (n, 6) array, found shape {w.shape}")
    if not np.isfinite(w).all():
        raise ValueError("wrenches: found NaN or inf rows; drop them before sampling")
    return w


def downsample(wrenches, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` rows of ``wrenches`` (n_total, 6) drawn uniformly without replacement (all rows,
    in a random order, if ``n >= n_total``)."""
    w = _check(wrenches)
    if n < 1:
        raise ValueError(f"n: expected >= 1 samples, found {n}")
    idx = rng.permutation(len(w))[: min(n, len(w))]
    return w[idx]


def weighted_sample(wrenches, n: int, weights, rng: np.random.Generator) -> np.ndarray:
    """``n`` rows drawn with replacement with probabilities proportional to ``weights`` (n,)."""
    w = _check(wrenches)
    p = np.asarray(weights, dtype=float)
    if p.shape != (len(w),) or (p < 0).any() or not p.sum() > 0:
        raise ValueError(
            f"weights: expected {len(w)} non-negative weights with a positive sum, found shape "
            f"{p.shape}"
        )
    return w[rng.choice(len(w), size=n, replace=True, p=p / p.sum())]


def kde_sample(
    wrenches, n: int, rng: np.random.Generator, *, bandwidth: float | None = None
) -> np.ndarray:
    """``n`` draws from a Gaussian kernel density estimate of the TWC (smoothed bootstrap).

    Each draw is a random sample plus ``N(0, h^2 Sigma)`` noise, with ``Sigma`` the sample
    covariance and ``h`` Scott's factor ``n_total^(-1/(d+4))`` (d = 6) unless ``bandwidth``.
    """
    w = _check(wrenches)
    h = len(w) ** (-1.0 / 10.0) if bandwidth is None else float(bandwidth)
    cov = np.atleast_2d(np.cov(w, rowvar=False)) * h**2
    base = w[rng.integers(0, len(w), size=n)]
    # a covariance can be singular (a component that never varies): use its eigen-square-root
    vals, vecs = np.linalg.eigh(cov)
    root = vecs * np.sqrt(np.clip(vals, 0.0, None))
    return base + rng.standard_normal((n, 6)) @ root.T
