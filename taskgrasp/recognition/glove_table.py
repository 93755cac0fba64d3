"""Glove trajectories and their Arrow table.

Shared by the synthetic generator (:mod:`.glove_synth`) and the importer
(:mod:`.glove_import`): both produce :class:`GloveTrajectory` objects and stack them with
:func:`trajectories_to_table`, which builds either the legacy 14-sensor ``glove_trajectories``
table (schema :data:`~taskgrasp.data.schemas.GLOVE_TRAJECTORIES`, no layout given) or a
``glove_recordings`` table of any :class:`~taskgrasp.data.glove_layout.GloveLayout` (with
``session`` and, when the layout has IMUs, ``imu``).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import pyarrow as pa

from taskgrasp.data.glove_layout import GloveLayout, glove_recordings_schema
from taskgrasp.data.schemas import GLOVE_N_SENSORS, GLOVE_TRAJECTORIES

__all__ = ["GloveTrajectory", "trajectories_to_table"]


@dataclass(frozen=True, eq=False)
class GloveTrajectory:
    """One glove recording: the rows of a glove table sharing a ``trajectory_id``.

    Parameters
    ----------
    trajectory_id, subject, object, grasp_type : str
        Identity and labels (``grasp_type`` is ``""`` for object-labelled recordings that name
        no grasp type).
    trial : int
        Trial number.
    time_s : numpy.ndarray, shape (n,)
        Seconds since the first frame, increasing.
    sensors : numpy.ndarray, shape (n, d)
        Readings in the layout's sensor order, 0..1 (``d = 14``, GLOVE_SENSORS order, for the
        legacy table).
    session : str or None
        Recording session (``glove_recordings`` only; None for the legacy table).
    imu : numpy.ndarray, shape (n, 4 n_imu), or None
        IMU orientation quaternions (w, x, y, z per IMU), as recorded; None without IMUs.
    """

    trajectory_id: str
    subject: str
    object: str
    grasp_type: str
    trial: int
    time_s: np.ndarray
    sensors: np.ndarray
    session: str | None = None
    imu: np.ndarray | None = None


def _stack(arrays: list[np.ndarray], width: int, dtype: type, what: str, n_rows: int) -> np.ndarray:
    """Concatenate per-trajectory (n_i, width) arrays; shape (n_rows, width)."""
    out = np.concatenate(arrays) if arrays else np.zeros((0, width), dtype)
    out = np.asarray(out, dtype)
    if out.shape != (n_rows, width):
        raise ValueError(
            f"{what} arrays must have shape (n_frames, {width}); stacked shape {out.shape} for "
            f"{n_rows} frames."
        )
    return out


def _fixed_list(values: np.ndarray, width: int) -> pa.FixedSizeListArray:
    return pa.FixedSizeListArray.from_arrays(pa.array(values.reshape(-1), pa.float32()), width)


def trajectories_to_table(
    trajectories: Iterable[GloveTrajectory], layout: GloveLayout | None = None
) -> pa.Table:
    """Stack trajectories into one glove table.

    Rows are sorted by ``trajectory_id``, then ``frame`` (0, 1, ... within a trajectory).

    Parameters
    ----------
    trajectories : iterable of GloveTrajectory
        Trajectories with unique ids.
    layout : GloveLayout or None
        None: the legacy table, schema exactly GLOVE_TRAJECTORIES (14 sensors; sessions and
        IMUs must be None). A layout: schema ``glove_recordings_schema(layout)``; every
        trajectory has a session, ``layout.n_sensors`` sensors and, if the layout has IMUs,
        ``imu`` of shape (n, 4 n_imu).

    Returns
    -------
    pyarrow.Table
        One row per frame.
    """
    trajs = sorted(trajectories, key=lambda tr: tr.trajectory_id)
    ids = [tr.trajectory_id for tr in trajs]
    if len(set(ids)) != len(ids):
        dup = sorted({i for i in ids if ids.count(i) > 1})
        raise ValueError(f"trajectory ids must be unique; {dup} occur more than once.")
    counts = np.array([len(tr.time_s) for tr in trajs], dtype=np.int64)
    n_rows = int(counts.sum())

    def repeat(values: list) -> pa.Array:
        return pa.array(np.repeat(np.array(values, dtype=object), counts), pa.string())

    width = GLOVE_N_SENSORS if layout is None else layout.n_sensors
    sensors = _stack([tr.sensors for tr in trajs], width, np.float32, "sensor", n_rows)
    columns = {
        "trajectory_id": repeat(ids),
        "subject": repeat([tr.subject for tr in trajs]),
        "object": repeat([tr.object for tr in trajs]),
        "grasp_type": repeat([tr.grasp_type for tr in trajs]),
        "trial": pa.array(np.repeat(np.array([tr.trial for tr in trajs], np.int16), counts)),
        "frame": pa.array(
            np.concatenate([np.arange(c, dtype=np.int32) for c in counts])
            if trajs
            else np.zeros(0, np.int32)
        ),
        "time_s": pa.array(
            np.concatenate([np.asarray(tr.time_s, np.float64) for tr in trajs])
            if trajs
            else np.zeros(0)
        ),
        "sensors": _fixed_list(sensors, width),
    }
    if layout is None:
        extra = [tr.trajectory_id for tr in trajs if tr.session is not None or tr.imu is not None]
        if extra:
            raise ValueError(
                f"trajectories {extra[:3]} carry a session or IMU data, which the legacy "
                "glove_trajectories table cannot hold; pass their GloveLayout."
            )
        return pa.Table.from_arrays(list(columns.values()), schema=GLOVE_TRAJECTORIES)
    no_session = [tr.trajectory_id for tr in trajs if not tr.session]
    if no_session:
        raise ValueError(
            f"trajectories {no_session[:3]} have no session; a glove_recordings "
            "table needs one for every trajectory (e.g. 'unknown')."
        )
    columns["session"] = repeat([tr.session for tr in trajs])
    schema = glove_recordings_schema(layout)
    if layout.imu:
        n_imu = 4 * len(layout.imu)
        imu = _stack(
            [np.zeros((0, n_imu)) if tr.imu is None else tr.imu for tr in trajs],
            n_imu,
            np.float32,
            "IMU",
            n_rows,
        )
        columns["imu"] = _fixed_list(imu, n_imu)
    return pa.Table.from_arrays([columns[name] for name in schema.names], schema=schema)
