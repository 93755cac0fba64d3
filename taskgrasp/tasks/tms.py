"""Task motion sequences (TMS, eq. 3.6) as Arrow tables.

The tool's pose (position + scalar-last quaternion of ``R_task_tool``), COM velocity and
acceleration and angular velocity and acceleration, task-frame components (the task frame is
the simulation's world: z up, origin at the task's reference point).
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa
from scipy.spatial.transform import Rotation

from taskgrasp.data.schemas import TMS
from taskgrasp.kinematics.builtin_motions import TaskMotion
from taskgrasp.models.objects import get_object

from .twc import _vec, twc_arrays

__all__ = ["task_motion", "tms_poses", "tms_table", "trial_rows"]


def tms_table(records, tools: dict[str, str]) -> pa.Table:
    """Rows of the ``tms`` dataset from :class:`~taskgrasp.tasks.demos.DemoRecord` s."""
    meta: dict[str, list] = {k: [] for k in ("task", "tool", "demonstrator", "trial", "step")}
    parts: dict[str, list] = {k: [] for k in ("t", "p", "q", "v", "w", "a", "al")}
    for r in records:
        d = r.demo
        n = len(d.times)
        meta["task"] += [r.task] * n
        meta["tool"] += [tools[r.task]] * n
        meta["demonstrator"] += [r.demonstrator] * n
        meta["trial"] += [r.trial] * n
        meta["step"] += list(range(n))
        parts["t"].append(d.times)
        parts["p"].append(d.T_world_tool[:, :3, 3])
        parts["q"].append(Rotation.from_matrix(d.T_world_tool[:, :3, :3]).as_quat())
        parts["v"].append(d.velocity)
        parts["w"].append(d.omega)
        parts["a"].append(d.acceleration)
        parts["al"].append(d.alpha)
    c = {k: np.concatenate(v) for k, v in parts.items()}
    return pa.Table.from_arrays(
        [
            pa.array(meta["task"], pa.string()),
            pa.array(meta["tool"], pa.string()),
            pa.array(meta["demonstrator"], pa.string()),
            pa.array(meta["trial"], pa.int16()),
            pa.array(meta["step"], pa.int32()),
            pa.array(c["t"], pa.float64()),
            _vec(c["p"], 3),
            _vec(c["q"], 4),
            _vec(c["v"], 3),
            _vec(c["w"], 3),
            _vec(c["a"], 3),
            _vec(c["al"], 3),
        ],
        schema=TMS,
    )


def tms_poses(table: pa.Table) -> np.ndarray:
    """``(n, 4, 4)`` poses ``T_task_tool`` of the rows of a ``tms`` table."""
    p = table["position"].combine_chunks().flatten().to_numpy().reshape(-1, 3)
    q = table["quaternion"].combine_chunks().flatten().to_numpy().reshape(-1, 4)
    T = np.zeros((len(p), 4, 4))
    T[:, :3, :3] = Rotation.from_quat(q).as_matrix()
    T[:, :3, 3] = p
    T[:, 3, 3] = 1.0
    return T


def trial_rows(table: pa.Table, task: str, demonstrator: str, trial: int) -> pa.Table:
    """The rows of one trial of a twc or tms table, in step order (KeyError if none)."""
    import pyarrow.compute as pc

    m = pc.and_(
        pc.and_(pc.equal(table["task"], task), pc.equal(table["demonstrator"], demonstrator)),
        pc.equal(table["trial"], trial),
    )
    out = table.filter(m)
    if out.num_rows == 0:
        raise KeyError(
            f"no rows for task {task!r}, demonstrator {demonstrator!r}, trial {trial}; expected "
            "a trial of the twc/tms datasets (taskgrasp datasets build twc tms)."
        )
    return out.sort_by("step")


def task_motion(tms: pa.Table, twc: pa.Table, task: str, demonstrator: str, trial: int):
    """One trial as a :class:`taskgrasp.kinematics.builtin_motions.TaskMotion` (the input of
    the motion-effort experiment): poses from ``tms``, the contact wrench from ``twc`` (tool
    frame, about the COM, gravity excluded: the tool's weight enters the dynamics as payload),
    the tool's library mass. ``source = "simulated"``.
    """
    m_rows = trial_rows(tms, task, demonstrator, trial)
    w_rows = trial_rows(twc, task, demonstrator, trial)
    if m_rows.num_rows != w_rows.num_rows:
        raise ValueError(
            f"{task}/{demonstrator}/{trial}: tms has {m_rows.num_rows} rows, twc "
            f"{w_rows.num_rows}; expected the same trial (build both with the same seed)"
        )
    tool = m_rows["tool"][0].as_py()
    return TaskMotion(
        name=f"{task}/{demonstrator}/{trial}",
        times=m_rows["time_s"].to_numpy(),
        T_task_object=tms_poses(m_rows),
        wrench=twc_arrays(w_rows, column="contact_wrench"),
        tool_mass=float(get_object(tool).mass),
        source="simulated",
        description=f"simulated demonstration of {task} with {tool}",
    )
