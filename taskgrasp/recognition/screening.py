"""Channel screening of glove recordings: constant, stuck, switch-like and session-pinned channels.

A recorded glove has channels that carry no grasp information: a sensor that never moves, one
that is stuck (its readings span a tiny range), one that only jumps between two levels (a
loose contact behaving like a switch), and one that is pinned at a single value in one
recording session but moves in another (e.g. a channel that reads exactly full scale in every
file of one session). The last kind is the dangerous one: it separates sessions, not classes,
so a model trained on one session and tested on the other sees a channel it never saw move.

:func:`screen_channels` is a pure function on a glove table, a
:class:`~taskgrasp.recognition.trajectories.TrajectorySet` or a list of trajectories; it
returns one row per channel with its flag, the reason in words and the numbers the decision
rests on (for the importer to print, and for the report). :class:`ChannelScreen` is the same
screening as a pipeline step: fitted on the training trajectories only, it drops the flagged
channels and scales the rest (min-max or standard, statistics of the training frames).

Flags, checked in this order (the first that applies is the channel's flag):

``constant``
    All readings equal (within ``tol``).
``session_confounded``
    With sessions: constant in at least one session and varying (1-99 % range >= ``min_range``)
    in another. Without sessions (a pipeline step sees no sessions): constant at one common
    value in at least ``min_pinned_fraction`` of the recordings, recordings of at least two
    classes among them, and varying in the others (a session-pinned channel looks like this).
``stuck``
    The spread between the 1st and 99th percentile of the readings is below ``min_range``.
``two_level``
    The ``max_levels`` most frequent values cover at least ``level_coverage`` of the readings.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import pyarrow as pa
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.preprocessing import MinMaxScaler, StandardScaler
from sklearn.utils.validation import check_is_fitted

from taskgrasp.data.glove_layout import GloveLayout
from taskgrasp.recognition.trajectories import (
    TrajectorySet,
    as_trajectory_array,
    trajectories_from_table,
)

__all__ = ["FLAGS", "SCREEN_COLUMNS", "ChannelScreen", "screen_channels", "screening_lines"]

#: Screening flags, in the order they are checked.
FLAGS = ("constant", "session_confounded", "stuck", "two_level")

#: Columns of :func:`screen_channels`' table.
SCREEN_COLUMNS = (
    "channel",
    "group",
    "flag",
    "reason",
    "min",
    "max",
    "range_p01_p99",
    "n_values",
    "top_levels_coverage",
    "pinned_recordings",
    "n_recordings",
    "session_ranges",
)


def _spread(values: np.ndarray) -> float:
    """1st-99th percentile spread of finite readings (nan without any)."""
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return float("nan")
    p01, p99 = np.percentile(finite, [1, 99])
    return float(p99 - p01)


def _level_coverage(values: np.ndarray, max_levels: int) -> tuple[int, float]:
    """Number of distinct values and the share of readings of the ``max_levels`` most common."""
    _, counts = np.unique(values, return_counts=True)
    top = np.sort(counts)[::-1][:max_levels].sum() / values.size
    return int(len(counts)), float(top)


def _session_verdict(
    per_rec: list[np.ndarray], sessions: np.ndarray, names: np.ndarray, tol: float, min_range: float
) -> tuple[str, str]:
    """Reason (or "") for a channel constant in one session and varying in another."""
    parts, pinned, varying = [], [], []
    for name in names:
        values = np.concatenate([v for v, s in zip(per_rec, sessions, strict=True) if s == name])
        spread = _spread(values)
        parts.append(f"{name}: {spread:.3g}")
        if np.ptp(values) <= tol:
            pinned.append(f"{name} ({np.sum(sessions == name)} recordings at {values[0]:.4g})")
        elif spread >= min_range:
            varying.append(f"{name} (1-99% range {spread:.3g})")
    ranges = ", ".join(parts)
    if pinned and varying:
        return (
            f"constant in session {', '.join(pinned)}, varying in {', '.join(varying)}",
            ranges,
        )
    return "", ranges


def _pinned_verdict(
    per_rec: list[np.ndarray], labels: np.ndarray | None, tol: float, min_range: float, frac: float
) -> tuple[str, int]:
    """Reason (or "") for a channel pinned at one value in a part of the recordings only."""
    constant = np.array([np.ptp(v) <= tol for v in per_rec])
    n_pinned = int(constant.sum())
    if n_pinned == 0 or n_pinned == len(per_rec) or n_pinned < frac * len(per_rec):
        return "", n_pinned
    levels = np.array([v[0] for v, c in zip(per_rec, constant, strict=True) if c])
    rest = _spread(np.concatenate([v for v, c in zip(per_rec, constant, strict=True) if not c]))
    n_classes = len(np.unique(labels[constant])) if labels is not None else 2
    if np.ptp(levels) > tol or rest < min_range or n_classes < 2:
        return "", n_pinned
    return (
        f"constant at {levels[0]:.4g} in {n_pinned} of {len(per_rec)} recordings "
        f"({n_classes} classes), varying in the others (1-99% range {rest:.3g}): pinned like a "
        "session-specific channel",
        n_pinned,
    )


def _as_set(data, channels: Sequence[str] | None) -> tuple[np.ndarray, tuple, object, dict]:
    """Trajectories, channel names, sessions and groups of any screening input."""
    groups: dict = {}
    sessions = labels = None
    if isinstance(data, pa.Table):
        groups = dict(GloveLayout.from_schema(data.schema).groups)
        data = trajectories_from_table(data)
    if isinstance(data, TrajectorySet):
        X, sessions, labels = data.X, data.sessions, data.y
        channels = channels if channels is not None else data.channels
    else:
        X = as_trajectory_array(data)
    d = X[0].shape[1] if len(X) else 0
    names = tuple(channels) if channels else tuple(f"ch{i}" for i in range(d))
    if len(names) != d:
        raise ValueError(f"screen_channels: {len(names)} channel names for {d} channels.")
    return X, names, (sessions, labels), groups


def screen_channels(
    data,
    channels: Sequence[str] | None = None,
    *,
    labels: np.ndarray | None = None,
    tol: float = 1e-9,
    min_range: float = 0.01,
    max_levels: int = 2,
    level_coverage: float = 0.99,
    min_pinned_fraction: float = 0.1,
) -> pd.DataFrame:
    """Screen every channel of glove recordings; one row per channel with flag and reason.

    Parameters
    ----------
    data : pyarrow.Table, TrajectorySet or sequence of (n_i, d) arrays
        A glove table (its layout gives names, groups and sessions), a trajectory set (its
        channels, sessions and labels) or bare trajectories (no sessions).
    channels : sequence of str, optional
        Channel names (default: the data's, else ``ch0 ..``).
    labels : numpy.ndarray, shape (N,), optional
        Class of each recording for bare trajectories (the pinned check needs two classes).
    tol : float
        Readings within ``tol`` of each other count as equal (sensor units, 0..1).
    min_range : float
        A 1-99 % spread below this is stuck; a session's at or above it is varying.
    max_levels : int
        Levels of a switch-like channel (2: two-level).
    level_coverage : float
        Share of readings the ``max_levels`` most common values must cover (0..1).
    min_pinned_fraction : float
        Without sessions: least share of recordings a pinned channel is constant in.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`SCREEN_COLUMNS`: ``flag`` is one of :data:`FLAGS` or ``""`` (kept);
        ``reason`` says why in words; ``min``, ``max``, ``range_p01_p99`` (sensor units),
        ``n_values`` (distinct readings), ``top_levels_coverage``, ``pinned_recordings``
        (recordings in which the channel is constant), ``n_recordings`` and
        ``session_ranges`` (1-99 % spread per session, "" without sessions).
    """
    X, names, (sessions, set_labels), groups = _as_set(data, channels)
    if len(X) == 0:
        raise ValueError("screen_channels needs at least one recording; got none.")
    labels = set_labels if labels is None else np.asarray(labels)
    group_of = {s: g for g, members in groups.items() for s in members}
    session_names = np.unique(sessions) if sessions is not None else np.array([])
    frames = np.concatenate(list(X))
    rows = []
    for c, name in enumerate(names):
        per_rec = [t[:, c][np.isfinite(t[:, c])] for t in X]
        values = frames[:, c][np.isfinite(frames[:, c])]
        row = {"channel": name, "group": group_of.get(name, ""), "flag": "", "reason": ""}
        if values.size == 0:
            rows.append({**row, "flag": "constant", "reason": "no finite readings"})
            continue
        spread = _spread(values)
        n_values, top = _level_coverage(values, max_levels)
        has = np.array([v.size > 0 for v in per_rec])
        pinned_reason, n_pinned = _pinned_verdict(
            [v for v in per_rec if v.size],
            None if labels is None else labels[has],
            tol,
            min_range,
            min_pinned_fraction,
        )
        session_reason, ranges = "", ""
        if len(session_names) > 1:
            session_reason, ranges = _session_verdict(
                per_rec, sessions, session_names, tol, min_range
            )
            pinned_reason = ""  # sessions known: the session check decides
        row |= {
            "min": float(values.min()),
            "max": float(values.max()),
            "range_p01_p99": spread,
            "n_values": n_values,
            "top_levels_coverage": top,
            "pinned_recordings": n_pinned,
            "n_recordings": len(X),
            "session_ranges": ranges,
        }
        if np.ptp(values) <= tol:
            row |= {"flag": "constant", "reason": f"constant at {values[0]:.4g}"}
        elif session_reason or pinned_reason:
            row |= {"flag": "session_confounded", "reason": session_reason or pinned_reason}
        elif spread < min_range:
            row |= {"flag": "stuck", "reason": f"1-99% range {spread:.3g} < {min_range:g}"}
        elif top >= level_coverage:
            row |= {
                "flag": "two_level" if max_levels == 2 else f"{max_levels}_level",
                "reason": f"its {max_levels} most common values cover {100 * top:.1f}% of "
                f"readings ({n_values} distinct values)",
            }
        rows.append(row)
    return pd.DataFrame(rows, columns=list(SCREEN_COLUMNS))


def excluded_channels(spec, report: pd.DataFrame) -> tuple[str, ...]:
    """The channels a run leaves out of every fold: none, those ``report`` flags, or a list.

    Parameters
    ----------
    spec : None, "flagged" or sequence of str
        None or empty: none. ``"flagged"``: every channel the whole-dataset screening
        ``report`` (:func:`screen_channels`) flags; it reads every session's readings but no
        label, so a channel pinned in a test session only is found too. A sequence: those
        channel names.
    report : pandas.DataFrame
        :func:`screen_channels` of the whole dataset.
    """
    if not spec:
        return ()
    if isinstance(spec, str):
        if spec != "flagged":
            raise ValueError(
                f"exclude_channels must be null, 'flagged' or a list of channel names; got {spec!r}"
            )
        return tuple(report.loc[report["flag"] != "", "channel"])
    return tuple(str(c) for c in spec)


def screening_lines(report: pd.DataFrame) -> list[str]:
    """One printable line per flagged channel of a :func:`screen_channels` table.

    E.g. ``"palm_arch: session_confounded: constant in session s1 (84 recordings at 1), ..."``;
    ``["no channel flagged (23 channels)"]`` when none is.
    """
    flagged = report[report["flag"] != ""]
    if flagged.empty:
        return [f"no channel flagged ({len(report)} channels)"]
    return [f"{r.channel}: {r.flag}: {r.reason}" for r in flagged.itertuples()]


class ChannelScreen(TransformerMixin, BaseEstimator):
    """Pipeline step: drop the channels :func:`screen_channels` flags, scale the rest.

    ``fit`` screens the training trajectories only (no sessions reach a pipeline step, so a
    session-pinned channel is found by its pinned recordings) and fits the scaler on the kept
    channels of the training frames; ``transform`` keeps those channels and scales them.

    Parameters
    ----------
    screen : bool, default True
        Drop flagged channels (False: keep every channel, only scale).
    flags : sequence of str, default all of :data:`FLAGS`
        Which flags drop a channel.
    scaling : {"minmax", "standard", "none"}, default "minmax"
        ``MinMaxScaler`` (training range to 0..1) or ``StandardScaler`` over training frames.
    tol, min_range, max_levels, level_coverage, min_pinned_fraction
        Thresholds of :func:`screen_channels`.
    channel_names : sequence of str, optional
        Names for the report (default ``ch0 ..``).

    Attributes
    ----------
    report_ : pandas.DataFrame
        :func:`screen_channels` of the training trajectories.
    kept_ : numpy.ndarray of int
        Indices of the kept channels.
    scaler_ : sklearn transformer or None
    """

    def __init__(
        self,
        *,
        screen=True,
        flags=FLAGS,
        scaling="minmax",
        tol=1e-9,
        min_range=0.01,
        max_levels=2,
        level_coverage=0.99,
        min_pinned_fraction=0.1,
        channel_names=None,
    ):
        self.screen = screen
        self.flags = flags
        self.scaling = scaling
        self.tol = tol
        self.min_range = min_range
        self.max_levels = max_levels
        self.level_coverage = level_coverage
        self.min_pinned_fraction = min_pinned_fraction
        self.channel_names = channel_names

    def fit(self, X, y=None):
        """Screen the training trajectories ``X`` (labels ``y``) and fit the scaler."""
        if self.scaling not in ("minmax", "standard", "none"):
            raise ValueError(
                f"scaling must be 'minmax', 'standard' or 'none'; got {self.scaling!r}."
            )
        unknown = sorted(set(self.flags) - set(FLAGS) - {f"{self.max_levels}_level"})
        if unknown:
            raise ValueError(f"unknown screening flags {unknown}; expected some of {FLAGS}.")
        X = as_trajectory_array(X)
        self.report_ = screen_channels(
            X,
            self.channel_names,
            labels=None if y is None else np.asarray(y),
            tol=self.tol,
            min_range=self.min_range,
            max_levels=self.max_levels,
            level_coverage=self.level_coverage,
            min_pinned_fraction=self.min_pinned_fraction,
        )
        drop = self.report_["flag"].isin(list(self.flags)) if self.screen else False
        self.report_["kept"] = ~drop if self.screen else True
        self.kept_ = np.flatnonzero(self.report_["kept"].to_numpy())
        if len(self.kept_) == 0:
            raise ValueError(
                "channel screening flagged every channel: "
                + "; ".join(f"{r.channel}: {r.reason}" for r in self.report_.itertuples())
                + ". Relax the thresholds (screen.min_range, ...) or set screen=false."
            )
        self.n_features_in_ = X[0].shape[1]
        scalers = {"minmax": MinMaxScaler, "standard": StandardScaler}
        frames = np.concatenate([t[:, self.kept_] for t in X])
        self.scaler_ = scalers[self.scaling]().fit(frames) if self.scaling in scalers else None
        return self

    def transform(self, X):
        """Kept channels of every trajectory, scaled: object array of (n_i, len(kept_))."""
        check_is_fitted(self)
        X = as_trajectory_array(X)
        if X[0].shape[1] != self.n_features_in_:
            raise ValueError(
                f"ChannelScreen was fitted on {self.n_features_in_} channels; got {X[0].shape[1]}."
            )
        kept = [t[:, self.kept_] for t in X]
        if self.scaler_ is not None:
            kept = [self.scaler_.transform(t) for t in kept]
        return as_trajectory_array(kept)

    def dropped(self) -> pd.DataFrame:
        """The dropped channels and why (``channel``, ``reason``)."""
        check_is_fitted(self)
        rows = self.report_.loc[~self.report_["kept"].astype(bool), ["channel", "flag", "reason"]]
        out = rows.assign(reason=rows["flag"] + ": " + rows["reason"])
        return out[["channel", "reason"]].reset_index(drop=True)
