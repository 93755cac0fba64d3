"""The survey database: participants, the pages they were shown and the grasps they selected.

Tables (SQLAlchemy 2 ORM; any SQLAlchemy URL, a SQLite file by default):

``participants``
    ``id`` (``secrets.token_urlsafe(16)``, never sequential), the ``survey`` it belongs to,
    ``created_at``, ``consented_at``, ``finished_at`` (None until the last page is submitted),
    ``page_order`` (JSON list of the pages ``<hand>:<object>`` in the order shown to the
    participant) and ``grasp_order`` (JSON object: page -> its grasp ids in display position
    order, left to right).
``page_views``
    The first time each page was shown to a participant (primary key participant x page).
``page_submissions``
    When a page was submitted and the participant's comment; ``UNIQUE(participant, page)``, so
    the database refuses a second submission of a page.
``responses``
    One row per participant x page x grasp of a submitted page: its 0-based ``position`` of
    ``n_positions`` and whether it was ``selected``; ``UNIQUE(participant, page, grasp_id)``.

Times are stored as naive UTC (:class:`UTCDateTime`) and read back as aware UTC datetimes;
:func:`response_rows` renders them as ISO 8601 strings.
"""

from __future__ import annotations

import json
import secrets
from datetime import UTC, datetime
from pathlib import Path

import sqlalchemy as sa
from sqlalchemy.engine import Engine, make_url
from sqlalchemy.exc import ArgumentError, NoSuchModuleError
from sqlalchemy.orm import DeclarativeBase, Mapped, Session, mapped_column
from sqlalchemy.types import TypeDecorator

#: The keys of each :func:`response_rows` dict: the ``survey_responses`` columns but ``planner``
#: (joined from the survey key at export).
RESPONSE_KEYS = (
    "survey",
    "participant",
    "page",
    "hand",
    "object",
    "grasp_id",
    "position",
    "n_positions",
    "selected",
    "shown_at",
    "submitted_at",
    "comment",
)


def utcnow() -> datetime:
    """The current time, timezone-aware UTC."""
    return datetime.now(UTC)


def new_participant_id() -> str:
    """A random participant id: 16 random bytes, URL-safe base64 (22 characters)."""
    return secrets.token_urlsafe(16)


class UTCDateTime(TypeDecorator):
    """A timezone-aware UTC datetime stored as a naive UTC ``DateTime`` (SQLite keeps no
    zone); refuses naive datetimes on write."""

    impl = sa.DateTime
    cache_ok = True

    def process_bind_param(self, value, dialect):
        if value is None:
            return None
        if value.tzinfo is None:
            raise ValueError(f"expected a timezone-aware datetime, got naive {value!r}")
        return value.astimezone(UTC).replace(tzinfo=None)

    def process_result_value(self, value, dialect):
        return None if value is None else value.replace(tzinfo=UTC)


class Base(DeclarativeBase):
    """The survey tables' declarative base."""


class Participant(Base):
    """One person who consented to a survey, with their page order and grasp positions."""

    __tablename__ = "participants"

    id: Mapped[str] = mapped_column(sa.String(64), primary_key=True)
    survey: Mapped[str] = mapped_column(sa.String(200), index=True)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime())
    consented_at: Mapped[datetime] = mapped_column(UTCDateTime())
    finished_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    page_order: Mapped[str] = mapped_column(sa.Text)
    grasp_order: Mapped[str] = mapped_column(sa.Text)

    def pages(self) -> list[str]:
        """The participant's pages ``<hand>:<object>``, in the order shown (page 1 first)."""
        return json.loads(self.page_order)

    def positions(self) -> dict[str, list[str]]:
        """Page -> its grasp ids in display order (position 0 first, left to right)."""
        return json.loads(self.grasp_order)


class PageView(Base):
    """The first time a page was shown to a participant."""

    __tablename__ = "page_views"

    participant: Mapped[str] = mapped_column(
        sa.ForeignKey("participants.id", ondelete="CASCADE"), primary_key=True
    )
    page: Mapped[str] = mapped_column(sa.String(400), primary_key=True)
    shown_at: Mapped[datetime] = mapped_column(UTCDateTime())


class PageSubmission(Base):
    """A submitted page and its comment; at most one per participant and page."""

    __tablename__ = "page_submissions"
    __table_args__ = (sa.UniqueConstraint("participant", "page", name="uq_submission_page"),)

    id: Mapped[int] = mapped_column(primary_key=True, autoincrement=True)
    participant: Mapped[str] = mapped_column(
        sa.ForeignKey("participants.id", ondelete="CASCADE"), index=True
    )
    page: Mapped[str] = mapped_column(sa.String(400))
    submitted_at: Mapped[datetime] = mapped_column(UTCDateTime())
    comment: Mapped[str | None] = mapped_column(sa.Text, nullable=True)


class Response(Base):
    """One grasp of a submitted page: where it was shown and whether it was selected."""

    __tablename__ = "responses"
    __table_args__ = (
        sa.UniqueConstraint("participant", "page", "grasp_id", name="uq_response_grasp"),
    )

    id: Mapped[int] = mapped_column(primary_key=True, autoincrement=True)
    participant: Mapped[str] = mapped_column(
        sa.ForeignKey("participants.id", ondelete="CASCADE"), index=True
    )
    page: Mapped[str] = mapped_column(sa.String(400))
    hand: Mapped[str] = mapped_column(sa.String(200))
    object: Mapped[str] = mapped_column(sa.String(200))
    grasp_id: Mapped[str] = mapped_column(sa.String(200))
    position: Mapped[int] = mapped_column(sa.Integer)
    n_positions: Mapped[int] = mapped_column(sa.Integer)
    selected: Mapped[bool] = mapped_column(sa.Boolean)
    submitted_at: Mapped[datetime] = mapped_column(UTCDateTime())


def parse_url(database_url: str | Path) -> sa.URL:
    """``database_url`` as a SQLAlchemy URL: a string without ``://`` is a SQLite file path, a
    bare ``postgresql://`` uses pg8000."""
    text = str(database_url)
    if "://" not in text:
        return sa.URL.create("sqlite", database=str(Path(text).expanduser().resolve()))
    try:
        url = make_url(text)
    except ArgumentError as e:
        raise ValueError(
            f"survey database: {text!r} is neither a SQLAlchemy URL (e.g. "
            "sqlite:///survey.db, postgresql://user@host/db) nor a file path"
        ) from e
    if url.drivername == "postgresql":  # pg8000 comes with taskgrasp; SQLAlchemy's default does not
        url = url.set(drivername="postgresql+pg8000")
    return url


def public_url(database_url: str | Path) -> str:
    """The database's URL with its password (if any) masked, for logs and provenance."""
    return parse_url(database_url).render_as_string(hide_password=True)


def engine_for(database_url: str | Path, *, create: bool = True) -> Engine:
    """An engine on the survey database, its tables created if missing.

    Parameters
    ----------
    database_url
        A SQLAlchemy URL (``sqlite:///path.db``, ``postgresql://user@host/db``, ...) or the
        path of a SQLite file. A bare ``postgresql://`` URL uses pg8000 (installed with taskgrasp);
        ``postgresql+psycopg://`` names psycopg 3 instead.
    create
        Create a missing SQLite file (and its folder) and missing tables. Without it a
        SQLite file that does not exist is an error.

    Raises
    ------
    ValueError
        For a URL that cannot be parsed, a database driver that is not installed, or (without
        ``create``) a SQLite file that does not exist.
    """
    url = parse_url(database_url)
    sqlite_file = url.get_backend_name() == "sqlite" and url.database not in (None, "", ":memory:")
    if sqlite_file:
        path = Path(url.database)
        if not create and not path.exists():
            raise ValueError(
                f"survey database: no SQLite file {path}; pass the database the survey app "
                "wrote (the --db URL given to taskgrasp survey serve)"
            )
        path.parent.mkdir(parents=True, exist_ok=True)
    try:
        engine = sa.create_engine(url)
    except (ImportError, NoSuchModuleError) as e:
        if url.get_backend_name() == "postgresql":
            raise ValueError(
                f"survey database {url.render_as_string(hide_password=True)}: the PostgreSQL "
                f"driver is not installed ({e}); use postgresql:// (pg8000, installed with "
                "taskgrasp), or install it (psycopg: `pip install psycopg[binary]`)"
            ) from e
        raise ValueError(
            f"survey database {url.render_as_string(hide_password=True)}: its driver is not "
            f"installed ({e}); install the DBAPI package SQLAlchemy names for "
            f"{url.drivername!r}"
        ) from e
    if url.get_backend_name() == "sqlite":
        sa.event.listen(engine, "connect", _sqlite_foreign_keys)
    if create:
        Base.metadata.create_all(engine)
    return engine


def _sqlite_foreign_keys(dbapi_connection, _record) -> None:
    cursor = dbapi_connection.cursor()
    cursor.execute("PRAGMA foreign_keys=ON")
    cursor.close()


def participant_plan(
    database: Engine | str | Path, participant: str
) -> list[tuple[str, list[str]]]:
    """A participant's pages in the order shown, each with its grasp ids by position.

    Parameters
    ----------
    database
        An engine of :func:`engine_for`, or the database URL / SQLite path given to the app.
    participant
        The participant id (in a test client: ``session["participant"]``).

    Returns
    -------
    list of (page, grasp_ids)
        ``page`` is ``<hand>:<object>``; page 1 first; ``grasp_ids[i]`` was shown at 0-based
        position ``i`` (left to right).

    Raises
    ------
    ValueError
        If there is no such participant.
    """
    engine = database if isinstance(database, Engine) else engine_for(database, create=False)
    try:
        with Session(engine) as session:
            p = session.get(Participant, participant)
            if p is None:
                raise ValueError(f"survey database: no participant {participant!r}")
            positions = p.positions()
            return [(page, positions[page]) for page in p.pages()]
    finally:
        if engine is not database:
            engine.dispose()


def _iso(t: datetime) -> str:
    return t.astimezone(UTC).isoformat()


def rows_from(engine: Engine, survey: str) -> list[dict]:
    """:func:`response_rows` on an open engine."""
    query = (
        sa.select(Response, Participant, PageView.shown_at, PageSubmission)
        .join(Participant, Participant.id == Response.participant)
        .join(
            PageSubmission,
            (PageSubmission.participant == Response.participant)
            & (PageSubmission.page == Response.page),
        )
        .outerjoin(
            PageView,
            (PageView.participant == Response.participant) & (PageView.page == Response.page),
        )
        .where(Participant.survey == survey)
    )
    with Session(engine) as session:
        found = session.execute(query).all()
        keyed = []
        for r, p, shown_at, s in found:
            order = p.pages()
            page_index = order.index(r.page) if r.page in order else len(order)
            keyed.append(
                (
                    (p.created_at, p.id, page_index, r.position),
                    {
                        "survey": p.survey,
                        "participant": p.id,
                        "page": r.page,
                        "hand": r.hand,
                        "object": r.object,
                        "grasp_id": r.grasp_id,
                        "position": r.position,
                        "n_positions": r.n_positions,
                        "selected": bool(r.selected),
                        # a page is viewed before it can be submitted; a missing view (rows
                        # written by other means) falls back to the submission time
                        "shown_at": _iso(shown_at if shown_at is not None else s.submitted_at),
                        "submitted_at": _iso(s.submitted_at),
                        "comment": s.comment,
                    },
                )
            )
    keyed.sort(key=lambda kr: kr[0])
    return [row for _, row in keyed]


def response_rows(database_url: str, survey: str) -> list[dict]:
    """Every recorded response of a survey, finished participants or not.

    Parameters
    ----------
    database_url
        The survey database (SQLAlchemy URL or SQLite file path), as given to the app.
    survey
        The survey's name (participants of other surveys in the same database are left out).

    Returns
    -------
    list of dict
        One per participant x submitted page x grasp on it, with exactly the keys
        :data:`RESPONSE_KEYS` (the ``survey_responses`` columns but ``planner``): ``position``
        0-based of ``n_positions``; ``shown_at`` (first time the page was shown) and
        ``submitted_at`` UTC ISO 8601 strings (``2026-12-24T13:20:57.123456+00:00``);
        ``comment`` the page's comment verbatim or None. Ordered by participant (creation
        time), then page in the participant's order, then position.

    Raises
    ------
    ValueError
        If the database cannot be opened (see :func:`engine_for`; a SQLite file must exist).
    """
    engine = engine_for(database_url, create=False)
    try:
        Base.metadata.create_all(engine)  # an empty database has no responses, not an error
        return rows_from(engine, survey)
    finally:
        engine.dispose()
