"""Distribution study of task wrenches (dissertation section 3.3.2, Figs. 13-15).

Q-Q points of each wrench component against a uniform and a normal distribution, with two
goodness-of-fit statistics:

- ``ppcc``: the probability-plot correlation coefficient (Filliben 1975): the correlation of
  the Q-Q points (1 = a straight line = the shape matches, location and scale free);
- ``ks``: the Kolmogorov-Smirnov distance to the distribution fitted to the sample (uniform on
  [min, max]; normal with the sample mean and standard deviation). With fitted parameters the
  textbook KS p-values do not apply, so only the distance is reported.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

__all__ = ["COMPONENTS", "DISTRIBUTIONS", "distribution_study", "qq_points"]

COMPONENTS = ("fx", "fy", "fz", "tx", "ty", "tz")
DISTRIBUTIONS = ("uniform", "normal")


def qq_points(x, dist: str) -> tuple[np.ndarray, np.ndarray]:
    """(theoretical quantiles of the standard ``dist``, sorted sample) at positions
    ``(i - 0.5) / n``."""
    x = np.sort(np.asarray(x, float))
    if x.ndim != 1 or len(x) < 3 or not np.isfinite(x).all():
        raise ValueError(f"x: expected >= 3 finite values, found shape {x.shape}")
    p = (np.arange(1, len(x) + 1) - 0.5) / len(x)
    if dist == "uniform":
        q = p
    elif dist == "normal":
        q = stats.norm.ppf(p)
    else:
        raise ValueError(f"dist {dist!r}: expected one of {DISTRIBUTIONS}")
    return q, x


def _ks(x, dist):
    if dist == "uniform":
        lo, hi = x.min(), x.max()
        return stats.kstest(x, "uniform", args=(lo, hi - lo)).statistic
    return stats.kstest(x, "norm", args=(x.mean(), x.std(ddof=1))).statistic


def distribution_study(wrenches, task: str = "") -> pd.DataFrame:
    """One row per component x distribution: ``task, component, distribution, n, ppcc, ks``.

    A component with (numerically) no spread gets NaN statistics and ``reason = "constant"``.
    """
    w = np.asarray(wrenches, float)
    rows = []
    for j, comp in enumerate(COMPONENTS):
        x = w[:, j]
        for dist in DISTRIBUTIONS:
            if np.ptp(x) <= 1e-12 * max(1.0, np.abs(x).max()):
                rows.append(dict(task=task, component=comp, distribution=dist, n=len(x),
                                 ppcc=np.nan, ks=np.nan, reason="constant"))  # fmt: skip
                continue
            q, xs = qq_points(x, dist)
            rows.append(
                dict(task=task, component=comp, distribution=dist, n=len(x),
                     ppcc=float(np.corrcoef(q, xs)[0, 1]), ks=float(_ks(x, dist)), reason="")
            )  # fmt: skip
    return pd.DataFrame(rows)
