"""Export a survey's database as a ``survey_responses`` version: ``taskgrasp survey export``.

    taskgrasp survey export survey_comparison@1.0.0 --db sqlite:///survey.db

The responses of one survey version (one row per participant x page x grasp shown) are joined
with the survey's key (the planner of each grasp id, which the database never held) and
published as the next ``survey_responses@1.0.N`` (or ``--name``). The provenance says whether
the rows come from people (``recorded``) or from scripted raters (``synthetic``), and from
which database (its URL without a password).
"""

from __future__ import annotations

import pyarrow as pa

from taskgrasp import paths
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.schemas import SURVEY_RESPONSES

from .build import SURVEY_VERSION, load_key
from .db import public_url, response_rows

__all__ = ["SOURCES", "export_responses"]

#: Where survey responses come from: people, or scripted raters (labelled SYNTHETIC).
SOURCES = ("recorded", "synthetic")


def export_responses(
    store,
    database_url: str,
    survey: str,
    *,
    name: str = "survey_responses",
    source: str = "recorded",
    note: str | None = None,
):
    """Publish the responses to ``survey`` held in ``database_url`` as the next ``name@1.0.N``.

    Parameters
    ----------
    store : DatasetStore
    database_url : str
        SQLAlchemy URL of the survey database (``sqlite:///survey.db``, ``postgresql://...``).
    survey : str
        The ``survey_items`` version served (``name`` = newest); its ``_key`` gives planners.
    name : str
        Dataset name of the export.
    source : {"recorded", "synthetic"}
        ``recorded`` for people's answers, ``synthetic`` for scripted raters.
    note : str, optional
        Free text kept in the provenance (e.g. how the scripted raters chose).

    Returns
    -------
    Manifest
    """
    if source not in SOURCES:
        raise ValueError(f"source must be one of {', '.join(SOURCES)}, got {source!r}")
    ref = store.resolve(survey)
    manifest = store.manifest(ref)
    if manifest.kind != "survey_items":
        raise ValueError(f"{ref} is a {manifest.kind} dataset; give the survey_items version "
                         "that was served (taskgrasp datasets list)")  # fmt: skip
    key = load_key(store, str(ref))
    rows = response_rows(database_url, str(ref))
    if not rows:
        raise ValueError(
            f"{public_url(database_url)} holds no responses to {ref}; check --db and the "
            "survey version the server was started with"
        )
    unknown = sorted({r["grasp_id"] for r in rows} - set(key))
    if unknown:
        raise ValueError(
            f"{len(unknown)} grasp ids in the database are not in the key of {ref} (e.g. "
            f"{unknown[0]}); the database belongs to another survey"
        )
    table = pa.Table.from_pylist(
        [{**r, "planner": key[r["grasp_id"]]["planner"]} for r in rows], SURVEY_RESPONSES
    )
    participants = sorted({r["participant"] for r in rows})
    provenance = Provenance(
        generator="taskgrasp.survey.export",
        source=source,
        config={"survey": str(ref), "database": public_url(database_url),
                "participants": len(participants), "rows": len(rows), "note": note},
        seed=None,
        code_commit=paths.code_commit(),
        licence="MIT",
    )  # fmt: skip
    label = "SYNTHETIC (scripted raters, not people)" if source == "synthetic" else "recorded"
    card = (f"# {name}\n\nResponses to the preference survey {ref}: {label}; "
            f"{len(participants)} participants, {len(rows)} rows (participant x page x grasp).\n"
            + (f"\n{note}\n" if note else ""))  # fmt: skip
    return store.write_next(name, SURVEY_VERSION, table, kind="survey_responses",
                            provenance=provenance, card=card)  # fmt: skip
