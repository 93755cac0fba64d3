"""Figures and summary tables of data-glove trajectory tables (schema GLOVE_TRAJECTORIES).

Figures are built with :class:`matplotlib.figure.Figure` directly (no pyplot state, no GUI
backend); save them with ``fig.savefig(path)``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import pyarrow as pa
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from taskgrasp.data.schemas import GLOVE_N_SENSORS, GLOVE_SENSORS, GRASP_TYPES

__all__ = ["DEFAULT_PLOT_SENSORS", "plot_trajectories_by_grasp_type", "summarise_glove_table"]

#: Sensors that separate the grasp types well: thumb flexion and thumb abduction (thumb
#: placement and timing), index flexion (wrap vs precision) and finger spread (sphere types).
DEFAULT_PLOT_SENSORS: tuple[str, ...] = (
    "thumb_mp",
    "thumb_index_abd",
    "index_pip",
    "middle_ring_abd",
)

_REQUIRED_COLUMNS = (
    "trajectory_id",
    "subject",
    "object",
    "grasp_type",
    "frame",
    "time_s",
    "sensors",
)


def _check_table(table: pa.Table, caller: str) -> None:
    if not isinstance(table, pa.Table):
        raise TypeError(f"{caller} expects a pyarrow.Table; got {type(table).__name__}.")
    missing = [c for c in _REQUIRED_COLUMNS if c not in table.column_names]
    if missing:
        raise ValueError(
            f"{caller} needs a GLOVE_TRAJECTORIES table; the table lacks columns {missing} "
            f"(it has {table.column_names}). Load it from a glove_trajectories dataset."
        )


def _sensor_matrix(table: pa.Table) -> np.ndarray:
    """The ``sensors`` column as a float array, shape (n_rows, 14)."""
    values = table.column("sensors").combine_chunks().flatten().to_numpy(zero_copy_only=False)
    return values.reshape(-1, GLOVE_N_SENSORS)


def _trajectory_bounds(table: pa.Table) -> tuple[pa.Table, np.ndarray, np.ndarray]:
    """Table sorted by (trajectory_id, frame), and the start/stop row of each trajectory."""
    ordered = table.sort_by([("trajectory_id", "ascending"), ("frame", "ascending")])
    ids = ordered.column("trajectory_id").to_numpy(zero_copy_only=False)
    if len(ids) == 0:
        return ordered, np.zeros(0, int), np.zeros(0, int)
    starts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]])
    stops = np.r_[starts[1:], len(ids)]
    return ordered, starts, stops


def _ordered_types(present: Sequence[str]) -> list[str]:
    """GRASP_TYPES first (all of them), then any other type present, alphabetically."""
    extra = sorted(set(present) - set(GRASP_TYPES))
    return list(GRASP_TYPES) + extra


def _evenly_spaced(n: int, k: int) -> np.ndarray:
    """``min(n, k)`` indices spread evenly over range(n) (deterministic, no RNG)."""
    if n <= k:
        return np.arange(n)
    return np.unique(np.round(np.linspace(0, n - 1, k)).astype(int))


def plot_trajectories_by_grasp_type(
    table: pa.Table,
    sensors: Sequence[str] = DEFAULT_PLOT_SENSORS,
    max_per_type: int = 5,
    source_label: str = "",
    ncols: int = 4,
) -> Figure:
    """Grid of small panels, one per grasp type: sensor value against time.

    Each panel draws up to ``max_per_type`` trajectories of its grasp type (spread evenly over
    the type's trajectories in id order), one colour per sensor. Panels of grasp types without
    data say so.

    Parameters
    ----------
    table : pyarrow.Table
        GLOVE_TRAJECTORIES rows (any order).
    sensors : sequence of str
        Sensor names from GLOVE_SENSORS to draw.
    max_per_type : int
        Trajectories per panel (>= 1).
    source_label : str
        Provenance shown in the suptitle, e.g. "synthetic" or "recorded".
    ncols : int
        Panels per row.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per grasp type (the 12 GRASP_TYPES, then any others in the table); x: time
        (s), y: sensor value (0 open .. 1 closed).
    """
    _check_table(table, "plot_trajectories_by_grasp_type")
    sensors = list(sensors)
    unknown = [s for s in sensors if s not in GLOVE_SENSORS]
    if not sensors or unknown:
        raise ValueError(
            f"sensors must be a non-empty list of GLOVE_SENSORS names; unknown {unknown} in "
            f"{sensors}. Choose from {', '.join(GLOVE_SENSORS)}."
        )
    if not isinstance(max_per_type, int) or max_per_type < 1 or ncols < 1:
        raise ValueError(
            f"max_per_type and ncols must be integers >= 1; got max_per_type={max_per_type!r}, "
            f"ncols={ncols!r}."
        )
    ordered, starts, stops = _trajectory_bounds(table)
    values = _sensor_matrix(ordered)
    times = ordered.column("time_s").to_numpy()
    types_per_traj = ordered.column("grasp_type").to_numpy(zero_copy_only=False)[starts]
    columns = [GLOVE_SENSORS.index(s) for s in sensors]
    colours = [f"C{i}" for i in range(len(sensors))]

    grasp_types = _ordered_types(list(types_per_traj))
    nrows = -(-len(grasp_types) // ncols)
    fig = Figure(figsize=(3.0 * ncols, 2.3 * nrows), layout="constrained")
    axes = fig.subplots(nrows, ncols, sharex=True, sharey=True, squeeze=False).ravel()
    for ax, grasp_type in zip(axes, grasp_types, strict=False):
        of_type = np.flatnonzero(types_per_traj == grasp_type)
        chosen = of_type[_evenly_spaced(len(of_type), max_per_type)]
        for k in chosen:
            rows = slice(starts[k], stops[k])
            for column, colour in zip(columns, colours, strict=True):
                ax.plot(times[rows], values[rows, column], color=colour, lw=0.8, alpha=0.8)
        if len(chosen) == 0:
            ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
        ax.set_title(f"{grasp_type} ({len(chosen)} of {len(of_type)})", fontsize=9)
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel("time (s)", fontsize=8)
        ax.set_ylabel("sensor value (0..1)", fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in axes[len(grasp_types) :]:
        fig.delaxes(ax)
    handles = [
        Line2D([], [], color=colour, label=name)
        for name, colour in zip(sensors, colours, strict=True)
    ]
    fig.legend(handles=handles, loc="outside lower center", ncols=len(sensors), fontsize=8)
    label = f" ({source_label})" if source_label else ""
    fig.suptitle(f"Glove trajectories by grasp type{label}: up to {max_per_type} per type")
    return fig


def summarise_glove_table(table: pa.Table) -> pd.DataFrame:
    """Per-grasp-type counts and mean durations of a glove trajectory table.

    Parameters
    ----------
    table : pyarrow.Table
        GLOVE_TRAJECTORIES rows (any order).

    Returns
    -------
    pandas.DataFrame
        Indexed by ``grasp_type`` (all 12 GRASP_TYPES in order, then any other type present),
        with columns ``n_trajectories``, ``n_subjects``, ``n_objects`` (int), ``mean_duration_s``
        (mean of last minus first ``time_s`` per trajectory, s) and ``mean_frames``; the means
        are NaN for a type without trajectories.
    """
    _check_table(table, "summarise_glove_table")
    ordered, starts, stops = _trajectory_bounds(table)
    times = ordered.column("time_s").to_numpy()

    def first(name: str) -> np.ndarray:
        return ordered.column(name).to_numpy(zero_copy_only=False)[starts]

    per_trajectory = pd.DataFrame(
        {
            "grasp_type": first("grasp_type"),
            "subject": first("subject"),
            "object": first("object"),
            "duration_s": times[stops - 1] - times[starts] if len(starts) else [],
            "frames": stops - starts,
        }
    )
    grouped = per_trajectory.groupby("grasp_type")
    summary = pd.DataFrame(
        {
            "n_trajectories": grouped.size(),
            "n_subjects": grouped["subject"].nunique(),
            "n_objects": grouped["object"].nunique(),
            "mean_duration_s": grouped["duration_s"].mean(),
            "mean_frames": grouped["frames"].mean(),
        }
    )
    summary = summary.reindex(_ordered_types(list(per_trajectory["grasp_type"])))
    counts = ["n_trajectories", "n_subjects", "n_objects"]
    summary[counts] = summary[counts].fillna(0).astype(int)
    summary.index.name = "grasp_type"
    return summary
