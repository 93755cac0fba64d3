"""Import recorded data-glove trajectories from a folder of CSV files (one recording per file).

Each CSV file (with a header row) holds one grasp recording: 14 sensor columns, optionally a
time column and metadata columns (grasp type, subject, object, trial). The grasp type comes
from the file's immediate sub-folder (``DIR/<grasp_type>/<file>.csv``), from a column, or from a
named group of a file-name regex. Sensor values are normalised from ``raw_range`` to 0..1 and
resampled by linear interpolation onto a uniform grid at ``rate_hz``.

Files are read in sorted order of their path relative to the folder, so the result is
deterministic. A bad file (unreadable, empty, wrong columns, non-numeric / missing / out-of-range
values, non-increasing time, fewer than 2 frames, unknown label) is either skipped and listed
with its reason (``on_error="skip"``) or stops the import with a :class:`GloveImportError`
naming it (``on_error="reject"``). The importer only returns a table; writing it is the dataset
store's job.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa

from taskgrasp.data.schemas import GLOVE_N_SENSORS, GLOVE_SENSORS, GRASP_TYPES
from taskgrasp.recognition.glove_table import GloveTrajectory, trajectories_to_table

__all__ = ["GloveCsvOptions", "GloveImportError", "GloveImportResult", "import_glove_csv"]

_LABEL_SOURCES = ("folder", "column", "filename")
_ON_ERROR = ("skip", "reject")
_PATTERN_GROUPS = frozenset({"subject", "object", "grasp_type", "trial"})
_INT16_MAX = 32767


class GloveImportError(ValueError):
    """A glove CSV import failed; ``path`` and ``reason`` name the file and the problem.

    ``path`` is None for failures of the whole import (no files, nothing imported).
    """

    def __init__(self, message: str, path: Path | None = None, reason: str | None = None):
        super().__init__(message)
        self.path = path
        self.reason = reason


class _FileProblem(Exception):
    """Internal: the reason one file cannot be imported (without the file name)."""


def _fail(ok: bool, message: str) -> None:
    if not ok:
        raise ValueError(message)


def _as_tuple(value: object) -> object:
    return tuple(value) if isinstance(value, list) else value


# --------------------------------------------------------------------------------------------
# Options
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class GloveCsvOptions:
    """How to read a folder of glove CSV recordings.

    Parameters
    ----------
    label_from : {"folder", "column", "filename"}
        Where the grasp type comes from: the file's immediate sub-folder name, the
        ``label_column`` (constant within a file), or the ``grasp_type`` group of
        ``filename_pattern``.
    label_column : str
        Column holding the grasp type (used with ``label_from="column"``; when present in a
        file it is never taken for a sensor column).
    sensor_columns : tuple of str, tuple of int, or None
        The 14 sensor columns, mapped in GLOVE_SENSORS order: names, or 0-based positions
        among all the file's columns. None: every column that is not a metadata column
        (time, label, subject, object, trial); if their names are exactly GLOVE_SENSORS they are
        matched by name, otherwise taken in file order. Must resolve to exactly 14 columns.
    raw_range : (float, float) or None
        Raw sensor range ``(lo, hi)``, e.g. ``(0, 4095)`` for 12-bit raw values, mapped to 0..1;
        values outside it are an error. None: values are already 0..1.
    time_column : str or None
        Column of time stamps (any increasing clock; see ``time_scale_s``). None: frames are
        taken as sampled at ``input_rate_hz``.
    time_scale_s : float
        Seconds per unit of ``time_column`` (1.0 for s, 0.001 for ms).
    input_rate_hz : float
        Sampling rate of files without a time column, Hz.
    rate_hz : float or None
        Target rate, Hz: the recording is linearly interpolated onto ``t0 + k / rate_hz``
        (``k = 0, 1, ...`` up to the last sample), which also fills gaps and regularises
        irregular sampling. None: keep the recorded frames and their times.
    max_gap_s : float or None
        Longest gap between consecutive samples that may be interpolated over, s; a longer gap
        is an error for the file. None: interpolate over any gap.
    subject_column, object_column, trial_column : str or None
        Optional metadata columns (constant within a file). Precedence: column, then the
        ``filename_pattern`` group, then the default.
    filename_pattern : str or None
        Regex that must match the whole file name (not the folder), with optional named groups
        ``subject``, ``object``, ``grasp_type``, ``trial``, e.g.
        ``r"(?P<subject>s\\d+)_(?P<object>\\w+)_t(?P<trial>\\d+)\\.csv"``.
    default_subject, default_object : str
        Subject and object when no column or pattern group gives them.
    on_error : {"skip", "reject"}
        Skip bad files (listed in ``GloveImportResult.skipped``) or raise GloveImportError on
        the first bad file.
    allowed_grasp_types : tuple of str
        Accepted labels; any other label is an error for its file.
    file_glob : str
        Which files under the folder are recordings (``pathlib.Path.glob`` pattern).
    delimiter : str
        CSV field separator.
    """

    label_from: str = "folder"
    label_column: str = "grasp_type"
    sensor_columns: tuple[str, ...] | tuple[int, ...] | None = None
    raw_range: tuple[float, float] | None = None
    time_column: str | None = None
    time_scale_s: float = 1.0
    input_rate_hz: float = 100.0
    rate_hz: float | None = 100.0
    max_gap_s: float | None = None
    subject_column: str | None = None
    object_column: str | None = None
    trial_column: str | None = None
    filename_pattern: str | None = None
    default_subject: str = "unknown"
    default_object: str = "unknown"
    on_error: str = "reject"
    allowed_grasp_types: tuple[str, ...] = GRASP_TYPES
    file_glob: str = "**/*.csv"
    delimiter: str = ","

    def __post_init__(self) -> None:
        for name in ("sensor_columns", "raw_range", "allowed_grasp_types"):
            object.__setattr__(self, name, _as_tuple(getattr(self, name)))
        _fail(
            self.label_from in _LABEL_SOURCES,
            f"GloveCsvOptions.label_from must be one of {_LABEL_SOURCES}; got {self.label_from!r}.",
        )
        _fail(
            self.on_error in _ON_ERROR,
            f"GloveCsvOptions.on_error must be 'skip' or 'reject'; got {self.on_error!r}.",
        )
        self._check_names()
        self._check_sensor_columns()
        self._check_numbers()
        self._compile_pattern()

    def _check_names(self) -> None:
        for name in ("label_column", "default_subject", "default_object", "file_glob"):
            value = getattr(self, name)
            _fail(
                isinstance(value, str) and value.strip() != "",
                f"GloveCsvOptions.{name} must be a non-empty string; got {value!r}.",
            )
        for name in ("time_column", "subject_column", "object_column", "trial_column"):
            value = getattr(self, name)
            _fail(
                value is None or (isinstance(value, str) and value.strip() != ""),
                f"GloveCsvOptions.{name} must be a column name or None; got {value!r}.",
            )
        _fail(
            isinstance(self.delimiter, str) and len(self.delimiter) >= 1,
            f"GloveCsvOptions.delimiter must be a non-empty string; got {self.delimiter!r}.",
        )
        types = self.allowed_grasp_types
        _fail(
            isinstance(types, tuple)
            and len(types) > 0
            and all(isinstance(t, str) and t for t in types),
            f"GloveCsvOptions.allowed_grasp_types must be a non-empty sequence of names; got "
            f"{types!r}. The default is GRASP_TYPES.",
        )

    def _check_sensor_columns(self) -> None:
        cols = self.sensor_columns
        if cols is None:
            return
        _fail(
            isinstance(cols, tuple) and len(cols) == GLOVE_N_SENSORS,
            f"GloveCsvOptions.sensor_columns must list exactly {GLOVE_N_SENSORS} columns "
            f"(in GLOVE_SENSORS order: {', '.join(GLOVE_SENSORS)}); got {cols!r}.",
        )
        all_names = all(isinstance(c, str) and c.strip() for c in cols)
        all_ints = all(isinstance(c, int) and not isinstance(c, bool) and c >= 0 for c in cols)
        _fail(
            all_names or all_ints,
            f"GloveCsvOptions.sensor_columns must be all column names or all 0-based column "
            f"positions (int >= 0), not a mix; got {cols!r}.",
        )
        _fail(
            len(set(cols)) == len(cols),
            f"GloveCsvOptions.sensor_columns lists a column twice: {cols!r}.",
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
            _fail(
                positive(getattr(self, name)),
                f"GloveCsvOptions.{name} must be a positive number; got {getattr(self, name)!r}.",
            )
        for name in ("rate_hz", "max_gap_s"):
            value = getattr(self, name)
            _fail(
                value is None or positive(value),
                f"GloveCsvOptions.{name} must be a positive number or None; got {value!r}.",
            )
        rr = self.raw_range
        if rr is not None:
            ok = (
                isinstance(rr, tuple)
                and len(rr) == 2
                and all(isinstance(v, int | float) and math.isfinite(v) for v in rr)
                and rr[0] < rr[1]
            )
            _fail(
                ok,
                f"GloveCsvOptions.raw_range must be (lo, hi) with lo < hi, e.g. (0, 4095); got "
                f"{rr!r}. Use None when values are already 0..1.",
            )

    def _compile_pattern(self) -> None:
        if self.filename_pattern is None:
            _fail(
                self.label_from != "filename",
                "GloveCsvOptions.label_from='filename' needs a filename_pattern with a "
                "(?P<grasp_type>...) group.",
            )
            return
        try:
            regex = re.compile(self.filename_pattern)
        except re.error as exc:
            raise ValueError(
                f"GloveCsvOptions.filename_pattern {self.filename_pattern!r} is not a valid "
                f"regular expression: {exc}."
            ) from None
        unknown = set(regex.groupindex) - _PATTERN_GROUPS
        _fail(
            not unknown,
            f"GloveCsvOptions.filename_pattern has unknown named groups {sorted(unknown)}; "
            f"allowed groups are {sorted(_PATTERN_GROUPS)}.",
        )
        _fail(
            self.label_from != "filename" or "grasp_type" in regex.groupindex,
            "GloveCsvOptions.label_from='filename' needs a (?P<grasp_type>...) group in "
            f"filename_pattern; got {self.filename_pattern!r}.",
        )

    def metadata_columns(self) -> tuple[str, ...]:
        """Names of the configured non-sensor columns (time, label, subject, object, trial)."""
        names = (
            self.time_column,
            self.label_column,
            self.subject_column,
            self.object_column,
            self.trial_column,
        )
        return tuple(n for n in names if n is not None)


@dataclass(frozen=True)
class GloveImportResult:
    """Outcome of :func:`import_glove_csv`.

    Attributes
    ----------
    table : pyarrow.Table
        The imported trajectories, schema exactly GLOVE_TRAJECTORIES.
    imported : list of pathlib.Path
        Files imported, in read order.
    skipped : list of (pathlib.Path, str)
        Files skipped and why (the reason starts with the file's relative path).
    """

    table: pa.Table
    imported: list[Path]
    skipped: list[tuple[Path, str]]


# --------------------------------------------------------------------------------------------
# One file
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class _Recording:
    """A parsed file before trial numbers are assigned."""

    trajectory_id: str
    subject: str
    object: str
    grasp_type: str
    trial: int | None
    time_s: np.ndarray
    sensors: np.ndarray


def _read_csv(path: Path, options: GloveCsvOptions) -> pd.DataFrame:
    try:
        frame = pd.read_csv(path, sep=options.delimiter, skipinitialspace=True)
    except pd.errors.EmptyDataError:
        raise _FileProblem("is empty (no header and no rows)") from None
    except pd.errors.ParserError as exc:
        first = str(exc).strip().splitlines()[-1] if str(exc).strip() else "parse error"
        raise _FileProblem(
            f"is not a well-formed CSV ({first}); every row must have as many fields as the header"
        ) from None
    except UnicodeDecodeError:
        raise _FileProblem("is not a text CSV file (it cannot be decoded as UTF-8)") from None
    except OSError as exc:
        raise _FileProblem(f"cannot be read ({exc.strerror or exc})") from None
    frame.columns = [str(c).strip() for c in frame.columns]
    if len(frame) == 0:
        raise _FileProblem("has a header but no data rows")
    return frame


def _require_column(frame: pd.DataFrame, name: str, option: str) -> pd.Series:
    if name not in frame.columns:
        raise _FileProblem(
            f"has no column {name!r} (set as {option}); its columns are {list(frame.columns)}"
        )
    return frame[name]


def _resolve_sensor_columns(frame: pd.DataFrame, options: GloveCsvOptions) -> list[str]:
    columns = list(frame.columns)
    wanted = options.sensor_columns
    if wanted is None:
        metadata = set(options.metadata_columns())
        candidates = [c for c in columns if c not in metadata]
        if sorted(candidates) == sorted(GLOVE_SENSORS):
            return list(GLOVE_SENSORS)
        if len(candidates) != GLOVE_N_SENSORS:
            raise _FileProblem(
                f"has {len(candidates)} sensor columns {candidates} after removing the metadata "
                f"columns; expected {GLOVE_N_SENSORS} (GLOVE_SENSORS). Choose them with "
                "sensor_columns, or declare extra columns as time/subject/object/trial columns"
            )
        return candidates
    if isinstance(wanted[0], str):
        missing = [c for c in wanted if c not in columns]
        if missing:
            raise _FileProblem(
                f"has no sensor columns {missing} (from sensor_columns); its columns are {columns}"
            )
        return list(wanted)
    too_big = [i for i in wanted if i >= len(columns)]
    if too_big:
        raise _FileProblem(
            f"has {len(columns)} columns, so sensor_columns positions {too_big} do not exist "
            "(positions are 0-based over all columns)"
        )
    return [columns[i] for i in wanted]


def _numeric_column(series: pd.Series, what: str) -> np.ndarray:
    """Float values of a column; a missing, non-numeric or infinite cell is a _FileProblem."""
    numbers = pd.to_numeric(series, errors="coerce")
    values = numbers.to_numpy(dtype=float, na_value=np.nan)
    missing = series.isna().to_numpy()
    if missing.any():
        row = int(np.flatnonzero(missing)[0]) + 1
        raise _FileProblem(f"has a missing value (empty or NaN) in {what} at data row {row}")
    bad = ~np.isfinite(values)
    if bad.any():
        row = int(np.flatnonzero(bad)[0]) + 1
        raise _FileProblem(
            f"has a non-numeric or infinite value {series.iloc[row - 1]!r} in {what} at data "
            f"row {row}"
        )
    return values


def _sensor_values(frame: pd.DataFrame, names: list[str], options: GloveCsvOptions) -> np.ndarray:
    """Sensor readings normalised to 0..1, shape (n, 14), GLOVE_SENSORS order."""
    lo, hi = options.raw_range if options.raw_range is not None else (0.0, 1.0)
    columns = []
    for sensor, name in zip(GLOVE_SENSORS, names, strict=True):
        what = f"column {name!r}" + (f" (read as {sensor})" if name != sensor else "")
        values = _numeric_column(frame[name], what)
        outside = (values < lo) | (values > hi)
        if outside.any():
            row = int(np.flatnonzero(outside)[0]) + 1
            raise _FileProblem(
                f"has value {values[row - 1]:g} in {what} at data row {row}, "
                f"outside raw_range ({lo:g}, {hi:g}); check raw_range (None means 0..1) and "
                "sensor_columns"
            )
        columns.append((values - lo) / (hi - lo))
    return np.column_stack(columns)


def _time_stamps(frame: pd.DataFrame, options: GloveCsvOptions) -> np.ndarray:
    """Sample times in s from the first sample, shape (n,), strictly increasing."""
    n = len(frame)
    if options.time_column is None:
        return np.arange(n) / options.input_rate_hz
    raw = _require_column(frame, options.time_column, "time_column")
    t = _numeric_column(raw, f"time column {options.time_column!r}") * options.time_scale_s
    steps = np.diff(t)
    if (steps <= 0).any():
        row = int(np.flatnonzero(steps <= 0)[0]) + 2
        raise _FileProblem(
            f"has time {t[row - 1]:g} s at data row {row} not after {t[row - 2]:g} s at row "
            f"{row - 1}: time column {options.time_column!r} must be strictly increasing; sort "
            "the rows or drop duplicated frames"
        )
    if options.max_gap_s is not None and (steps > options.max_gap_s).any():
        row = int(np.flatnonzero(steps > options.max_gap_s)[0]) + 2
        raise _FileProblem(
            f"has a gap of {steps[row - 2]:g} s before data row {row}, longer than "
            f"max_gap_s={options.max_gap_s:g}; raise max_gap_s (None interpolates over any gap)"
        )
    return t - t[0]


def _resample(
    time_s: np.ndarray, sensors: np.ndarray, rate_hz: float | None
) -> tuple[np.ndarray, np.ndarray]:
    """Linear interpolation of (n, 14) readings onto ``k / rate_hz``, k = 0 .. last sample."""
    if rate_hz is None:
        return time_s, sensors
    n_out = int(math.floor(time_s[-1] * rate_hz + 1e-9)) + 1
    if n_out < 2:
        raise _FileProblem(
            f"spans {time_s[-1]:g} s, less than one frame at rate_hz={rate_hz:g}; a trajectory "
            "needs at least 2 frames"
        )
    grid = np.arange(n_out) / rate_hz
    columns = [np.interp(grid, time_s, sensors[:, j]) for j in range(sensors.shape[1])]
    return grid, np.column_stack(columns)


def _constant_text(frame: pd.DataFrame, name: str, option: str) -> str:
    values = _require_column(frame, name, option)
    if values.isna().any():
        row = int(np.flatnonzero(values.isna().to_numpy())[0]) + 1
        raise _FileProblem(f"has an empty {option} {name!r} at data row {row}")
    distinct = sorted({str(v).strip() for v in values})
    if len(distinct) != 1:
        raise _FileProblem(
            f"has {len(distinct)} different values in {option} {name!r} ({', '.join(distinct[:5])}"
            "); one file must hold one recording"
        )
    return distinct[0]


def _pattern_groups(name: str, options: GloveCsvOptions) -> dict[str, str]:
    if options.filename_pattern is None:
        return {}
    match = re.fullmatch(options.filename_pattern, name)  # re caches the compiled pattern
    if match is None:
        raise _FileProblem(
            f"has a file name {name!r} that does not match filename_pattern "
            f"'{options.filename_pattern}' (the pattern must match the whole file name)"
        )
    return {k: v for k, v in match.groupdict().items() if v is not None}


def _grasp_type(
    frame: pd.DataFrame, rel: Path, groups: dict[str, str], options: GloveCsvOptions
) -> str:
    if options.label_from == "folder":
        if rel.parent == Path("."):
            raise _FileProblem(
                "is not inside a grasp-type sub-folder; label_from='folder' expects "
                "DIR/<grasp_type>/<file>.csv"
            )
        label, source = rel.parent.name.strip(), "folder name"
    elif options.label_from == "column":
        label, source = _constant_text(frame, options.label_column, "label_column"), "column"
    else:
        label, source = groups.get("grasp_type", "").strip(), "file name"
    if label not in options.allowed_grasp_types:
        close = difflib.get_close_matches(label, options.allowed_grasp_types, n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise _FileProblem(
            f"has grasp type {label!r} (from its {source}), which is not an allowed grasp type; "
            f"{hint}allowed: {', '.join(options.allowed_grasp_types)}"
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
        raise _FileProblem(f"has trial {text!r}; a trial must be an integer 0..{_INT16_MAX}")
    return int(value)


def _parse_file(path: Path, rel: Path, options: GloveCsvOptions) -> _Recording:
    frame = _read_csv(path, options)
    groups = _pattern_groups(path.name, options)
    grasp_type = _grasp_type(frame, rel, groups, options)
    subject = (
        _constant_text(frame, options.subject_column, "subject_column")
        if options.subject_column is not None
        else groups.get("subject", options.default_subject)
    )
    obj = (
        _constant_text(frame, options.object_column, "object_column")
        if options.object_column is not None
        else groups.get("object", options.default_object)
    )
    trial = _trial(frame, groups, options)
    names = _resolve_sensor_columns(frame, options)
    if len(frame) < 2:
        raise _FileProblem(f"has {len(frame)} frame; a trajectory needs at least 2 frames")
    sensors = _sensor_values(frame, names, options)
    time_s, sensors = _resample(_time_stamps(frame, options), sensors, options.rate_hz)
    return _Recording(
        trajectory_id=rel.with_suffix("").as_posix(),
        subject=subject,
        object=obj,
        grasp_type=grasp_type,
        trial=trial,
        time_s=time_s,
        sensors=np.clip(sensors, 0.0, 1.0).astype(np.float32),
    )


# --------------------------------------------------------------------------------------------
# The folder
# --------------------------------------------------------------------------------------------


def _assign_trials(recordings: Sequence[_Recording]) -> list[GloveTrajectory]:
    """Number recordings without a trial 1, 2, ... per (subject, object, grasp type), in read
    order, skipping numbers that recordings of the same key already carry."""
    used: dict[tuple[str, str, str], set[int]] = {}
    for rec in recordings:
        if rec.trial is not None:
            used.setdefault((rec.subject, rec.object, rec.grasp_type), set()).add(rec.trial)
    out = []
    for rec in recordings:
        trial = rec.trial
        if trial is None:
            taken = used.setdefault((rec.subject, rec.object, rec.grasp_type), set())
            trial = next(k for k in range(1, _INT16_MAX + 1) if k not in taken)
            taken.add(trial)
        out.append(
            GloveTrajectory(
                rec.trajectory_id, rec.subject, rec.object, rec.grasp_type, trial, rec.time_s,
                rec.sensors,
            )
        )  # fmt: skip
    return out


def import_glove_csv(directory: str | Path, options: GloveCsvOptions) -> GloveImportResult:
    """Import every CSV recording under ``directory``.

    Parameters
    ----------
    directory : str or pathlib.Path
        Folder searched with ``options.file_glob`` (default: all ``*.csv`` files at any depth).
    options : GloveCsvOptions
        Layout of the files (label source, columns, ranges, rates, error handling).

    Returns
    -------
    GloveImportResult
        ``table`` (schema GLOVE_TRAJECTORIES, sorted by trajectory_id then frame, time in s,
        sensors 0..1), ``imported`` file paths and ``skipped`` (path, reason) pairs. The
        trajectory id is the file's path relative to ``directory`` without its suffix, e.g.
        "small_wrap/s01_screwdriver_t01".

    Raises
    ------
    GloveImportError
        The folder does not exist or holds no matching file; no file imported; a bad file with
        ``on_error="reject"`` (the message names the file and the reason).
    """
    if not isinstance(options, GloveCsvOptions):
        raise TypeError(
            f"import_glove_csv expects GloveCsvOptions; got {type(options).__name__}. Build one "
            "with GloveCsvOptions(...)."
        )
    root = Path(directory)
    if not root.is_dir():
        raise GloveImportError(
            f"glove CSV folder {str(root)!r} does not exist or is not a folder; pass the folder "
            "that holds the recordings."
        )
    paths = sorted(
        (p for p in root.glob(options.file_glob) if p.is_file()),
        key=lambda p: p.relative_to(root).as_posix(),
    )
    if not paths:
        raise GloveImportError(
            f"no files matching {options.file_glob!r} under {str(root)!r}; check the folder or "
            "set file_glob."
        )
    recordings: list[_Recording] = []
    imported: list[Path] = []
    skipped: list[tuple[Path, str]] = []
    for path in paths:
        rel = path.relative_to(root)
        try:
            recordings.append(_parse_file(path, rel, options))
        except _FileProblem as problem:
            reason = f"{rel.as_posix()}: {problem}"
            if options.on_error == "reject":
                raise GloveImportError(
                    f"glove CSV {str(path)!r} {problem}. Fix or remove the file, or import with "
                    "on_error='skip' to skip bad files.",
                    path=path,
                    reason=reason,
                ) from None
            skipped.append((path, reason))
            continue
        imported.append(path)
    if not recordings:
        first = skipped[0][1] if skipped else "none"
        raise GloveImportError(
            f"no glove CSV under {str(root)!r} could be imported: all {len(paths)} files were "
            f"skipped (first: {first}). Check the GloveCsvOptions against the files."
        )
    ids = [rec.trajectory_id for rec in recordings]
    if len(set(ids)) != len(ids):
        dup = sorted({i for i in ids if ids.count(i) > 1})
        raise GloveImportError(
            f"files under {str(root)!r} give duplicate trajectory ids {dup} (the same path with "
            "different suffixes); rename them or narrow file_glob."
        )
    return GloveImportResult(trajectories_to_table(_assign_trials(recordings)), imported, skipped)
