"""Preprocessing for recorded gloves: bad-channel removal, dropouts, robust scaling, resampling.

Real data gloves are messier than the dissertation's description: stuck or saturated sensors,
channels that only jump between two levels, dropouts, irregular sampling, recordings of
different lengths, and sessions whose sensors read differently. LPP picks the directions of
smallest variation along the neighbourhood graph, so a constant or few-level channel can take
over the whole projection: such channels are removed before it.

:class:`GlovePreprocessor` is a fitted transformer over trajectories (object arrays of
``(n_i, d)``): every statistic (which channels to drop, medians, spreads) comes from the
training trajectories passed to ``fit`` only. Per-recording steps that have no fitted state
(filling dropouts, referencing to the open hand, resampling to a uniform rate) are applied to
each trajectory by itself. Recordings of different lengths need nothing: the Hausdorff distance
compares frame sets of any sizes.
"""

from __future__ import annotations

import numbers

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils.validation import check_is_fitted

from taskgrasp.recognition.trajectories import TrajectorySet, as_trajectory_array

__all__ = [
    "GlovePreprocessor",
    "fill_dropouts",
    "resample_trajectory",
    "resample_set",
]


def fill_dropouts(values: np.ndarray) -> np.ndarray:
    """Fill non-finite readings (dropouts) per channel by linear interpolation over frames.

    Leading and trailing gaps take the nearest finite reading. A channel without any finite
    reading stays NaN (the preprocessor drops it with the reason "no finite readings").

    Parameters
    ----------
    values : numpy.ndarray, shape (n, d)

    Returns
    -------
    numpy.ndarray, shape (n, d), float64
    """
    out = np.array(values, dtype=np.float64, copy=True)
    frames = np.arange(len(out))
    for c in range(out.shape[1]):
        ok = np.isfinite(out[:, c])
        if ok.all() or not ok.any():
            continue
        out[~ok, c] = np.interp(frames[~ok], frames[ok], out[ok, c])
    return out


def resample_trajectory(
    time_s: np.ndarray, values: np.ndarray, rate_hz: float, max_gap_s: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Resample one recording onto a uniform grid ``t0 + k / rate_hz`` (linear interpolation).

    Irregular time stamps and gaps are regularised; non-finite readings are dropped per channel
    before interpolating.

    Parameters
    ----------
    time_s : numpy.ndarray, shape (n,)
        Time stamps, s, strictly increasing.
    values : numpy.ndarray, shape (n, d)
    rate_hz : float
        Target rate, Hz.
    max_gap_s : float, optional
        Longest gap between samples that may be bridged; a longer gap raises ValueError.

    Returns
    -------
    time : numpy.ndarray, shape (m,)
        Uniform times from 0, s.
    values : numpy.ndarray, shape (m, d)
    """
    t = np.asarray(time_s, dtype=np.float64)
    v = np.asarray(values, dtype=np.float64)
    if t.ndim != 1 or v.ndim != 2 or len(t) != len(v) or len(t) < 2:
        raise ValueError(
            f"resample_trajectory needs time (n,) and values (n, d) with n >= 2; got shapes "
            f"{t.shape} and {v.shape}."
        )
    if not np.all(np.diff(t) > 0):
        raise ValueError("time stamps must be strictly increasing; sort the recording first.")
    if not (isinstance(rate_hz, numbers.Real) and rate_hz > 0):
        raise ValueError(f"rate_hz must be a positive number; got {rate_hz!r}.")
    if max_gap_s is not None and np.diff(t).max() > max_gap_s:
        raise ValueError(
            f"the recording has a gap of {np.diff(t).max():.3f} s, longer than max_gap_s="
            f"{max_gap_s} s; raise max_gap_s or drop the recording."
        )
    grid = t[0] + np.arange(int(np.floor((t[-1] - t[0]) * rate_hz + 1e-9)) + 1) / rate_hz
    out = np.empty((len(grid), v.shape[1]))
    for c in range(v.shape[1]):
        ok = np.isfinite(v[:, c])
        out[:, c] = np.interp(grid, t[ok], v[ok, c]) if ok.any() else np.nan
    return grid - t[0], out


def resample_set(tset: TrajectorySet, rate_hz: float, max_gap_s: float | None = None):
    """:func:`resample_trajectory` applied to every recording of a TrajectorySet (no state)."""
    if tset.times is None:
        raise ValueError("resample_set needs time stamps; this TrajectorySet has times=None.")
    times = np.empty(len(tset), dtype=object)
    values = []
    for i, (t, v) in enumerate(zip(tset.times, tset.X, strict=True)):
        times[i], resampled = resample_trajectory(t, v, rate_hz, max_gap_s)
        values.append(resampled)
    return TrajectorySet(
        X=as_trajectory_array(values),
        y=tset.y,
        trajectory_ids=tset.trajectory_ids,
        subjects=tset.subjects,
        objects=tset.objects,
        sessions=tset.sessions,
        times=times,
        channels=tset.channels,
        label_kind=tset.label_kind,
    )


class GlovePreprocessor(TransformerMixin, BaseEstimator):
    """Drop bad channels, fill dropouts, reference and robustly scale glove trajectories.

    ``fit`` inspects the pooled frames of the training trajectories channel by channel and
    drops, with a reason (``report_``), a channel that

    - has no finite readings;
    - is constant (all readings equal);
    - is stuck at a range limit (``limits``): at least ``stuck_fraction`` of its readings within
      ``limit_tol`` of the lower or upper limit;
    - is near-constant: the spread between its 1st and 99th percentile is below
      ``min_range`` (sensor units);
    - takes only a few levels: its ``max_levels`` most frequent values cover at least
      ``level_coverage`` of the readings (a two-level or three-level switch).

    ``transform`` keeps the remaining channels, fills dropouts (:func:`fill_dropouts`),
    optionally subtracts each recording's open-hand reference (mean of its first
    ``n_reference`` frames; removes per-session or per-user sensor offsets) and scales each
    channel robustly, ``(x - median) / IQR`` with the median and interquartile range of the
    training frames.

    Parameters
    ----------
    drop_channels : bool, default True
    limits : (float, float), default (0.0, 1.0)
        Sensor range (the 5DT glove is normalised to 0..1).
    limit_tol : float, default 1e-6
    stuck_fraction : float, default 0.9
    min_range : float, default 0.01
    max_levels : int, default 3
    level_coverage : float, default 0.99
    reference : {"none", "start"}, default "none"
    n_reference : int, default 5
    scaling : {"robust", "none"}, default "robust"
    channel_names : sequence of str or None
        Names for ``report_`` (default ``ch0, ch1, ...``).

    Attributes
    ----------
    kept_ : numpy.ndarray of int
        Indices of the kept input channels.
    report_ : pandas.DataFrame
        One row per input channel: ``channel``, ``kept``, ``reason`` ("" when kept), and the
        statistics the decision used (``p01_p99_range``, ``top_levels_coverage``,
        ``at_limit_fraction``).
    center_, scale_ : numpy.ndarray, shape (len(kept_),)
    """

    def __init__(
        self,
        *,
        drop_channels=True,
        limits=(0.0, 1.0),
        limit_tol=1e-6,
        stuck_fraction=0.9,
        min_range=0.01,
        max_levels=3,
        level_coverage=0.99,
        reference="none",
        n_reference=5,
        scaling="robust",
        channel_names=None,
    ):
        self.drop_channels = drop_channels
        self.limits = limits
        self.limit_tol = limit_tol
        self.stuck_fraction = stuck_fraction
        self.min_range = min_range
        self.max_levels = max_levels
        self.level_coverage = level_coverage
        self.reference = reference
        self.n_reference = n_reference
        self.scaling = scaling
        self.channel_names = channel_names

    def _check_params(self) -> None:
        if self.reference not in ("none", "start"):
            raise ValueError(f"reference must be 'none' or 'start'; got {self.reference!r}.")
        if self.scaling not in ("robust", "none"):
            raise ValueError(f"scaling must be 'robust' or 'none'; got {self.scaling!r}.")

    def _channel_verdict(self, values: np.ndarray) -> tuple[str, dict]:
        """Reason to drop one channel ("" to keep) and the statistics it rests on."""
        finite = values[np.isfinite(values)]
        stats = {
            "p01_p99_range": np.nan,
            "top_levels_coverage": np.nan,
            "at_limit_fraction": np.nan,
        }
        if finite.size == 0:
            return "no finite readings", stats
        lo, hi = self.limits
        p01, p99 = np.percentile(finite, [1, 99])
        _, counts = np.unique(finite, return_counts=True)
        cumulative = np.cumsum(np.sort(counts)[::-1]) / finite.size
        top = cumulative[min(self.max_levels, len(counts)) - 1]
        # fewest levels that reach the coverage (how many levels the channel really has)
        n_levels = int(np.searchsorted(cumulative, self.level_coverage - 1e-12) + 1)
        at_lo = np.mean(np.abs(finite - lo) <= self.limit_tol)
        at_hi = np.mean(np.abs(finite - hi) <= self.limit_tol)
        stats = {
            "p01_p99_range": float(p99 - p01),
            "top_levels_coverage": float(top),
            "at_limit_fraction": float(max(at_lo, at_hi)),
        }
        if finite.min() == finite.max():
            return f"constant at {finite[0]:.4g}", stats
        if max(at_lo, at_hi) >= self.stuck_fraction:
            limit = lo if at_lo >= at_hi else hi
            return (
                f"stuck at the limit {limit:g} in {100 * max(at_lo, at_hi):.1f}% of frames",
                stats,
            )
        if p99 - p01 < self.min_range:
            return f"near-constant: 1-99% range {p99 - p01:.3g} < {self.min_range:g}", stats
        if top >= self.level_coverage:
            return (
                f"only {n_levels} levels cover {100 * cumulative[n_levels - 1]:.1f}% of frames "
                f"({len(counts)} distinct values)",
                stats,
            )
        return "", stats

    def fit(self, X, y=None):
        """Decide the channels and the scaling from the training trajectories ``X``."""
        self._check_params()
        X = as_trajectory_array(X)
        frames = np.concatenate(list(X))
        d = frames.shape[1]
        names = (
            list(self.channel_names)
            if self.channel_names is not None
            else [f"ch{i}" for i in range(d)]
        )
        if len(names) != d:
            raise ValueError(f"channel_names has {len(names)} names for {d} channels.")
        rows, kept = [], []
        for c in range(d):
            reason, stats = self._channel_verdict(frames[:, c])
            if not self.drop_channels and reason != "no finite readings":
                reason = ""
            rows.append({"channel": names[c], "kept": not reason, "reason": reason, **stats})
            if not reason:
                kept.append(c)
        if not kept:
            raise ValueError(
                "GlovePreprocessor dropped every channel: "
                + "; ".join(f"{r['channel']}: {r['reason']}" for r in rows)
                + ". Check the recordings or relax the thresholds."
            )
        self.kept_ = np.asarray(kept, dtype=int)
        self.report_ = pd.DataFrame(rows)
        self.n_features_in_ = d
        self.channel_names_out_ = [names[c] for c in kept]
        prepared = np.concatenate([self._prepare(t) for t in X])
        if self.scaling == "robust":
            q25, self.center_, q75 = np.percentile(prepared, [25, 50, 75], axis=0)
            iqr = q75 - q25
            self.scale_ = np.where(iqr > 0, iqr, 1.0)
        else:
            self.center_ = np.zeros(len(kept))
            self.scale_ = np.ones(len(kept))
        return self

    def _prepare(self, traj: np.ndarray) -> np.ndarray:
        """Kept channels, dropouts filled, referenced (per recording, no fitted statistics)."""
        values = fill_dropouts(traj[:, self.kept_])
        if self.reference == "start":
            values = values - values[: self.n_reference].mean(axis=0)
        return values

    def transform(self, X):
        """Trajectories with the kept channels, filled, referenced and scaled."""
        check_is_fitted(self)
        X = as_trajectory_array(X)
        if X[0].shape[1] != self.n_features_in_:
            raise ValueError(
                f"GlovePreprocessor was fitted on {self.n_features_in_} channels; got "
                f"{X[0].shape[1]}."
            )
        return as_trajectory_array([(self._prepare(t) - self.center_) / self.scale_ for t in X])

    def dropped(self) -> pd.DataFrame:
        """The dropped channels and why (rows of ``report_`` with ``kept`` False)."""
        check_is_fitted(self)
        return self.report_.loc[~self.report_["kept"], ["channel", "reason"]].reset_index(drop=True)
