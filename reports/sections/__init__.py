"""What the report shows: one section per experiment, naming the artifacts it reads.

Each module ``reports/sections/sNN_<topic>.py`` defines ``SECTIONS``, a tuple of
:class:`Section`; the report shows the modules in name order (NN = the capability's issue).
A section reads the newest finished run of its experiment (a sweep's parent runs are skipped)
and shows the tables, figures and metrics that run logged. Nothing is computed here.
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass


@dataclass(frozen=True)
class Section:
    """One report section.

    Parameters
    ----------
    experiment : str
        MLflow experiment name (= ``experiments/<name>.py``).
    title : str
        Section heading.
    text : str
        What the section shows and how to read it.
    tables : tuple of (artifact path, caption) or (artifact path, caption, columns)
        CSV artifacts, e.g. ``("tables/glove_summary.csv", "...")``; with ``columns`` (a
        tuple of column names) one table per value of those columns.
    figures : tuple of (artifact path, caption)
        PNG artifacts.
    metrics : tuple of (metric key, label)
        Scalar metrics shown in a small table.
    """

    experiment: str
    title: str
    text: str
    tables: tuple[tuple, ...] = ()
    figures: tuple[tuple[str, str], ...] = ()
    metrics: tuple[tuple[str, str], ...] = ()


def all_sections() -> tuple[Section, ...]:
    """The sections of every ``sNN_*`` module, in module-name order."""
    names = sorted(m.name for m in pkgutil.iter_modules(__path__) if m.name[:1] == "s")
    sections: list[Section] = []
    for name in names:
        sections.extend(importlib.import_module(f"{__name__}.{name}").SECTIONS)
    return tuple(sections)
