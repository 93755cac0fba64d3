"""Task wrench clusters (TWC, eq. 3.5) as Arrow tables and arrays.

Convention (the ``twc`` dataset): wrenches ``[fx, fy, fz, tx, ty, tz]`` in N and N m, in the
tool (object) frame, torque about the tool's centre of mass, applied **to the tool** by
everything but the hand (contacts + gravity + d'Alembert inertial terms). The grasp has to
supply the opposite wrench. See :mod:`taskgrasp.sim.demonstration`.
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa

from taskgrasp.data.schemas import TWC

__all__ = ["twc_arrays", "twc_table"]


def _vec(a: np.ndarray, width: int) -> pa.FixedSizeListArray:
    flat = np.ascontiguousarray(a, dtype=np.float64).reshape(-1)
    return pa.FixedSizeListArray.from_arrays(pa.array(flat, pa.float64()), width)


def twc_table(records, tools: dict[str, str]) -> pa.Table:
    """Rows of the ``twc`` dataset from :class:`~taskgrasp.tasks.demos.DemoRecord` s.

    ``tools``: task name -> tool name.
    """
    cols: dict[str, list] = {k: [] for k in ("task", "tool", "demonstrator", "trial", "step")}
    time, w, wc, wn, nc = [], [], [], [], []
    for r in records:
        d = r.demo
        n = len(d.times)
        cols["task"] += [r.task] * n
        cols["tool"] += [tools[r.task]] * n
        cols["demonstrator"] += [r.demonstrator] * n
        cols["trial"] += [r.trial] * n
        cols["step"] += list(range(n))
        time.append(d.times)
        w.append(d.wrench)
        wc.append(d.contact_wrench)
        wn.append(d.noncontact_wrench)
        nc.append(d.n_contacts)
    cat = np.concatenate
    return pa.Table.from_arrays(
        [
            pa.array(cols["task"], pa.string()),
            pa.array(cols["tool"], pa.string()),
            pa.array(cols["demonstrator"], pa.string()),
            pa.array(cols["trial"], pa.int16()),
            pa.array(cols["step"], pa.int32()),
            pa.array(cat(time), pa.float64()),
            _vec(cat(w), 6),
            _vec(cat(wc), 6),
            _vec(cat(wn), 6),
            pa.array(cat(nc).astype(np.int16), pa.int16()),
        ],
        schema=TWC,
    )


def twc_arrays(table: pa.Table, task: str | None = None, column: str = "wrench") -> np.ndarray:
    """The ``(n, 6)`` wrenches of ``table`` (optionally one ``task``'s rows)."""
    if task is not None:
        import pyarrow.compute as pc

        table = table.filter(pc.equal(table["task"], task))
        if table.num_rows == 0:
            raise KeyError(f"task {task!r} has no rows in this TWC table")
    flat = table[column].combine_chunks().flatten().to_numpy(zero_copy_only=False)
    return flat.reshape(-1, 6)
