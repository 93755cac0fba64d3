r"""Import recorded data-glove trajectories from a folder of text files (one recording per file).

Each file (``.csv`` or ``.txt``, with or without a header row; fields separated by ``,``,
``, ``, ``;``, tab or whitespace, detected per file) holds one recording: sensor fields,
optionally a time stamp, a packet counter, IMU quaternions and metadata fields. Every option is
a field of :class:`GloveCsvOptions`; its command-line flag is the field name with ``-`` for
``_`` (``max_gap_s`` is ``--max-gap-s``), except ``has_header`` (``--no-header``) and
``rate_hz=None`` (``--keep-rate``). Errors name the flag.

Fields are named by the header (names lower-cased, other characters as ``_``), or with
``columns`` (``--columns``) naming every field of a line in order: ``time`` is the time stamp,
``counter`` a packet counter, ``_`` or ``-`` a field to drop, a name in ``imu_columns`` an IMU
component; every other name is a sensor. Without a header or ``columns`` the fields are
``col0, col1, ...`` and every column option may give 0-based positions (counting every field
of a line), the time stamp included.

The class label comes from the file's immediate sub-folder (``DIR/<label>/<file>``), a column
or a file-name pattern group. It is a grasp type (``label_kind="grasp_type"``, checked against
``allowed_grasp_types``) or the grasped object (``label_kind="object"``, a free vocabulary;
stored in ``object``, with ``grasp_type`` ``""``). The session and subject come from a path
folder, a column, a file-name regex (e.g. ``filename:(?P<session>\d{8})_`` for files named by
a recording date) or a default.

Sensor values are mapped from ``raw_range`` to 0..1. IMU quaternions (four fields per IMU in
w, x, y, z order) are kept as recorded, not scaled and not normalised; when resampled, each
component is interpolated linearly after flipping signs so consecutive quaternions lie in
one hemisphere (q and -q are one rotation), without renormalising. The recording is
resampled by linear interpolation onto ``t0 + k / rate_hz``. Gaps (a step longer than 1.5
times the file's median step) are reported per file and interpolated over up to
``max_gap_s``; a longer gap is an error for the file. A time stamp that does not increase (a
reset, a step back or a repeated stamp) is by default taken as one median step of the file's
clock (``time_resets="continue"``: the frames keep their order and the repairs are counted per
file); ``"split"`` makes each run its own trajectory ``<id>#run<k>``; ``"refuse"`` is an error.

Output kind: a table with exactly the legacy 14-sensor layout (header names equal to
GLOVE_SENSORS, grasp-type labels, no IMU, no session source) is a ``glove_trajectories``
table; anything else is a ``glove_recordings`` table of its own
:class:`~taskgrasp.data.glove_layout.GloveLayout` (the user's sensor names, ``session``,
``imu``). Files are read in sorted order of their path relative to the folder. The importer
only returns a table; writing it is the dataset store's job.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa

from taskgrasp.data.glove_layout import LABEL_KINDS, GloveLayout
from taskgrasp.data.schemas import GLOVE_SENSORS, GRASP_TYPES
from taskgrasp.recognition.glove_read import SKIP_PREFIX, FileProblem, read_fields, sanitise_name
from taskgrasp.recognition.glove_table import GloveTrajectory, trajectories_to_table

__all__ = [
    "DEFAULT_FILE_GLOB",
    "FileReport",
    "GloveCsvOptions",
    "GloveImportError",
    "GloveImportResult",
    "import_glove_csv",
]

_LABEL_SOURCES = ("folder", "column", "filename")
_ON_ERROR = ("skip", "reject")
_TIME_RESETS = ("continue", "split", "refuse")
_PATTERN_GROUPS = frozenset({"subject", "session", "object", "grasp_type", "trial"})
#: The options that name one non-sensor column each (besides the label and IMU columns).
_ROLE_OPTIONS = ("time_column", "counter_column", "subject_column", "object_column", "trial_column")
_INT16_MAX = 32767
#: A step longer than this many median steps is a gap.
GAP_FACTOR = 1.5
#: Default ``file_glob``: comma-separated patterns, matched at any depth.
DEFAULT_FILE_GLOB = "**/*.csv,**/*.txt"
#: Flags of the fields whose flag is not ``--<name with - for _>``.
_FLAGS = {"has_header": "--no-header", "rate_hz": "--rate-hz / --keep-rate"}

Column = str | int


def flag(name: str) -> str:
    """The command-line flag of option field ``name``, e.g. ``--max-gap-s``."""
    return _FLAGS.get(name, "--" + name.replace("_", "-"))


class GloveImportError(ValueError):
    """A glove import failed; ``path`` and ``reason`` name the file and the problem.

    ``path`` is None for failures of the whole import (no files, nothing imported).
    """

    def __init__(self, message: str, path: Path | None = None, reason: str | None = None):
        super().__init__(message)
        self.path = path
        self.reason = reason


def _fail(ok: bool, name: str, message: str) -> None:
    if not ok:
        raise ValueError(f"{flag(name)}: {message} (an option for all files)")


def _as_tuple(value: object) -> object:
    return tuple(value) if isinstance(value, list) else value


def _is_position(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def _is_column(value: object) -> bool:
    return _is_position(value) or (isinstance(value, str) and value.strip() != "")


# --------------------------------------------------------------------------------------------
# Options
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class GloveCsvOptions:
    r"""How to read a folder of glove recordings (flags: see the module docstring).

    Parameters
    ----------
    label_from : {"folder", "column", "filename"}
        Where the class label comes from: the file's immediate sub-folder name, the
        ``label_column`` (constant within a file), or the ``grasp_type`` (or ``object``) group
        of ``filename_pattern``.
    label_kind : {"grasp_type", "object"}
        What the label names. ``grasp_type``: checked against ``allowed_grasp_types``;
        ``object``: any non-empty name, stored in ``object`` (``grasp_type`` is ``""``).
    label_column : str or int
        Column of the label (``label_from="column"``); never a sensor.
    has_header : bool
        False (``--no-header``): the first line is data; name the fields with ``columns`` or
        use positions.
    columns : tuple of str or None
        Names of every field of a line, in order. Reserved: ``time`` (time stamp), ``counter``
        (packet counter), ``_`` / ``-`` (drop). Names in ``imu_columns`` are IMU components,
        names given as metadata columns are metadata; every other name is a sensor (lower case
        letters, digits, ``_``).
    sensor_columns : tuple of str, tuple of int, or None
        The sensor columns (any number >= 1), in the dataset's order: names or 0-based
        positions. None: every column that is no other role.
    sensor_groups : mapping of str to tuple of str
        Named groups of sensors (e.g. ``bend``, ``pressure``), stored in the layout.
    imu_columns : tuple of str, tuple of int, or None
        IMU quaternion columns, four per IMU in w, x, y, z order.
    imu_names : tuple of str or None
        One name per IMU. None: the common prefix of each IMU's column names when they end in
        ``_qw _qx _qy _qz`` or ``_w _x _y _z``, else ``imu1, imu2, ...``.
    raw_range : (float, float) or None
        Raw sensor range ``(lo, hi)`` mapped to 0..1, e.g. ``(0, 1000)``; values outside it are
        an error. None: values are already 0..1.
    time_column : str, int or None
        Time-stamp column (``"time"`` when ``columns`` names one). None: frames are sampled at
        ``input_rate_hz``.
    counter_column : str, int or None
        Packet-counter column (``"counter"`` when ``columns`` names one): lost packets (counter
        jumps > 1) are reported per file. Never a sensor.
    time_scale_s : float
        Seconds per time unit (``--time-unit ms`` gives 0.001).
    time_resets : {"continue", "split", "refuse"}
        A time stamp that does not increase: one median step of the file's clock (the clock
        restarted or stalled; counted in :attr:`FileReport.clock_repairs`), the start of a new
        run (trajectory ``<id>#run<k>``), or an error for the file.
    input_rate_hz : float
        Sampling rate of files without a time column, Hz.
    rate_hz : float or None
        Target rate, Hz (linear interpolation onto ``t0 + k / rate_hz``). None: keep the
        recorded frames and their times.
    max_gap_s : float or None
        Longest gap that is interpolated over, s; a longer gap is an error for the file. None:
        interpolate over any gap (gaps are reported either way).
    subject_from, session_from : str or None
        ``"folder:K"`` (the K-th folder of the file's path under the folder, 0-based),
        ``"column:NAME"`` (constant within a file), ``"filename:REGEX"`` (searched in the file
        name; the group named ``session``/``subject``, else group 1, else the whole match) or
        ``"value:TEXT"``.
    subject_column, object_column, trial_column : str, int or None
        Metadata columns (constant within a file).
    filename_pattern : str or None
        Regex that must match the whole file name, with optional named groups ``subject``,
        ``session``, ``object``, ``grasp_type``, ``trial``.
    default_subject, default_session, default_object : str
        Used when nothing else gives them.
    on_error : {"skip", "reject"}
        Skip bad files (listed in ``GloveImportResult.skipped``) or stop at the first one.
    allowed_grasp_types : tuple of str
        Accepted grasp-type labels (``label_kind="grasp_type"``).
    file_glob : str
        Comma-separated ``pathlib.Path.glob`` patterns of the recordings.
    delimiter : str
        ``"auto"`` (detected per file), ``tab``, ``whitespace`` or the separator.
    """

    label_from: str = "folder"
    label_kind: str = "grasp_type"
    label_column: Column = "grasp_type"
    has_header: bool = True
    columns: tuple[str, ...] | None = None
    sensor_columns: tuple[Column, ...] | None = None
    sensor_groups: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    imu_columns: tuple[Column, ...] | None = None
    imu_names: tuple[str, ...] | None = None
    raw_range: tuple[float, float] | None = None
    time_column: Column | None = None
    counter_column: Column | None = None
    time_scale_s: float = 1.0
    time_resets: str = "continue"
    input_rate_hz: float = 100.0
    rate_hz: float | None = 100.0
    max_gap_s: float | None = None
    subject_from: str | None = None
    session_from: str | None = None
    subject_column: Column | None = None
    object_column: Column | None = None
    trial_column: Column | None = None
    filename_pattern: str | None = None
    default_subject: str = "unknown"
    default_session: str = "unknown"
    default_object: str = "unknown"
    on_error: str = "reject"
    allowed_grasp_types: tuple[str, ...] = GRASP_TYPES
    file_glob: str = DEFAULT_FILE_GLOB
    delimiter: str = "auto"

    def __post_init__(self) -> None:
        for name in (
            "columns",
            "sensor_columns",
            "imu_columns",
            "imu_names",
            "raw_range",
            "allowed_grasp_types",
        ):
            object.__setattr__(self, name, _as_tuple(getattr(self, name)))
        groups = {str(g): tuple(m) for g, m in dict(self.sensor_groups).items()}
        object.__setattr__(self, "sensor_groups", groups)
        if self.columns is not None:
            for name, reserved in (("time_column", "time"), ("counter_column", "counter")):
                if getattr(self, name) is None and reserved in self.columns:
                    object.__setattr__(self, name, reserved)
        self._check_choices()
        self._check_names()
        self._check_column_lists()
        self._check_numbers()
        self._compile_patterns()

    def _check_choices(self) -> None:
        for name, choices in (
            ("label_from", _LABEL_SOURCES),
            ("on_error", _ON_ERROR),
            ("label_kind", LABEL_KINDS),
            ("time_resets", _TIME_RESETS),
        ):
            value = getattr(self, name)
            _fail(value in choices, name, f"must be one of {', '.join(choices)}; got {value!r}")

    def _check_names(self) -> None:
        for name in (
            "default_subject",
            "default_session",
            "default_object",
            "file_glob",
            "delimiter",
        ):
            value = getattr(self, name)
            _fail(
                isinstance(value, str) and value != "",
                name,
                f"must be a non-empty string; got {value!r}",
            )
        _fail(
            _is_column(self.label_column),
            "label_column",
            f"must be a column name or position; got {self.label_column!r}",
        )
        for name in _ROLE_OPTIONS:
            value = getattr(self, name)
            _fail(
                value is None or _is_column(value),
                name,
                f"must be a column name, a 0-based position or unset; got {value!r}",
            )
        types = self.allowed_grasp_types
        _fail(
            isinstance(types, tuple)
            and len(types) > 0
            and all(isinstance(t, str) and t for t in types),
            "allowed_grasp_types",
            f"must be a non-empty list of names; got {types!r} (default: the 12 GRASP_TYPES)",
        )

    def _check_column_lists(self) -> None:
        if self.columns is not None:
            _fail(
                len(self.columns) > 0
                and all(isinstance(c, str) and c.strip() for c in self.columns),
                "columns",
                f"must name every field of a line; got {self.columns!r}",
            )
            named = [c for c in self.columns if c not in ("_", "-")]
            dup = sorted({c for c in named if named.count(c) > 1})
            _fail(not dup, "columns", f"names {dup} more than once (use _ for every dropped field)")
        for name in ("sensor_columns", "imu_columns"):
            cols = getattr(self, name)
            if cols is None:
                continue
            ok = (
                isinstance(cols, tuple)
                and len(cols) > 0
                and (
                    all(isinstance(c, str) and c.strip() for c in cols)
                    or all(_is_position(c) for c in cols)
                )
            )
            _fail(
                ok,
                name,
                f"must be all column names or all 0-based positions (int >= 0), "
                f"not a mix; got {cols!r}",
            )
            _fail(len(set(cols)) == len(cols), name, f"lists a column twice: {cols!r}")
        imu = self.imu_columns or ()
        _fail(
            len(imu) % 4 == 0,
            "imu_columns",
            f"needs four columns (w, x, y, z) per IMU; got {len(imu)}",
        )
        if self.imu_names is not None:
            _fail(
                len(self.imu_names) * 4 == len(imu),
                "imu_names",
                f"needs one name per IMU ({len(imu) // 4}); got {self.imu_names!r}",
            )

    def _check_numbers(self) -> None:
        def positive(value: object) -> bool:
            return (
                isinstance(value, int | float)
                and not isinstance(value, bool)
                and math.isfinite(value)
                and value > 0
            )

        for name in ("time_scale_s", "input_rate_hz"):
            value = getattr(self, name)
            _fail(positive(value), name, f"must be a positive number; got {value!r}")
        for name in ("rate_hz", "max_gap_s"):
            value = getattr(self, name)
            _fail(
                value is None or positive(value),
                name,
                f"must be a positive number or unset; got {value!r}",
            )
        rr = self.raw_range
        if rr is not None:
            ok = (
                isinstance(rr, tuple)
                and len(rr) == 2
                and all(isinstance(v, int | float) and math.isfinite(v) for v in rr)
                and rr[0] < rr[1]
            )
            _fail(ok, "raw_range", f"must be LO HI with LO < HI, e.g. 0 1000; got {rr!r}")

    def _compile_patterns(self) -> None:
        for name in ("subject_from", "session_from"):
            value = getattr(self, name)
            if value is not None:
                _parse_source(value, name)
        if self.filename_pattern is None:
            _fail(
                self.label_from != "filename",
                "filename_pattern",
                "is needed with --label-from filename (a regex with a (?P<grasp_type>...) "
                "or (?P<object>...) group)",
            )
            return
        regex = _compile(self.filename_pattern, "filename_pattern")
        unknown = set(regex.groupindex) - _PATTERN_GROUPS
        _fail(
            not unknown,
            "filename_pattern",
            f"has unknown named groups {sorted(unknown)}; allowed: {sorted(_PATTERN_GROUPS)}",
        )
        _fail(
            self.label_from != "filename" or self.label_kind in regex.groupindex,
            "filename_pattern",
            f"needs a (?P<{self.label_kind}>...) group with --label-from filename; got "
            f"{self.filename_pattern!r}",
        )

    def role_columns(self) -> list[tuple[Column, str]]:
        """Configured non-sensor columns (label, time, counter, metadata, IMU) and their
        option names."""
        roles = [(self.label_column, "label_column")] if self.label_from == "column" else []
        for name in _ROLE_OPTIONS:
            if getattr(self, name) is not None:
                roles.append((getattr(self, name), name))
        for name in ("subject_from", "session_from"):
            spec = getattr(self, name)
            if spec is not None and spec.startswith("column:"):
                arg = spec.split(":", 1)[1]
                roles.append((int(arg) if arg.isdigit() else arg, name))
        return roles + [(c, "imu_columns") for c in self.imu_columns or ()]

    def session_given(self) -> bool:
        """Whether sessions come from anywhere but the default."""
        pattern = self.filename_pattern or ""
        return self.session_from is not None or "(?P<session>" in pattern


def _compile(pattern: str, name: str) -> re.Pattern:
    try:
        return re.compile(pattern)
    except re.error as exc:
        raise ValueError(
            f"{flag(name)}: {pattern!r} is not a valid regular expression: {exc} (an option for "
            "all files)"
        ) from None


def _parse_source(spec: str, name: str) -> tuple[str, str]:
    """``"folder:0"`` -> ("folder", "0"), checked."""
    kind, _, arg = str(spec).partition(":")
    kinds = ("folder", "column", "filename", "value")
    _fail(
        kind in kinds and arg != "",
        name,
        f"must be folder:K, column:NAME, filename:REGEX or value:TEXT; got {spec!r}",
    )
    if kind == "folder":
        _fail(arg.isdigit(), name, f"folder:K needs a 0-based folder index K; got {spec!r}")
    if kind == "filename":
        _compile(arg, name)
    return kind, arg


# --------------------------------------------------------------------------------------------
# Results
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FileReport:
    """What one imported file held.

    Attributes
    ----------
    path : pathlib.Path
        The file.
    lines : int
        Data lines read (frames recorded).
    delimiter : str
        Field separator used.
    runs : int
        Runs (trajectories) the file gave (> 1 only with ``time_resets="split"``).
    gaps : int
        Steps longer than GAP_FACTOR times the median step.
    longest_gap_s : float
        Longest step between samples, s.
    lost_packets : int
        Packets missing by the counter (0 without a counter column).
    clock_repairs : int
        Time stamps that did not increase, each taken as one median step
        (``time_resets="continue"``).
    truncated_last_line : bool
        The last line was cut off (fewer fields) and dropped; it is not in ``lines``.
    """

    path: Path
    lines: int
    delimiter: str
    runs: int
    gaps: int
    longest_gap_s: float
    lost_packets: int
    clock_repairs: int = 0
    truncated_last_line: bool = False


@dataclass(frozen=True)
class GloveImportResult:
    """Outcome of :func:`import_glove_csv`.

    Attributes
    ----------
    table : pyarrow.Table
        The imported trajectories (schema :attr:`schema`).
    kind : {"glove_trajectories", "glove_recordings"}
        The dataset kind of ``table``.
    layout : GloveLayout
        Sensor names, groups, IMUs and label kind (also in ``schema``'s metadata for
        ``glove_recordings``).
    imported : list of pathlib.Path
        Files imported, in read order.
    skipped : list of (pathlib.Path, str)
        Files skipped and why (the reason starts with the file's relative path).
    reports : list of FileReport
        One per imported file: lines, runs, gaps, lost packets.
    """

    table: pa.Table
    kind: str
    layout: GloveLayout
    imported: list[Path]
    skipped: list[tuple[Path, str]]
    reports: list[FileReport]

    @property
    def schema(self) -> pa.Schema:
        """The table's schema (pass it to ``DatasetStore.write(schema=...)``)."""
        return self.table.schema


# --------------------------------------------------------------------------------------------
# One file
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class _Recording:
    """A parsed run before trial numbers are assigned."""

    trajectory_id: str
    subject: str
    session: str
    object: str
    grasp_type: str
    trial: int | None
    time_s: np.ndarray
    sensors: np.ndarray
    imu: np.ndarray | None
    sensor_names: tuple[str, ...]
    imu_names: tuple[str, ...]


def _column(frame: pd.DataFrame, col: Column, option: str) -> str:
    """The frame's name of ``col`` (a name or a 0-based position)."""
    columns = list(frame.columns)
    if _is_position(col):
        if col >= len(columns):
            raise FileProblem(
                f"has {len(columns)} fields per line, so position {col} (from {flag(option)}) "
                "does not exist (positions are 0-based over all fields)",
                f"fix {flag(option)}",
                scope="options",
            )
        return columns[col]
    if col not in columns and sanitise_name(col) in columns:
        return sanitise_name(col)
    if col not in columns:
        shown = [c for c in columns if not c.startswith(SKIP_PREFIX)]
        raise FileProblem(
            f"has no column {col!r} (from {flag(option)}); its columns are {shown}",
            f"fix {flag(option)}, or name the fields with --columns",
            scope="options",
        )
    return col


def _numeric(series: pd.Series, what: str) -> np.ndarray:
    """Float values of a column; a missing, non-numeric or infinite cell is a FileProblem."""
    values = pd.to_numeric(series, errors="coerce").to_numpy(dtype=float, na_value=np.nan)
    if series.isna().any():
        row = int(np.flatnonzero(series.isna().to_numpy())[0]) + 1
        raise FileProblem(
            f"has a missing value (empty or NaN) in {what} at data row {row}",
            "repair the file, or pass --on-error skip",
        )
    bad = ~np.isfinite(values)
    if bad.any():
        row = int(np.flatnonzero(bad)[0]) + 1
        raise FileProblem(
            f"has a non-numeric or infinite value {series.iloc[row - 1]!r} in {what} at data "
            f"row {row}",
            "repair the file, or pass --on-error skip",
        )
    return values


def _sensor_columns(frame: pd.DataFrame, options: GloveCsvOptions) -> list[str]:
    if options.sensor_columns is not None:
        return [_column(frame, c, "sensor_columns") for c in options.sensor_columns]
    taken = {_column(frame, c, option) for c, option in options.role_columns()}
    names = [c for c in frame.columns if c not in taken and not c.startswith(SKIP_PREFIX)]
    if not names:
        raise FileProblem(
            "has no sensor columns left after the time, IMU and metadata columns",
            "choose them with --sensor-columns",
            scope="options",
        )
    if sorted(names) == sorted(GLOVE_SENSORS):
        return list(GLOVE_SENSORS)
    return names


def _sensor_values(frame: pd.DataFrame, names: list[str], options: GloveCsvOptions) -> np.ndarray:
    """Sensor readings mapped to 0..1, shape (n, d)."""
    lo, hi = options.raw_range if options.raw_range is not None else (0.0, 1.0)
    values = np.column_stack([_numeric(frame[n], f"sensor column {n!r}") for n in names])
    outside = (values < lo) | (values > hi)
    if outside.any():
        row, col = (int(i[0]) for i in np.nonzero(outside))
        given = options.raw_range is not None
        fix = (
            "widen --raw-range if it is wrong for all files, check --columns / "
            "--sensor-columns, or repair the file"
            if given
            else "give the sensors' raw range with --raw-range LO HI, e.g. 0 1000"
        )
        raise FileProblem(
            f"has value {values[row, col]:g} in sensor column {names[col]!r} at data row "
            f"{row + 1}, outside the raw range ({lo:g}, {hi:g})"
            + ("" if given else " (without --raw-range, sensor values must be 0..1)"),
            fix,
            scope="file" if given else "options",
        )
    return (values - lo) / (hi - lo)


def _imu_names(columns: list[str], options: GloveCsvOptions) -> tuple[str, ...]:
    if options.imu_names is not None:
        return tuple(options.imu_names)
    names = []
    for k in range(len(columns) // 4):
        quad = columns[4 * k : 4 * k + 4]
        prefixes = {re.sub(r"_q?[wxyz]$", "", c) for c in quad}
        suffixed = all(re.search(rf"_q?{c}$", n) for n, c in zip(quad, "wxyz", strict=True))
        names.append(prefixes.pop() if suffixed and len(prefixes) == 1 else f"imu{k + 1}")
    return tuple(names)


def _time_stamps(frame: pd.DataFrame, options: GloveCsvOptions) -> np.ndarray:
    """Sample times in s (the file's own clock), shape (n,)."""
    if options.time_column is None:
        return np.arange(len(frame)) / options.input_rate_hz
    name = _column(frame, options.time_column, "time_column")
    return _numeric(frame[name], f"time column {name!r}") * options.time_scale_s


def _continued_clock(t: np.ndarray) -> tuple[np.ndarray, int]:
    """``t`` with every step that does not increase replaced by the median increasing step
    (a clock that restarted or stalled), and the number of steps replaced."""
    steps = np.diff(t)
    bad = steps <= 0
    if not bad.any():
        return t, 0
    forward = steps[~bad]
    if not forward.size:
        raise FileProblem(
            "has no increasing time stamp", "name the right --time-column, or drop it"
        )
    steps = np.where(bad, np.median(forward), steps)
    return np.concatenate([t[:1], t[0] + np.cumsum(steps)]), int(bad.sum())


def _runs(t: np.ndarray, options: GloveCsvOptions) -> list[slice]:
    """Slices of strictly increasing time (one unless time resets are split)."""
    back = np.flatnonzero(np.diff(t) <= 0) + 1
    if back.size and options.time_resets == "refuse":
        row = int(back[0]) + 1
        raise FileProblem(
            f"has time {t[row - 1]:g} s at data row {row}, not after {t[row - 2]:g} s at row "
            f"{row - 1} (the time stamp resets or goes back)",
            "pass --time-resets continue (one clock) or split (one trajectory per run)",
        )
    edges = [0, *back.tolist(), len(t)]
    runs = [slice(a, b) for a, b in zip(edges[:-1], edges[1:], strict=True)]
    short = [r for r in runs if r.stop - r.start < 2]
    if short:
        raise FileProblem(
            f"has a run of {short[0].stop - short[0].start} frame at data row "
            f"{short[0].start + 1}; a trajectory needs at least 2 frames",
            "repair the file, or pass --on-error skip",
        )
    return runs


def _gaps(t: np.ndarray, runs: list[slice], options: GloveCsvOptions) -> tuple[int, float]:
    """(number of gaps, longest step in s) over the runs; a step > max_gap_s is a problem."""
    steps = np.concatenate([np.diff(t[r]) for r in runs])
    median = float(np.median(steps))
    longest = float(steps.max())
    if options.max_gap_s is not None and longest > options.max_gap_s:
        raise FileProblem(
            f"has a gap of {longest:g} s, longer than --max-gap-s {options.max_gap_s:g}",
            "raise --max-gap-s (unset interpolates over any gap), or pass --on-error skip",
        )
    return int((steps > GAP_FACTOR * median).sum()), longest


def _lost_packets(frame: pd.DataFrame, options: GloveCsvOptions) -> int:
    if options.counter_column is None:
        return 0
    name = _column(frame, options.counter_column, "counter_column")
    jumps = np.diff(_numeric(frame[name], f"counter column {name!r}"))
    return int(np.clip(jumps[jumps > 0] - 1, 0, None).sum())


def _align_quaternions(q: np.ndarray) -> np.ndarray:
    """Flip signs so consecutive quaternions of each IMU lie in one hemisphere (q ~ -q)."""
    q = q.reshape(len(q), -1, 4).copy()
    dots = np.einsum("tij,tij->ti", q[1:], q[:-1])
    flips = np.cumprod(np.where(dots < 0, -1.0, 1.0), axis=0)
    q[1:] *= flips[:, :, None]
    return q.reshape(len(q), -1)


def _imu_run(imu: np.ndarray, options: GloveCsvOptions) -> np.ndarray:
    """IMU components of one run: as recorded, or sign-aligned when they will be resampled."""
    return imu if options.rate_hz is None else _align_quaternions(imu)


def _resample(
    t: np.ndarray, values: np.ndarray, rate_hz: float | None
) -> tuple[np.ndarray, np.ndarray]:
    """Linear interpolation of (n, k) values at times ``t`` onto ``k / rate_hz`` from t[0]."""
    t = t - t[0]
    if rate_hz is None:
        return t, values
    n_out = int(math.floor(t[-1] * rate_hz + 1e-9)) + 1
    if n_out < 2:
        raise FileProblem(
            f"spans {t[-1]:g} s, less than one frame at --rate-hz {rate_hz:g}",
            "lower --rate-hz, or pass --keep-rate",
        )
    grid = np.arange(n_out) / rate_hz
    return grid, np.column_stack([np.interp(grid, t, values[:, j]) for j in range(values.shape[1])])


def _constant_text(frame: pd.DataFrame, col: Column, option: str) -> str:
    name = _column(frame, col, option)
    values = frame[name]
    if values.isna().any():
        row = int(np.flatnonzero(values.isna().to_numpy())[0]) + 1
        raise FileProblem(
            f"has an empty {flag(option)} value in {name!r} at data row {row}",
            "repair the file, or pass --on-error skip",
        )
    distinct = sorted({str(v).strip() for v in values})
    if len(distinct) != 1:
        raise FileProblem(
            f"has {len(distinct)} different values in {name!r} ({flag(option)}: "
            f"{', '.join(distinct[:5])}); one file must hold one recording",
            "split the file, or pass --on-error skip",
        )
    return distinct[0]


def _pattern_groups(name: str, options: GloveCsvOptions) -> dict[str, str]:
    if options.filename_pattern is None:
        return {}
    match = re.fullmatch(options.filename_pattern, name)
    if match is None:
        raise FileProblem(
            f"has a name {name!r} that does not match --filename-pattern "
            f"'{options.filename_pattern}' (which must match the whole file name)",
            "fix --filename-pattern, or pass --on-error skip",
            scope="options",
        )
    return {k: v for k, v in match.groupdict().items() if v is not None}


def _from_source(spec: str, what: str, frame: pd.DataFrame, rel: Path) -> str:
    """The value of a ``folder:K`` / ``column:NAME`` / ``filename:REGEX`` / ``value:`` spec."""
    option = f"{what}_from"
    kind, arg = _parse_source(spec, option)
    if kind == "value":
        return arg
    if kind == "column":
        return _constant_text(frame, int(arg) if arg.isdigit() else arg, option)
    if kind == "folder":
        folders = rel.parts[:-1]
        if int(arg) >= len(folders):
            raise FileProblem(
                f"is in {len(folders)} folder(s) under the import folder, so {flag(option)} "
                f"folder:{arg} does not exist",
                f"fix {flag(option)}",
                scope="options",
            )
        return folders[int(arg)]
    match = re.search(arg, rel.name)
    if match is None:
        raise FileProblem(
            f"has a name {rel.name!r} in which {flag(option)} {arg!r} finds nothing",
            f"fix {flag(option)}, or pass --on-error skip",
            scope="options",
        )
    groups = match.groupdict()
    value = groups.get(what) or (match.group(1) if match.re.groups else match.group(0))
    return value


def _label(frame: pd.DataFrame, rel: Path, groups: dict[str, str], options: GloveCsvOptions) -> str:
    if options.label_from == "folder":
        if rel.parent == Path("."):
            raise FileProblem(
                "is not inside a class sub-folder; --label-from folder expects DIR/<label>/<file>",
                "move it into a sub-folder named by its label, or pass --label-from column / "
                "filename",
            )
        label, source = rel.parent.name.strip(), "folder name"
    elif options.label_from == "column":
        label, source = _constant_text(frame, options.label_column, "label_column"), "column"
    else:
        label, source = groups.get(options.label_kind, "").strip(), "file name"
    if not label:
        raise FileProblem(f"has an empty label (from its {source})", "fix --label-from")
    if options.label_kind == "grasp_type" and label not in options.allowed_grasp_types:
        close = difflib.get_close_matches(label, options.allowed_grasp_types, n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise FileProblem(
            f"has label {label!r} (from its {source}), which is not an allowed grasp type; {hint}"
            f"allowed: {', '.join(options.allowed_grasp_types)}",
            "for labels that name objects (or any other classes) pass --label-kind object; for "
            "other grasp types list them with --allowed-grasp-types",
            scope="options",
        )
    return label


def _trial(frame: pd.DataFrame, groups: dict[str, str], options: GloveCsvOptions) -> int | None:
    if options.trial_column is not None:
        text = _constant_text(frame, options.trial_column, "trial_column")
    elif "trial" in groups:
        text = groups["trial"]
    else:
        return None
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (value.is_integer() and 0 <= value <= _INT16_MAX):
        raise FileProblem(
            f"has trial {text!r}; a trial must be an integer 0..{_INT16_MAX}",
            "fix --trial-column / --filename-pattern",
        )
    return int(value)


def _identity(frame: pd.DataFrame, rel: Path, options: GloveCsvOptions) -> dict:
    """Label, subject, session, object and trial of one file."""
    groups = _pattern_groups(rel.name, options)
    label = _label(frame, rel, groups, options)
    if options.subject_from is not None:
        subject = _from_source(options.subject_from, "subject", frame, rel)
    elif options.subject_column is not None:
        subject = _constant_text(frame, options.subject_column, "subject_column")
    else:
        subject = groups.get("subject", options.default_subject)
    session = (
        _from_source(options.session_from, "session", frame, rel)
        if options.session_from is not None
        else groups.get("session", options.default_session)
    )
    if options.object_column is not None:
        obj = _constant_text(frame, options.object_column, "object_column")
    else:
        obj = groups.get("object", options.default_object)
    if options.label_kind == "object":
        obj, grasp = label, groups.get("grasp_type", "")
    else:
        grasp = label
    return {
        "subject": subject,
        "session": session,
        "object": obj,
        "grasp_type": grasp,
        "trial": _trial(frame, groups, options),
    }


def _parse_file(
    path: Path, rel: Path, options: GloveCsvOptions
) -> tuple[list[_Recording], FileReport]:
    frame, sep, truncated = read_fields(
        path, options.has_header, options.columns, options.delimiter
    )
    ident = _identity(frame, rel, options)
    names = _sensor_columns(frame, options)
    imu_cols = [_column(frame, c, "imu_columns") for c in options.imu_columns or ()]
    sensors = _sensor_values(frame, names, options)
    imu = (
        np.column_stack([_numeric(frame[c], f"IMU column {c!r}") for c in imu_cols])
        if imu_cols
        else None
    )
    t = _time_stamps(frame, options)
    repairs = 0
    if options.time_resets == "continue":
        t, repairs = _continued_clock(t)
    runs = _runs(t, options)
    n_gaps, longest = _gaps(t, runs, options)
    base = rel.with_suffix("").as_posix()
    imu_names = _imu_names(imu_cols, options)
    recordings = []
    for k, run in enumerate(runs, start=1):
        block = (
            sensors[run] if imu is None else np.hstack([sensors[run], _imu_run(imu[run], options)])
        )
        time_s, values = _resample(t[run], block, options.rate_hz)
        d = len(names)
        recordings.append(
            _Recording(
                trajectory_id=base if len(runs) == 1 else f"{base}#run{k}",
                time_s=time_s,
                sensors=np.clip(values[:, :d], 0.0, 1.0).astype(np.float32),
                imu=None if imu is None else values[:, d:].astype(np.float32),
                sensor_names=tuple(names),
                imu_names=imu_names,
                **ident,
            )
        )
    report = FileReport(
        path, len(frame), sep, len(runs), n_gaps, longest, _lost_packets(frame, options), repairs,
        truncated,
    )  # fmt: skip
    return recordings, report


# --------------------------------------------------------------------------------------------
# The folder
# --------------------------------------------------------------------------------------------


def _assign_trials(recordings: Sequence[_Recording], legacy: bool) -> list[GloveTrajectory]:
    """Number recordings without a trial 1, 2, ... per (subject, session, object, grasp type),
    in read order, skipping numbers that recordings of the same key already carry."""

    def key(rec: _Recording) -> tuple[str, ...]:
        return (rec.subject, rec.session, rec.object, rec.grasp_type)

    used: dict[tuple[str, ...], set[int]] = {}
    for rec in recordings:
        if rec.trial is not None:
            used.setdefault(key(rec), set()).add(rec.trial)
    out = []
    for rec in recordings:
        trial = rec.trial
        if trial is None:
            taken = used.setdefault(key(rec), set())
            trial = next(k for k in range(1, _INT16_MAX + 1) if k not in taken)
            taken.add(trial)
        out.append(
            GloveTrajectory(
                rec.trajectory_id,
                rec.subject,
                rec.object,
                rec.grasp_type,
                trial,
                rec.time_s,
                rec.sensors,
                session=None if legacy else rec.session,
                imu=None if legacy else rec.imu,
            )
        )
    return out


def _file_paths(root: Path, options: GloveCsvOptions) -> list[Path]:
    patterns = [p.strip() for p in options.file_glob.split(",") if p.strip()]
    found = {p for pattern in patterns for p in root.glob(pattern) if p.is_file()}
    paths = sorted(found, key=lambda p: p.relative_to(root).as_posix())
    if not paths:
        raise GloveImportError(
            f"no files matching --file-glob {options.file_glob!r} under {str(root)!r}; check the "
            "folder, or give the files' pattern with --file-glob (e.g. '**/*.dat') (an option "
            "that affects all files)"
        )
    return paths


def _file_error(path: Path, problem: FileProblem) -> GloveImportError:
    scope = (
        "an option that affects all files"
        if problem.scope == "options"
        else "a problem of this file"
    )
    fix = problem.fix or "fix or remove the file, or pass --on-error skip to skip bad files"
    return GloveImportError(f"glove file {str(path)!r} {problem}: {fix} ({scope})", path=path)


def _layout(recordings: list[_Recording], options: GloveCsvOptions) -> GloveLayout:
    first = recordings[0]
    try:
        return GloveLayout(
            sensors=first.sensor_names,
            groups=options.sensor_groups,
            imu=first.imu_names,
            label_kind=options.label_kind,
        )
    except ValueError as err:
        raise GloveImportError(
            f"{err} (--columns / --sensor-groups / --imu-names; an option for all files)"
        ) from None


def _check_same_layout(recordings: list[_Recording], rel: Path, first: _Recording | None) -> None:
    if first is None or not recordings:
        return
    rec = recordings[0]
    if (rec.sensor_names, rec.imu_names) != (first.sensor_names, first.imu_names):
        raise FileProblem(
            f"has sensor columns {list(rec.sensor_names)}, but the first file has "
            f"{list(first.sensor_names)} (every file of a dataset has the same channels)",
            "name the fields the same way (--columns), or import these files separately",
        )


def import_glove_csv(directory: str | Path, options: GloveCsvOptions) -> GloveImportResult:
    """Import every recording under ``directory``.

    Parameters
    ----------
    directory : str or pathlib.Path
        Folder searched with ``options.file_glob`` (default ``.csv`` and ``.txt`` files at any
        depth).
    options : GloveCsvOptions
        Layout of the files (fields, labels, sessions, ranges, rates, error handling).

    Returns
    -------
    GloveImportResult
        ``table`` (kind ``glove_trajectories`` for the legacy 14-sensor layout, else
        ``glove_recordings``; sorted by trajectory_id then frame; time in s, sensors 0..1,
        IMU quaternions as recorded), ``kind``, ``layout``, ``imported``, ``skipped`` and
        per-file ``reports``. The trajectory id is the file's path relative to ``directory``
        without its suffix, e.g. ``"mug/20240312_101500"`` (``#run<k>`` appended per run when
        time resets are split).

    Raises
    ------
    GloveImportError
        The folder does not exist or holds no matching file; no file imported; files with
        different channels; a bad file with ``on_error="reject"`` (the message names the file,
        the reason, the flag that fixes it and whether it is this file or an option).
    """
    if not isinstance(options, GloveCsvOptions):
        raise TypeError(f"import_glove_csv expects GloveCsvOptions; got {type(options).__name__}")
    root = Path(directory)
    if not root.is_dir():
        raise GloveImportError(
            f"glove folder {str(root)!r} does not exist or is not a folder; "
            "pass the folder that holds the recordings"
        )
    paths = _file_paths(root, options)
    recordings: list[_Recording] = []
    imported, skipped, reports = [], [], []
    for path in paths:
        rel = path.relative_to(root)
        try:
            recs, report = _parse_file(path, rel, options)
            _check_same_layout(recs, rel, recordings[0] if recordings else None)
        except FileProblem as problem:
            if options.on_error == "reject":
                raise _file_error(path, problem) from None
            skipped.append((path, f"{rel.as_posix()}: {problem} ({problem.fix})"))
            continue
        recordings.extend(recs)
        imported.append(path)
        reports.append(report)
    if not recordings:
        first = skipped[0][1] if skipped else "none"
        raise GloveImportError(
            f"no glove file under {str(root)!r} could be imported: all {len(paths)} files were "
            f"skipped (first: {first})"
        )
    ids = [rec.trajectory_id for rec in recordings]
    if len(set(ids)) != len(ids):
        dup = sorted({i for i in ids if ids.count(i) > 1})
        raise GloveImportError(
            f"files under {str(root)!r} give duplicate trajectory ids {dup[:5]} (the same path "
            "with different suffixes); rename them or narrow --file-glob"
        )
    layout = _layout(recordings, options)
    legacy = (
        layout.sensors == GLOVE_SENSORS
        and not layout.imu
        and not options.session_given()
        and options.label_kind == "grasp_type"
    )
    trajectories = _assign_trials(recordings, legacy)
    table = trajectories_to_table(trajectories, None if legacy else layout)
    kind = "glove_trajectories" if legacy else "glove_recordings"
    return GloveImportResult(table, kind, layout, imported, skipped, reports)
