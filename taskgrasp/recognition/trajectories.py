"""Glove tables as trajectory sets: a list of ``(n_i, d)`` arrays with labels and groups.

The recognition estimators (:mod:`taskgrasp.recognition.classifiers`) take a trajectory set's
``X`` (a 1-D object array whose items are ``(n_i, d)`` float arrays, one per recording) and
``y`` (grasp types). The groups (trajectory, object, subject, session) drive the
cross-validation protocols (:mod:`taskgrasp.recognition.protocols`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pyarrow as pa

from taskgrasp.data.glove_layout import GloveLayout

__all__ = [
    "TrajectorySet",
    "as_trajectory_array",
    "final_poses",
    "stack_frames",
    "trajectories_from_table",
]

_GROUP_FIELDS = ("trajectory", "object", "subject", "session")


def as_trajectory_array(trajectories: Sequence[np.ndarray]) -> np.ndarray:
    """Pack trajectories into a 1-D object array (what the estimators take as ``X``).

    Parameters
    ----------
    trajectories : sequence of array_like, each shape (n_i, d)
        Recordings with the same number of channels ``d`` (any lengths ``n_i >= 1``).

    Returns
    -------
    numpy.ndarray, shape (N,), dtype object
        Item ``i`` is a float64 array of shape (n_i, d).
    """
    if isinstance(trajectories, np.ndarray) and trajectories.dtype != object:
        if trajectories.ndim == 3:  # (N, n, d): equal-length trajectories
            trajectories = list(trajectories)
        else:
            raise ValueError(
                f"trajectories must be a sequence of (n_i, d) arrays or an (N, n, d) array; got "
                f"an array of shape {trajectories.shape}. Wrap single trajectories in a list."
            )
    out = np.empty(len(trajectories), dtype=object)
    dims = set()
    for i, traj in enumerate(trajectories):
        arr = np.asarray(traj, dtype=np.float64)
        if arr.ndim != 2 or arr.shape[0] < 1:
            raise ValueError(
                f"trajectory {i} must have shape (n_frames, n_channels) with n_frames >= 1; got "
                f"shape {arr.shape}."
            )
        dims.add(arr.shape[1])
        out[i] = arr
    if len(dims) > 1:
        raise ValueError(
            f"all trajectories must have the same number of channels; found {sorted(dims)}. "
            "Select the same sensors for every recording."
        )
    return out


def stack_frames(trajectories: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """All frames of all trajectories, and the index of the trajectory each frame belongs to.

    Returns
    -------
    frames : numpy.ndarray, shape (sum n_i, d)
    owner : numpy.ndarray of int, shape (sum n_i,)
    """
    trajs = as_trajectory_array(trajectories)
    if len(trajs) == 0:
        raise ValueError("stack_frames needs at least one trajectory; got none.")
    lengths = np.array([len(t) for t in trajs])
    return np.concatenate(list(trajs)), np.repeat(np.arange(len(trajs)), lengths)


def final_poses(trajectories: Sequence[np.ndarray]) -> np.ndarray:
    """The final grasp pose (last frame) of each trajectory, shape (N, d)."""
    trajs = as_trajectory_array(trajectories)
    return np.stack([t[-1] for t in trajs]) if len(trajs) else np.zeros((0, 0))


@dataclass(frozen=True, eq=False)
class TrajectorySet:
    """Trajectories with their labels and groups (one entry per recording).

    Parameters
    ----------
    X : numpy.ndarray, shape (N,), dtype object
        Item ``i``: sensor readings of recording ``i``, shape (n_i, d), in ``channels`` order.
    y : numpy.ndarray of str, shape (N,)
        Class labels (grasp types, or objects when the labels are objects).
    trajectory_ids, subjects, objects : numpy.ndarray of str, shape (N,)
        Identity and groups of each recording.
    sessions : numpy.ndarray of str, shape (N,), or None
        Recording session of each trajectory, where the data carry one.
    times : numpy.ndarray, shape (N,), dtype object, or None
        Item ``i``: time stamps of recording ``i`` in s, shape (n_i,).
    channels : tuple of str
        Channel names, length d.
    label_kind : {"grasp_type", "object"}
        What ``y`` names.
    """

    X: np.ndarray
    y: np.ndarray
    trajectory_ids: np.ndarray
    subjects: np.ndarray
    objects: np.ndarray
    sessions: np.ndarray | None = None
    times: np.ndarray | None = None
    channels: tuple[str, ...] = ()
    label_kind: str = "grasp_type"

    def __post_init__(self) -> None:
        n = len(self.X)
        for name in ("y", "trajectory_ids", "subjects", "objects", "sessions", "times"):
            value = getattr(self, name)
            if value is not None and len(value) != n:
                raise ValueError(
                    f"TrajectorySet.{name} has {len(value)} entries for {n} trajectories; give "
                    "one entry per trajectory."
                )

    def __len__(self) -> int:
        return len(self.X)

    @property
    def n_frames(self) -> int:
        """Total number of frames."""
        return int(sum(len(t) for t in self.X))

    def groups(self, by: str) -> np.ndarray:
        """Group label of each trajectory, ``by`` in {"trajectory", "object", "subject", "session"}.

        Raises
        ------
        ValueError
            For an unknown ``by``, or ``by="session"`` when the recordings carry no session.
        """
        if by not in _GROUP_FIELDS:
            raise ValueError(f"groups(by={by!r}): expected one of {_GROUP_FIELDS}.")
        if by == "session" and self.sessions is None:
            raise ValueError(
                "these recordings carry no session, so leave-one-session-out is undefined; use "
                "a dataset with a 'session' column or another protocol."
            )
        return {
            "trajectory": self.trajectory_ids,
            "object": self.objects,
            "subject": self.subjects,
            "session": self.sessions,
        }[by]

    def without_channels(self, names) -> TrajectorySet:
        """The same recordings without the channels ``names`` (each one of :attr:`channels`).

        Raises
        ------
        ValueError
            If a name is not a channel of the set, or every channel would go.
        """
        unknown = [n for n in names if n not in self.channels]
        if unknown:
            raise ValueError(
                f"no channel {unknown} in these recordings; channels: {', '.join(self.channels)}"
            )
        keep = [i for i, c in enumerate(self.channels) if c not in set(names)]
        if not keep:
            raise ValueError("excluding every channel leaves nothing to recognise from")
        return dataclasses.replace(
            self,
            X=as_trajectory_array([x[:, keep] for x in self.X]),
            channels=tuple(self.channels[i] for i in keep),
        )

    def subset(self, index: np.ndarray) -> TrajectorySet:
        """The trajectories at ``index`` (int indices or a boolean mask)."""
        idx = np.asarray(index)

        def pick(a):
            return None if a is None else a[idx]

        return TrajectorySet(
            X=self.X[idx],
            y=self.y[idx],
            trajectory_ids=self.trajectory_ids[idx],
            subjects=self.subjects[idx],
            objects=self.objects[idx],
            sessions=pick(self.sessions),
            times=pick(self.times),
            channels=self.channels,
            label_kind=self.label_kind,
        )


def trajectories_from_table(
    table: pa.Table,
    label_column: str | None = None,
    session_column: str = "session",
    channels: Sequence[str] | None = None,
) -> TrajectorySet:
    """Split a glove table (any glove dataset's schema) into trajectories.

    Rows are grouped by ``trajectory_id`` (sorted) and ordered by ``frame``. The channel
    names and the label column come from the table's layout
    (:meth:`~taskgrasp.data.glove_layout.GloveLayout.from_schema`): a dataset labelled by
    object has its class in ``object``, one labelled by grasp type in ``grasp_type``.

    Parameters
    ----------
    table : pyarrow.Table
        Columns ``trajectory_id``, ``subject``, ``object``, ``frame``, ``time_s``, ``sensors``
        (fixed-size list of any length d) and the label column; optionally ``session_column``.
    label_column : str, optional
        Column holding the class label; default: the layout's label kind (``grasp_type`` or
        ``object``).
    session_column : str
        Column of recording sessions, used when present.
    channels : sequence of str, optional
        Names of the d sensor channels; default: the layout's sensor names.

    Returns
    -------
    TrajectorySet
    """
    layout = GloveLayout.from_schema(table.schema)
    if label_column is None:
        label_column = layout.label_kind
    required = ("trajectory_id", "subject", "object", "frame", "time_s", "sensors", label_column)
    missing = [c for c in required if c not in table.column_names]
    if missing:
        raise ValueError(
            f"trajectories_from_table needs columns {list(required)}; the table lacks {missing} "
            f"(it has {table.column_names}). Load a glove_trajectories or glove_recordings "
            "dataset."
        )
    ordered = table.sort_by([("trajectory_id", "ascending"), ("frame", "ascending")])
    sensor_type = ordered.schema.field("sensors").type
    width = getattr(sensor_type, "list_size", None)
    values = ordered.column("sensors").combine_chunks().flatten().to_numpy(zero_copy_only=False)
    if width is None:  # variable-size list: infer from the first row
        width = len(ordered.column("sensors")[0]) if ordered.num_rows else 0
    values = np.asarray(values, dtype=np.float64).reshape(-1, width)
    ids = ordered.column("trajectory_id").to_numpy(zero_copy_only=False)
    times = ordered.column("time_s").to_numpy()
    if len(ids) == 0:
        raise ValueError("trajectories_from_table: the table has no rows.")
    starts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]])
    stops = np.r_[starts[1:], len(ids)]

    def per_traj(column: str) -> np.ndarray:
        col = ordered.column(column).to_numpy(zero_copy_only=False)[starts]
        return np.asarray([str(v) for v in col])

    X = as_trajectory_array([values[a:b] for a, b in zip(starts, stops, strict=True)])
    T = np.empty(len(starts), dtype=object)
    for i, (a, b) in enumerate(zip(starts, stops, strict=True)):
        T[i] = times[a:b].astype(np.float64)
    if channels is None:
        channels = layout.sensors if layout.n_sensors == width else [f"ch{i}" for i in range(width)]
    if len(channels) != width:
        raise ValueError(f"channels names {len(channels)} channels; the table has {width}.")
    return TrajectorySet(
        X=X,
        y=per_traj(label_column),
        trajectory_ids=per_traj("trajectory_id"),
        subjects=per_traj("subject"),
        objects=per_traj("object"),
        sessions=per_traj(session_column) if session_column in table.column_names else None,
        times=T,
        channels=tuple(channels),
        label_kind="object" if label_column == "object" else "grasp_type",
    )
