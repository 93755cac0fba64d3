"""Compare two task wrench clusters component by component (dissertation Figs. 13-14).

Per wrench component: the correlation ``qq_r`` of the two samples' matched quantiles (1 = the
Q-Q points lie on a straight line: the same distribution shape up to location and scale, the
dissertation's reading of its Figs. 13-14), the two-sample Kolmogorov-Smirnov statistic ``D``
(largest distance between the empirical CDFs; 0 = same distribution) with its asymptotic
p-value, the
1-Wasserstein distance (in the component's unit), and each sample's mean and standard
deviation. The samples are 100 Hz time series, so consecutive records are correlated and the
p-values are optimistic (they assume independent draws); ``D`` itself is the comparison.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

from .distribution import COMPONENTS

__all__ = ["compare_clusters", "two_sample_qq"]

UNITS = ("N", "N", "N", "N m", "N m", "N m")


def _check(w, name: str) -> np.ndarray:
    w = np.asarray(w, float)
    if w.ndim != 2 or w.shape[1] != 6 or len(w) < 3 or not np.isfinite(w).all():
        raise ValueError(f"{name}: expected a finite (n >= 3, 6) wrench array, found {w.shape}")
    return w


def compare_clusters(a, b, labels: tuple[str, str] = ("simulated", "recorded")) -> pd.DataFrame:
    """One row per component: ``component, unit, n_<a>, n_<b>, mean_/sd_<a|b>, qq_r, ks,
    ks_pvalue, wasserstein``, for (n, 6) wrench samples ``a`` and ``b`` (``qq_r`` is NaN when
    a component is constant on one side)."""
    a, b = _check(a, labels[0]), _check(b, labels[1])
    la, lb = labels
    rows = []
    for j, comp in enumerate(COMPONENTS):
        ks = stats.ks_2samp(a[:, j], b[:, j])
        qa, qb = two_sample_qq(a[:, j], b[:, j])
        r = np.corrcoef(qa, qb)[0, 1] if np.ptp(qa) > 0 and np.ptp(qb) > 0 else np.nan
        rows.append({
            "component": comp, "unit": UNITS[j], f"n_{la}": len(a), f"n_{lb}": len(b),
            f"mean_{la}": a[:, j].mean(), f"sd_{la}": a[:, j].std(ddof=1),
            f"mean_{lb}": b[:, j].mean(), f"sd_{lb}": b[:, j].std(ddof=1),
            "qq_r": float(r), "ks": float(ks.statistic), "ks_pvalue": float(ks.pvalue),
            "wasserstein": float(stats.wasserstein_distance(a[:, j], b[:, j])),
        })  # fmt: skip
    return pd.DataFrame(rows)


def two_sample_qq(x, y, n_quantiles: int = 200) -> tuple[np.ndarray, np.ndarray]:
    """Matching quantiles of samples ``x`` and ``y`` at probabilities ``(i - 0.5) / n``."""
    p = (np.arange(1, n_quantiles + 1) - 0.5) / n_quantiles
    return np.quantile(np.asarray(x, float), p), np.quantile(np.asarray(y, float), p)
