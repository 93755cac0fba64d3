"""Read one glove text file (CSV, comma-space, whitespace or tab separated) into a DataFrame.

The delimiter is detected per file from its first non-blank line (tab, then ``;``, then
``,`` -- with or without a space after it -- else runs of whitespace) unless one is forced.
A header row that looks like numbers, or a first line that looks like a header in a file read
with ``--no-header``, is refused: no data line is ever taken for a header, and no header for
data.
"""

from __future__ import annotations

import io
import re
from pathlib import Path

import pandas as pd

__all__ = [
    "FileProblem",
    "SKIP_NAMES",
    "SKIP_PREFIX",
    "detect_delimiter",
    "read_fields",
    "sanitise_name",
]

#: Names in ``--columns`` that drop a field.
SKIP_NAMES = frozenset({"_", "-"})

#: Prefix of the name of a dropped field (kept in the frame so positions stay valid).
SKIP_PREFIX = "_skip"

#: ``--delimiter`` aliases.
DELIMITER_ALIASES = {"tab": "\t", "\\t": "\t", "whitespace": r"\s+", "space": r"\s+"}

_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|[+-]?(nan|inf)", re.IGNORECASE)


class FileProblem(Exception):
    """Why one file cannot be imported (the message leaves out the file name).

    Parameters
    ----------
    message : str
        What is wrong, e.g. "has a gap of 0.3 s before data row 12".
    fix : str
        What fixes it, naming the CLI flag, e.g. "raise --max-gap-s".
    scope : {"file", "options"}
        "file": a problem of this file; "options": an option that affects all files is wrong
        for this file (e.g. ``--no-header`` missing).
    """

    def __init__(self, message: str, fix: str = "", scope: str = "file"):
        super().__init__(message)
        self.fix = fix
        self.scope = scope


def sanitise_name(text: str) -> str:
    """A header name as a layout name: lower case, runs of other characters as ``_``.

    ``"Thumb MP"`` -> ``"thumb_mp"``; a name starting with a digit gets the prefix ``ch_``.
    """
    name = re.sub(r"[^a-z0-9]+", "_", str(text).strip().lower()).strip("_")
    if not name:
        return "ch"
    return name if name[0].isalpha() else f"ch_{name}"


def detect_delimiter(line: str) -> str:
    """The field separator of ``line``: ``"\\t"``, ``";"``, ``","`` or ``r"\\s+"``.

    A comma followed by spaces (``", "``) is read as ``","`` with leading spaces skipped.
    """
    for sep in ("\t", ";", ","):
        if sep in line:
            return sep
    return r"\s+"


def _split(line: str, sep: str) -> list[str]:
    parts = re.split(sep, line.strip()) if sep == r"\s+" else line.split(sep)
    return [p.strip() for p in parts]


def _numeric_share(fields: list[str]) -> float:
    return sum(bool(_NUMBER.fullmatch(f)) for f in fields) / max(len(fields), 1)


def _first_line(text: str) -> str:
    for line in text.splitlines():
        if line.strip():
            return line
    raise FileProblem("is empty (no lines)", "remove the file or pass --on-error skip")


def _check_header(first: str, fields: list[str], has_header: bool) -> None:
    share = _numeric_share(fields)
    shown = first.strip()[:60]
    if has_header and share >= 0.5:
        raise FileProblem(
            f"has a first line {shown!r} that looks like numbers, so the file seems to have no "
            "header",
            "import with --no-header --columns NAME,... naming every field of a line (or "
            "--no-header with positions for --sensor-columns and --time-column)",
            scope="options",
        )
    if not has_header and share < 0.5:
        raise FileProblem(
            f"has a first line {shown!r} that looks like a header (mostly not numbers), but "
            "--no-header was given",
            "drop --no-header for files with a header row (--columns may still rename the fields)",
            scope="options",
        )


def read_fields(
    path: Path, has_header: bool, columns: tuple[str, ...] | None, delimiter: str
) -> tuple[pd.DataFrame, str, bool]:
    """All fields of one file, named; the delimiter used; whether a cut-off last line was
    dropped.

    Parameters
    ----------
    path : pathlib.Path
        The file (UTF-8 text, optionally with a byte-order mark). A separator at the end of
        every line (``1, 2, 3,``) does not make an extra field.
    has_header : bool
        Whether the first non-blank line names the fields.
    columns : tuple of str or None
        Names of every field of a line, in order (replacing the header, if any). Fields
        named ``_`` or ``-`` are dropped (named ``_skip<position>``, so positions stay
        valid). None: the header's names (sanitised), or ``col0, col1, ...`` without a header.
    delimiter : str
        ``"auto"`` (detect per file), an alias (``tab``, ``whitespace``) or the separator.

    Returns
    -------
    frame : pandas.DataFrame
        One row per data line (blank lines are not frames), columns named as above.
    delimiter : str
        The separator used (``r"\\s+"`` for whitespace).
    truncated : bool
        The last line had fewer fields than the others (a recording stopped mid-line) and was
        dropped; every other line is complete.

    Raises
    ------
    FileProblem
        Unreadable, empty, ragged, or a header problem.
    """
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        raise FileProblem(
            "is not a text file (it cannot be decoded as UTF-8)",
            "remove it or narrow --file-glob",
        ) from None
    except OSError as exc:
        raise FileProblem(f"cannot be read ({exc.strerror or exc})") from None
    first = _first_line(text)
    sep = (
        detect_delimiter(first)
        if delimiter == "auto"
        else DELIMITER_ALIASES.get(delimiter, delimiter)
    )
    fields = _split(first, sep)
    trailing = len(fields) > 1 and fields[-1] == ""  # a separator at the end of each line
    fields = fields[:-1] if trailing else fields
    _check_header(first, fields, has_header)
    if columns is not None and len(columns) != len(fields):
        raise FileProblem(
            f"has {len(fields)} fields per line ({sep!r} separated) but --columns names "
            f"{len(columns)}",
            "give one --columns name per field (use _ for fields to drop)",
            scope="options",
        )
    try:
        frame = pd.read_csv(
            io.StringIO(text),
            sep=sep,
            header=0 if has_header else None,
            skipinitialspace=True,
            skip_blank_lines=True,
            engine="c" if sep in (",", ";", "\t", r"\s+") else "python",
        )
    except pd.errors.ParserError as exc:
        detail = str(exc).strip().splitlines()[-1] if str(exc).strip() else "parse error"
        raise FileProblem(
            f"has a line with a different number of fields ({detail}); every line must have "
            "as many fields as the first",
            "repair the file, or pass --on-error skip",
        ) from None
    if trailing and frame.shape[1] == len(fields) + 1 and frame.iloc[:, -1].isna().all():
        frame = frame.iloc[:, :-1]
    truncated = len(frame) > 1 and _field_count(_last_line(text), sep) < len(fields)
    if truncated:
        frame = frame.iloc[:-1]
    if len(frame) == 0:
        raise FileProblem("has a header but no data rows", "remove it or pass --on-error skip")
    if columns is not None:
        frame.columns = [
            f"{SKIP_PREFIX}{i}" if c in SKIP_NAMES else c for i, c in enumerate(columns)
        ]
    elif has_header:
        frame.columns = [sanitise_name(c) for c in frame.columns]
    else:
        frame.columns = [f"col{i}" for i in range(frame.shape[1])]
    return frame, sep, truncated


def _last_line(text: str) -> str:
    """The last non-blank line (where a recorder that stopped mid-line leaves fewer fields)."""
    return next((line for line in reversed(text.splitlines()) if line.strip()), "")


def _field_count(line: str, sep: str) -> int:
    fields = _split(line, sep)
    return len(fields) - 1 if len(fields) > 1 and fields[-1] == "" else len(fields)
