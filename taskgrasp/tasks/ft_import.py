"""Import a recorded force/torque (F/T) sensor CSV into a task wrench cluster (``twc`` schema).

A recording is a CSV with a header row: a time column and six wrench columns
``[fx, fy, fz, tx, ty, tz]`` in the **sensor frame**, torque about the **sensor origin**, in
any units (declared by ``force_scale_n`` and ``torque_scale_nm``). Optional columns give the
task, demonstrator and trial (one file may hold several trials) and the tool's orientation per
sample (for gravity compensation).

Steps, per (task, demonstrator, trial) group, in file order:

1. scale to N and N m;
2. move the wrench to the tool's COM in the tool frame with the sensor-to-tool transform
   ``T_tool_sensor`` (the sensor frame's pose in the tool frame: ``x_tool = R x_sensor + p``):
   ``f_T = R f_S``, ``tau_T = R tau_S + p x f_T`` (the dual adjoint of ``T_tool_sensor``);
3. orient the wrench as the ``twc`` convention wants (applied **to the tool** by everything but
   the hand, :mod:`taskgrasp.tasks.twc`), depending on what the sensor measures
   (``measures``):

   - ``"hand"``: the sensor sits between the hand (or robot flange) and the tool and reads the
     wrench the hand applies to the tool. Then ``wrench = -f_T`` (the disturbance the grasp
     resists: contacts + the tool's weight + inertial terms). With gravity compensation the
     tool's weight ``[R^T m g, 0]`` (torque 0: it acts at the COM) is ``noncontact_wrench`` and
     ``contact_wrench = wrench - noncontact_wrench``; the inertial terms of the motion stay in
     ``contact_wrench`` (separating them needs the tool's accelerations, which a F/T recording
     does not have - negligible for slow motions). Without it, ``contact_wrench = wrench`` and
     ``noncontact_wrench = 0``: the weight is then *not* separated.
   - ``"contact"``: the sensor sits between the tool body and its working end and reads the
     wrench the environment applies to the tool. Then ``contact_wrench = f_T``; with gravity
     compensation the weight is added as ``noncontact_wrench``; ``wrench`` is their sum.

   Gravity compensation needs the tool mass ``mass_kg`` (the mass beyond the sensor whose weight
   it carries; for a handle sensor, the whole tool) and the orientation ``R_world_tool`` of the
   tool frame relative to gravity: per sample from quaternion columns (scalar-last
   ``x, y, z, w``, as in the ``tms`` dataset, e.g. from a motion tracker or IMU), or one
   constant orientation for a tool that does not turn. ``gravity`` is the world gravity vector.
4. optionally resample onto a uniform grid at ``rate_hz`` (linear interpolation of all three
   wrenches, so ``wrench = contact_wrench + noncontact_wrench`` still holds), or keep the
   recorded time stamps.

``time_s`` is seconds since the group's first sample; ``n_contacts`` is -1 (a F/T sensor does
not know how many contacts there are). The importer only returns a table; writing it as a
dataset version (provenance source ``recorded``) is :class:`~taskgrasp.data.store.DatasetStore`'s
job (``taskgrasp datasets import-ft``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
from scipy.spatial.transform import Rotation

from taskgrasp.data.manifest import Provenance
from taskgrasp.data.schemas import TWC

from .twc import _vec

__all__ = [
    "FtCsvOptions",
    "options_config",
    "FtImportError",
    "FtImportResult",
    "check_rigid_transform",
    "import_ft_csv",
    "sensor_to_tool",
    "write_ft_dataset",
]

_MEASURES = ("hand", "contact")
_INT16_MAX = 32767


class FtImportError(ValueError):
    """A F/T CSV could not be imported; the message names the file and the problem."""


def _fail(ok: bool, message: str) -> None:
    if not ok:
        raise FtImportError(message)


def check_rigid_transform(T, name: str = "T_tool_sensor", tol: float = 1e-6) -> np.ndarray:
    """``T`` as a (4, 4) float array, or :class:`FtImportError` if it is not a rigid transform.

    A rigid transform has a rotation block ``R`` with ``R^T R = I`` and ``det R = +1`` (to
    ``tol``), a finite translation (m) and a last row ``[0, 0, 0, 1]``.
    """
    try:
        A = np.asarray(T, dtype=float)
    except (TypeError, ValueError):
        raise FtImportError(f"{name} must be a 4x4 matrix of numbers; got {T!r}") from None
    _fail(A.shape == (4, 4), f"{name} must be a 4x4 homogeneous transform; got shape {A.shape}")
    _fail(bool(np.isfinite(A).all()), f"{name} has non-finite entries: {A.tolist()}")
    _fail(
        np.allclose(A[3], [0, 0, 0, 1], atol=tol),
        f"{name} is not a rigid transform: its last row is {A[3].tolist()}, expected [0, 0, 0, 1]",
    )
    R = A[:3, :3]
    err = float(np.abs(R.T @ R - np.eye(3)).max())
    _fail(
        err <= tol,
        f"{name} is not a rigid transform: its rotation block is not orthonormal "
        f"(max |R^T R - I| = {err:.3g} > {tol:g}); scale and shear are not allowed - give the "
        "sensor frame's pose in the tool frame, translation in metres",
    )
    det = float(np.linalg.det(R))
    _fail(
        det > 0,
        f"{name} is not a rigid transform: det R = {det:.3g} (a reflection); check the handedness "
        "of the sensor axes",
    )
    return A


def sensor_to_tool(w_sensor: np.ndarray, T_tool_sensor: np.ndarray) -> np.ndarray:
    """Wrenches in the sensor frame (torque about its origin) -> tool frame, torque about the
    tool-frame origin (the COM).

    Parameters
    ----------
    w_sensor : (n, 6) array
        ``[f, tau]`` in the sensor frame, N and N m.
    T_tool_sensor : (4, 4) array
        Pose of the sensor frame in the tool frame (``x_tool = R x_sensor + p``, p in m).

    Returns
    -------
    (n, 6) array
        ``[R f, R tau + p x (R f)]``.
    """
    R, p = T_tool_sensor[:3, :3], T_tool_sensor[:3, 3]
    f = w_sensor[:, :3] @ R.T
    tau = w_sensor[:, 3:] @ R.T + np.cross(p, f)
    return np.hstack([f, tau])


def _tuple(value: Any) -> Any:
    if isinstance(value, list):
        return tuple(_tuple(v) for v in value)
    return value


@dataclass(frozen=True)
class FtCsvOptions:
    """How to read a F/T sensor CSV (see the module docstring for the model).

    Parameters
    ----------
    time_column : str
        Column of time stamps (any strictly increasing clock, see ``time_scale_s``).
    wrench_columns : tuple of 6 str
        Columns of ``fx, fy, fz, tx, ty, tz`` in the sensor frame, in this order.
    time_scale_s : float
        Seconds per time unit (0.001 for ms).
    force_scale_n, torque_scale_nm : float
        N per force unit (0.001 for mN) and N m per torque unit (0.001 for N mm). A negative
        scale flips a sensor whose sign convention is the opposite.
    T_tool_sensor : 4x4 nested sequence
        Pose of the sensor frame in the tool frame (COM origin), translation in m.
    measures : {"hand", "contact"}
        What the sensor reads: the wrench the hand applies to the tool, or the wrench the
        environment applies to it.
    mass_kg : float or None
        Tool mass for gravity compensation; None: no compensation.
    orientation_columns : tuple of 4 str or None
        Quaternion columns (x, y, z, w) of ``R_world_tool`` per sample.
    orientation : 3x3 nested sequence, 4 floats (x, y, z, w) or None
        Constant ``R_world_tool`` when there are no orientation columns.
    gravity : 3 floats
        Gravity in the world frame, m/s^2.
    rate_hz : float or None
        Resample each trial onto ``t0 + k / rate_hz``; None keeps the recorded time stamps.
    drop_nan : bool
        Drop rows with a missing or non-numeric value (listed in the result) instead of failing.
    task, tool, demonstrator : str
        Labels of the rows (``task_column``/``demonstrator_column`` take precedence).
    trial : int
        Trial number (``trial_column`` takes precedence).
    task_column, demonstrator_column, trial_column : str or None
        Optional label columns; rows are grouped by them.
    delimiter : str
        CSV field separator.
    """

    time_column: str = "time"
    wrench_columns: tuple[str, ...] = ("fx", "fy", "fz", "tx", "ty", "tz")
    time_scale_s: float = 1.0
    force_scale_n: float = 1.0
    torque_scale_nm: float = 1.0
    T_tool_sensor: tuple = ((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1))
    measures: str = "hand"
    mass_kg: float | None = None
    orientation_columns: tuple[str, ...] | None = None
    orientation: tuple | None = None
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    rate_hz: float | None = 100.0
    drop_nan: bool = False
    task: str = "recorded_task"
    tool: str = "unknown"
    demonstrator: str = "d00"
    trial: int = 0
    task_column: str | None = None
    demonstrator_column: str | None = None
    trial_column: str | None = None
    delimiter: str = ","

    def __post_init__(self) -> None:
        for name in ("wrench_columns", "T_tool_sensor", "orientation_columns", "orientation",
                     "gravity"):  # fmt: skip
            object.__setattr__(self, name, _tuple(getattr(self, name)))
        _fail(
            isinstance(self.wrench_columns, tuple) and len(self.wrench_columns) == 6,
            f"wrench_columns must name 6 columns (fx, fy, fz, tx, ty, tz); got "
            f"{self.wrench_columns!r}",
        )
        _fail(
            self.orientation_columns is None or len(self.orientation_columns) == 4,
            f"orientation_columns must name 4 quaternion columns (x, y, z, w); got "
            f"{self.orientation_columns!r}",
        )
        _fail(self.measures in _MEASURES,
              f"measures must be 'hand' or 'contact'; got {self.measures!r}")  # fmt: skip
        for name in ("time_scale_s",):
            v = getattr(self, name)
            _fail(_finite(v) and v > 0, f"{name} must be a positive number; got {v!r}")
        for name in ("force_scale_n", "torque_scale_nm"):
            v = getattr(self, name)
            _fail(_finite(v) and v != 0, f"{name} must be a non-zero number; got {v!r}")
        _fail(
            self.rate_hz is None or (_finite(self.rate_hz) and self.rate_hz > 0),
            f"rate_hz must be a positive number or None; got {self.rate_hz!r}",
        )
        check_rigid_transform(self.T_tool_sensor)
        if self.mass_kg is not None:
            _fail(
                _finite(self.mass_kg) and self.mass_kg > 0,
                f"mass_kg must be a positive number (kg) or None; got {self.mass_kg!r}",
            )
            _fail(
                (self.orientation_columns is None) != (self.orientation is None),
                "gravity compensation (mass_kg) needs the tool orientation: give exactly one of "
                "orientation_columns (quaternion x, y, z, w of R_world_tool per sample) or "
                "orientation (a constant R_world_tool)",
            )
            self.constant_rotation()  # validates
        g = np.asarray(self.gravity, float)
        _fail(g.shape == (3,) and np.isfinite(g).all(),
              f"gravity must be 3 finite numbers (m/s^2); got {self.gravity!r}")  # fmt: skip
        _fail(isinstance(self.trial, int) and 0 <= self.trial <= _INT16_MAX,
              f"trial must be an integer 0..{_INT16_MAX}; got {self.trial!r}")  # fmt: skip

    def constant_rotation(self) -> np.ndarray | None:
        """The constant ``R_world_tool`` (3, 3), or None."""
        if self.orientation is None:
            return None
        o = np.asarray(self.orientation, float)
        if o.shape == (4,):
            n = np.linalg.norm(o)
            _fail(abs(n - 1) < 1e-3, f"orientation quaternion must have unit norm; got {n:.6g}")
            return Rotation.from_quat(o / n).as_matrix()
        _fail(
            o.shape == (3, 3),
            f"orientation must be a 3x3 rotation or a quaternion (x, y, z, w); got {o.shape}",
        )
        T = np.eye(4)
        T[:3, :3] = o
        return check_rigid_transform(T, "orientation")[:3, :3]

    def label_columns(self) -> list[str]:
        """The configured task/demonstrator/trial columns."""
        cols = (self.task_column, self.demonstrator_column, self.trial_column)
        return [c for c in cols if c is not None]

    def numeric_columns(self) -> list[str]:
        """Time, wrench and orientation columns (all must be numbers)."""
        return [self.time_column, *self.wrench_columns, *(self.orientation_columns or ())]


def _finite(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


@dataclass(frozen=True)
class FtImportResult:
    """Outcome of :func:`import_ft_csv`.

    Attributes
    ----------
    table : pyarrow.Table
        Rows with exactly the ``twc`` schema.
    dropped_lines : list of int
        File line numbers (first line = 1) dropped for missing values (``drop_nan``).
    trials : int
        Number of (task, demonstrator, trial) groups.
    gravity_compensated : bool
        Whether the weight was separated into ``noncontact_wrench``.
    """

    table: pa.Table
    dropped_lines: list[int] = field(default_factory=list)
    trials: int = 0
    gravity_compensated: bool = False


def _lines(mask: np.ndarray, first: int, limit: int = 10) -> str:
    lines = (np.flatnonzero(mask) + first).tolist()
    more = f" and {len(lines) - limit} more" if len(lines) > limit else ""
    return ", ".join(map(str, lines[:limit])) + more


def _leading_comments(path: Path) -> int:
    """Number of ``#`` comment lines before the header."""
    n = 0
    with open(path, encoding="utf-8", errors="replace") as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            n += 1
    return n


def _read(path: Path, options: FtCsvOptions) -> tuple[pd.DataFrame, int]:
    """The CSV's rows and the file line number of its first data row."""
    where = str(path)
    try:
        skip = _leading_comments(path)
        frame = pd.read_csv(
            path, sep=options.delimiter, skipinitialspace=True, skiprows=skip,
            skip_blank_lines=False,  # a blank line is reported as a missing-value row
        )  # fmt: skip
    except FileNotFoundError:
        raise FtImportError(f"F/T CSV {where!r} does not exist") from None
    except pd.errors.EmptyDataError:
        raise FtImportError(f"F/T CSV {where!r} is empty (no header and no rows)") from None
    except (pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise FtImportError(f"F/T CSV {where!r} is not a well-formed CSV: {exc}") from None
    frame.columns = [str(c).strip() for c in frame.columns]
    wanted = options.numeric_columns() + options.label_columns()
    missing = [c for c in wanted if c not in frame.columns]
    _fail(
        not missing,
        f"F/T CSV {where!r} has no column(s) {missing}; found columns {list(frame.columns)}. "
        "Name the columns with time_column / wrench_columns / orientation_columns / "
        "*_column options",
    )
    _fail(len(frame) >= 2, f"F/T CSV {where!r} has {len(frame)} data rows; need at least 2")
    return frame, skip + 2


def _numbers(frame: pd.DataFrame, first: int, options: FtCsvOptions, where: str):
    cols = options.numeric_columns()
    values = frame[cols].apply(pd.to_numeric, errors="coerce").to_numpy(float)
    bad = ~np.isfinite(values).all(axis=1) | frame[options.label_columns()].isna().any(axis=1)
    bad = np.asarray(bad)
    dropped: list[int] = []
    if bad.any():
        _fail(
            options.drop_nan,
            f"F/T CSV {where!r} has {int(bad.sum())} row(s) with missing or non-numeric values "
            f"at CSV line(s) {_lines(bad, first)}; fix them or import with "
            "drop_nan=True (--drop-nan) to drop those rows",
        )
        dropped = (np.flatnonzero(bad) + first).tolist()
        frame, values = frame[~bad], values[~bad]
    _fail(len(values) >= 2, f"F/T CSV {where!r}: fewer than 2 valid rows remain")
    return frame, values, dropped


def _gravity_wrench(R_wt: np.ndarray, options: FtCsvOptions) -> np.ndarray:
    """(n, 6) weight of the tool in the tool frame (torque 0 about the COM)."""
    g_tool = np.einsum("nji,j->ni", R_wt, np.asarray(options.gravity, float))  # R^T g
    return np.hstack([options.mass_kg * g_tool, np.zeros_like(g_tool)])


def _rotations(q: np.ndarray | None, n: int, options: FtCsvOptions, lines: np.ndarray, where):
    if q is None:
        return np.broadcast_to(options.constant_rotation(), (n, 3, 3))
    norm = np.linalg.norm(q, axis=1)
    bad = np.abs(norm - 1) > 1e-3
    _fail(
        not bad.any(),
        f"F/T CSV {where!r}: orientation quaternions are not unit length at CSV line(s) "
        f"{', '.join(map(str, lines[bad][:10]))} (norms {np.round(norm[bad][:3], 4).tolist()}); "
        "orientation_columns must be x, y, z, w of R_world_tool",
    )
    return Rotation.from_quat(q / norm[:, None]).as_matrix()


def _resample(t: np.ndarray, arrays: list[np.ndarray], rate_hz: float | None):
    if rate_hz is None:
        return t, arrays
    grid = t[0] + np.arange(int(np.floor((t[-1] - t[0]) * rate_hz + 1e-9)) + 1) / rate_hz
    out = [np.column_stack([np.interp(grid, t, a[:, j]) for j in range(a.shape[1])])
           for a in arrays]  # fmt: skip
    return grid, out


def import_ft_csv(path: str | Path, options: FtCsvOptions | None = None) -> FtImportResult:
    """Read one F/T CSV into ``twc`` rows.

    Parameters
    ----------
    path : str or pathlib.Path
        The CSV: optional ``#`` comment lines, a header row, data rows.
    options : FtCsvOptions, optional
        Layout, units, transform, gravity compensation, resampling (defaults: columns ``time,
        fx, fy, fz, tx, ty, tz`` in s, N, N m; sensor frame = tool frame; no compensation;
        100 Hz).

    Returns
    -------
    FtImportResult
        ``table`` with the ``twc`` schema, rows ordered by group (first appearance) then time.

    Raises
    ------
    FtImportError
        Missing columns (named, with the columns found), missing/non-numeric values (CSV lines
        named) without ``drop_nan``, non-increasing time within a trial (line named), bad
        transform or orientation.
    """
    options = options or FtCsvOptions()
    if not isinstance(options, FtCsvOptions):
        raise TypeError(f"import_ft_csv expects FtCsvOptions; got {type(options).__name__}")
    path = Path(path)
    where = str(path)
    frame, first = _read(path, options)
    frame, values, dropped = _numbers(frame, first, options, where)
    lines = frame.index.to_numpy() + first  # file line of each remaining row
    n_o = 4 if options.orientation_columns else 0
    t_all = values[:, 0] * options.time_scale_s
    scale = np.array([options.force_scale_n] * 3 + [options.torque_scale_nm] * 3)
    w_tool = sensor_to_tool(values[:, 1:7] * scale, check_rigid_transform(options.T_tool_sensor))
    compensate = options.mass_kg is not None
    gravity = (
        _gravity_wrench(
            _rotations(values[:, 7 : 7 + n_o] if n_o else None, len(values), options, lines, where),
            options,
        )  # fmt: skip
        if compensate
        else np.zeros_like(w_tool)
    )
    if options.measures == "hand":
        wrench = -w_tool
        contact = wrench - gravity
    else:
        contact = w_tool
        wrench = contact + gravity

    labels = pd.DataFrame(
        {
            "task": frame[options.task_column].astype(str).str.strip()
            if options.task_column else options.task,
            "demonstrator": frame[options.demonstrator_column].astype(str).str.strip()
            if options.demonstrator_column else options.demonstrator,
            "trial": frame[options.trial_column] if options.trial_column else options.trial,
        },
        index=frame.index,
    )  # fmt: skip
    if options.trial_column:
        tr = pd.to_numeric(labels["trial"], errors="coerce").to_numpy(float)
        bad = ~(np.isfinite(tr) & (tr == np.round(tr)) & (tr >= 0) & (tr <= _INT16_MAX))
        _fail(
            not bad.any(),
            f"F/T CSV {where!r}: trial column {options.trial_column!r} must hold integers "
            f"0..{_INT16_MAX}; bad at CSV line(s) {', '.join(map(str, lines[bad][:10]))}",
        )
        labels["trial"] = tr.astype(int)
    keys = list(zip(labels["task"], labels["demonstrator"], labels["trial"], strict=True))
    order = list(dict.fromkeys(keys))
    group_of = {k: i for i, k in enumerate(order)}
    key_index = np.array([group_of[k] for k in keys])

    cols: dict[str, list] = {k: [] for k in ("task", "demonstrator", "trial", "step")}
    parts: dict[str, list] = {k: [] for k in ("t", "w", "c", "n")}
    for gi, (task, dem, trial) in enumerate(order):
        sel = key_index == gi
        t = t_all[sel]
        dt = np.diff(t)
        if (dt <= 0).any():
            i = int(np.flatnonzero(dt <= 0)[0])
            raise FtImportError(
                f"F/T CSV {where!r}: time is not strictly increasing in trial ({task}, {dem}, "
                f"{trial}) at CSV line {lines[sel][i + 1]} ({options.time_column} "
                f"{values[sel][i + 1, 0]!r} after {values[sel][i, 0]!r}); sort the rows, remove "
                "duplicates, or give a trial_column to separate trials"
            )
        _fail(len(t) >= 2, f"F/T CSV {where!r}: trial ({task}, {dem}, {trial}) has 1 sample")
        grid, (w, c, g) = _resample(t, [wrench[sel], contact[sel], gravity[sel]],
                                    options.rate_hz)  # fmt: skip
        n = len(grid)
        cols["task"] += [task] * n
        cols["demonstrator"] += [dem] * n
        cols["trial"] += [int(trial)] * n
        cols["step"] += list(range(n))
        parts["t"].append(grid - grid[0])
        parts["w"].append(w)
        parts["c"].append(c)
        parts["n"].append(g)
    cat = {k: np.concatenate(v) for k, v in parts.items()}
    n = len(cat["t"])
    table = pa.Table.from_arrays(
        [
            pa.array(cols["task"], pa.string()),
            pa.array([options.tool] * n, pa.string()),
            pa.array(cols["demonstrator"], pa.string()),
            pa.array(cols["trial"], pa.int16()),
            pa.array(cols["step"], pa.int32()),
            pa.array(cat["t"], pa.float64()),
            _vec(cat["w"], 6),
            _vec(cat["c"], 6),
            _vec(cat["n"], 6),
            pa.array(np.full(n, -1, np.int16), pa.int16()),
        ],
        schema=TWC,
    )
    return FtImportResult(table, dropped, len(order), compensate)


def options_config(options: FtCsvOptions) -> dict[str, Any]:
    """``options`` as a JSON-serialisable dict (for dataset provenance)."""

    def plain(v):
        return [plain(x) for x in v] if isinstance(v, tuple | list) else v

    return {k: plain(v) for k, v in vars(options).items()}


def write_ft_dataset(
    store,
    name: str,
    version: str,
    csv: str | Path,
    options: FtCsvOptions,
    *,
    source: str = "recorded",
    licence: str | None = None,
    card: str | None = None,
    code_commit: str = "unknown",
):
    """Import ``csv`` and publish it as the ``twc``-kind version ``name@version`` of ``store``.

    ``source`` is the provenance source: ``recorded`` for a real sensor recording (default),
    ``synthetic`` for a synthesised one (never pass synthesised data as recorded). Returns
    ``(manifest, result)``.
    """
    result = import_ft_csv(csv, options)
    csv = Path(csv)
    provenance = Provenance(
        generator="import-ft",
        source=source,
        config={"csv": str(csv.resolve()), **options_config(options)},
        code_commit=code_commit,
        licence=licence,
    )
    if card is None:
        split = (
            "weight separated into noncontact_wrench (gravity compensation)"
            if result.gravity_compensated
            else "no gravity compensation: contact_wrench includes the weight, "
            "noncontact_wrench = 0"
        )
        n_drop = len(result.dropped_lines)
        dropped = f", {n_drop} rows with missing values dropped" if n_drop else ""
        card = (
            f"# {name}\n\nTask wrenches imported from the F/T sensor CSV {csv.name} "
            f"({result.trials} trials, {result.table.num_rows} rows"
            f"{dropped}); "
            f"source: {source.upper()}. Sensor reads the {options.measures} wrench; {split}; "
            "inertial terms are not separated; n_contacts = -1 (unknown).\n"
            "Schema and wrench convention: see datasets/twc/README.md.\n"
        )
    manifest = store.write(name, version, result.table, kind="twc", provenance=provenance,
                           card=card)  # fmt: skip
    return manifest, result
