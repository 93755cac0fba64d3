"""Glove trajectories and their Arrow table (the ``glove_trajectories`` schema).

Shared by the synthetic generator (:mod:`.glove_synth`) and the CSV importer
(:mod:`.glove_import`): both produce :class:`GloveTrajectory` objects and stack them with
:func:`trajectories_to_table`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import pyarrow as pa

from taskgrasp.data.schemas import GLOVE_N_SENSORS, GLOVE_TRAJECTORIES

__all__ = ["GloveTrajectory", "trajectories_to_table"]


@dataclass(frozen=True, eq=False)
class GloveTrajectory:
    """One glove recording: the rows of GLOVE_TRAJECTORIES sharing a ``trajectory_id``.

    Parameters
    ----------
    trajectory_id, subject, object, grasp_type : str
        Identity and labels.
    trial : int
        Trial number.
    time_s : numpy.ndarray, shape (n,)
        Seconds since the first frame, increasing.
    sensors : numpy.ndarray, shape (n, 14)
        Readings in GLOVE_SENSORS order, 0..1.
    """

    trajectory_id: str
    subject: str
    object: str
    grasp_type: str
    trial: int
    time_s: np.ndarray
    sensors: np.ndarray


def trajectories_to_table(trajectories: Iterable[GloveTrajectory]) -> pa.Table:
    """Stack trajectories into a table with exactly the GLOVE_TRAJECTORIES schema.

    Rows are sorted by ``trajectory_id``, then ``frame`` (0, 1, ... within a trajectory).

    Parameters
    ----------
    trajectories : iterable of GloveTrajectory
        Trajectories with unique ids.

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

    def repeat(values: list) -> np.ndarray:
        return np.repeat(np.array(values, dtype=object), counts)

    n_rows = int(counts.sum())
    frames = (
        np.concatenate([np.arange(c, dtype=np.int32) for c in counts])
        if trajs
        else np.zeros(0, np.int32)
    )
    time_s = (
        np.concatenate([np.asarray(tr.time_s, np.float64) for tr in trajs])
        if trajs
        else np.zeros(0)
    )
    sensors = (
        np.concatenate([np.asarray(tr.sensors, np.float32) for tr in trajs])
        if trajs
        else np.zeros((0, GLOVE_N_SENSORS), np.float32)
    )
    if sensors.shape != (n_rows, GLOVE_N_SENSORS):
        raise ValueError(
            f"sensor arrays must have shape (n_frames, {GLOVE_N_SENSORS}); stacked shape "
            f"{sensors.shape} for {n_rows} frames."
        )
    arrays = [
        pa.array(repeat(ids), pa.string()),
        pa.array(repeat([tr.subject for tr in trajs]), pa.string()),
        pa.array(repeat([tr.object for tr in trajs]), pa.string()),
        pa.array(repeat([tr.grasp_type for tr in trajs]), pa.string()),
        pa.array(np.repeat(np.array([tr.trial for tr in trajs], np.int16), counts), pa.int16()),
        pa.array(frames, pa.int32()),
        pa.array(time_s, pa.float64()),
        pa.FixedSizeListArray.from_arrays(
            pa.array(sensors.reshape(-1), pa.float32()), GLOVE_N_SENSORS
        ),
    ]
    return pa.Table.from_arrays(arrays, schema=GLOVE_TRAJECTORIES)
