"""The survey web application (Flask, server-side templates, no JavaScript build).

Routes (``k`` is the 1-based index of a page in the participant's own random order)::

    GET  /                      consent and instructions; a participant with a session is
                                sent on to their first page not yet submitted (or /thanks)
    POST /start                 fields ``csrf_token``, ``consent=yes`` (required): creates
                                the participant, its page order and grasp positions
    GET  /page/<k>              the page: object and hand, its grasps in the participant's
                                positions (still image, 3-D view, checkbox), a comment box;
                                a page past the participant's progress redirects to theirs;
                                a submitted page is shown read-only
    POST /page/<k>              fields ``csrf_token``, ``selected`` (repeated, a grasp id
                                each; none allowed), ``comment`` (optional text)
    GET  /thanks                the end
    GET  /admin/export          the responses as JSON (:func:`taskgrasp.survey.db.rows_from`),
                                with ``Authorization: Bearer <admin_token>`` only
    GET  /img/<grasp_id>.png    a grasp's still image   } to a participant with a session
    GET  /view/<grasp_id>.json  a grasp's 3-D scene     } only (403 otherwise)

Choices, documented here:

* Images and 3-D scenes are served only to a session whose participant exists in this
  survey, so grasp ids and renders cannot be harvested anonymously (403; an unknown id is 404).
* The first GET of a page records when it was shown; a POST of a page that was never shown is
  400 (its ``shown_at`` would be unknown). A submitted page cannot be submitted again: the
  database's ``UNIQUE(participant, page)`` refuses it and the app answers 409.
* A comment's length counts a line break as one character (browsers send CRLF); an empty
  comment is stored as None, any other verbatim.
* Without a ``secret_key`` the app draws a random one, so a restart logs every participant
  out (they would start over as a new participant): pass a persistent key for a real survey.
* CSRF tokens (Flask-WTF) have no time limit (a session may last hours) and the HTTPS
  referrer check is off: the ``Referrer-Policy: no-referrer`` header means browsers send no
  referrer, which that check would refuse. The token and the SameSite=Lax cookie remain.
* Behind HTTPS set ``app.config["SESSION_COOKIE_SECURE"] = True``.
"""

from __future__ import annotations

import hmac
import json
import re
import secrets
from dataclasses import dataclass
from datetime import timedelta

import flask
import pyarrow as pa
import sqlalchemy as sa
import waitress
from flask import abort, redirect, render_template, request, session, url_for
from flask_wtf.csrf import CSRFProtect
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from taskgrasp.data.schemas import SURVEY_ITEMS
from taskgrasp.survey import db

#: Largest request body accepted (bytes); larger is 413.
MAX_CONTENT_LENGTH = 64 * 1024
#: The session key holding the participant id.
SESSION_KEY = "participant"
#: What a grasp id may look like (it becomes part of URLs).
GRASP_ID = re.compile(r"[A-Za-z0-9_-]{1,128}")
#: Headers on every response.
SECURITY_HEADERS = {
    "Content-Security-Policy": "default-src 'self'",
    "X-Content-Type-Options": "nosniff",
    "X-Frame-Options": "DENY",
    "Referrer-Policy": "no-referrer",
}
_EXTENSION = "taskgrasp_survey"


@dataclass(frozen=True)
class _Page:
    name: str
    hand: str
    object: str
    grasp_ids: tuple[str, ...]  # table order: never shown in this order


@dataclass(frozen=True)
class _Survey:
    name: str
    engine: sa.Engine
    pages: dict[str, _Page]
    png: dict[str, bytes]
    view: dict[str, str]
    admin_token: str | None
    max_comment_chars: int


def _read_items(items: pa.Table) -> tuple[dict[str, _Page], dict[str, bytes], dict[str, str]]:
    """Check a ``survey_items`` table and index it by page and grasp id."""
    if not isinstance(items, pa.Table):
        raise ValueError(f"survey items: expected a pyarrow Table, got {type(items).__name__}")
    names = set(items.column_names)
    missing = [f.name for f in SURVEY_ITEMS if f.name not in names]
    extra = sorted(names - set(SURVEY_ITEMS.names))
    if missing or extra:
        raise ValueError(
            f"survey items: expected exactly the survey_items columns {SURVEY_ITEMS.names}; "
            f"missing {missing}, extra {extra} (the planner belongs in survey_key, never here)"
        )
    try:
        items = items.select(SURVEY_ITEMS.names).cast(SURVEY_ITEMS)
    except (pa.ArrowInvalid, pa.ArrowNotImplementedError) as e:
        raise ValueError(f"survey items: columns do not have the survey_items types: {e}") from e
    nulls = [n for n in SURVEY_ITEMS.names if items.column(n).null_count]
    if nulls:
        raise ValueError(f"survey items: null values in {nulls}")
    if items.num_rows == 0:
        raise ValueError("survey items: the table has no rows; build the survey first")
    rows = items.to_pydict()
    pages: dict[str, dict] = {}
    png: dict[str, bytes] = {}
    view: dict[str, str] = {}
    columns = (rows[name] for name in SURVEY_ITEMS.names)  # grasp_id, page, ..., view_json
    for gid, page, hand, obj, still, scene in zip(*columns, strict=True):
        if not GRASP_ID.fullmatch(gid):
            raise ValueError(
                f"survey items: grasp_id {gid!r} is not 1-128 characters of [A-Za-z0-9_-]"
            )
        if gid in png:
            raise ValueError(f"survey items: grasp_id {gid!r} appears twice")
        if page != f"{hand}:{obj}":
            raise ValueError(f"survey items: page {page!r} is not '<hand>:<object>' = {hand}:{obj}")
        pages.setdefault(page, {"hand": hand, "object": obj, "ids": []})["ids"].append(gid)
        png[gid], view[gid] = still, scene
    indexed = {
        name: _Page(name, p["hand"], p["object"], tuple(p["ids"])) for name, p in pages.items()
    }
    return indexed, png, view


def create_app(
    items: pa.Table,
    *,
    survey: str,
    database_url: str,
    admin_token: str | None = None,
    secret_key: bytes | None = None,
    max_comment_chars: int = 2000,
) -> flask.Flask:
    """The survey web application.

    Parameters
    ----------
    items
        A ``survey_items`` table (:data:`taskgrasp.data.schemas.SURVEY_ITEMS`): one row per
        grasp, ``page`` (``<hand>:<object>``) groups them. Extra columns are refused.
    survey
        The survey's name, stored with every participant (one database may hold several).
    database_url
        A SQLAlchemy URL or a SQLite file path (:func:`taskgrasp.survey.db.engine_for`);
        tables are created if missing.
    admin_token
        The bearer token of ``GET /admin/export``; None disables that route (404).
    secret_key
        Signs the session cookie. None draws a random one: a restart then logs every
        participant out; pass a persistent key for a real survey.
    max_comment_chars
        Longest comment accepted per page (longer is 400).

    Returns
    -------
    flask.Flask
        The app; ``app.extensions["taskgrasp_survey"].engine`` is its database engine.

    Raises
    ------
    ValueError
        For items that are not a valid ``survey_items`` table, an empty survey name or admin
        token, or a database that cannot be opened.
    """
    if not survey:
        raise ValueError("create_app: survey must name the survey (e.g. its items version)")
    if admin_token is not None and not admin_token:
        raise ValueError("create_app: admin_token must be None (no export route) or non-empty")
    if max_comment_chars < 0:
        raise ValueError(f"create_app: max_comment_chars must be >= 0, got {max_comment_chars}")
    pages, png, view = _read_items(items)
    app = flask.Flask(__name__)
    app.config.update(
        SECRET_KEY=secret_key if secret_key is not None else secrets.token_bytes(32),
        MAX_CONTENT_LENGTH=MAX_CONTENT_LENGTH,
        SESSION_COOKIE_NAME="survey_session",
        SESSION_COOKIE_HTTPONLY=True,
        SESSION_COOKIE_SAMESITE="Lax",
        PERMANENT_SESSION_LIFETIME=timedelta(days=7),
        WTF_CSRF_TIME_LIMIT=None,
        WTF_CSRF_SSL_STRICT=False,
    )
    CSRFProtect(app)
    app.extensions[_EXTENSION] = _Survey(
        survey, db.engine_for(database_url), pages, png, view, admin_token, max_comment_chars
    )
    app.add_url_rule("/", "index", _index)
    app.add_url_rule("/start", "start", _start, methods=["POST"])
    app.add_url_rule("/page/<int:k>", "page", _page, methods=["GET"])
    app.add_url_rule("/page/<int:k>", "submit", _submit, methods=["POST"])
    app.add_url_rule("/thanks", "thanks", _thanks)
    app.add_url_rule("/admin/export", "export", _export)
    app.add_url_rule("/img/<grasp_id>.png", "image", _image)
    app.add_url_rule("/view/<grasp_id>.json", "view", _view)
    app.after_request(_headers)
    for code in (400, 403, 404, 405, 409, 413):
        app.register_error_handler(code, _error)
    return app


def serve(app: flask.Flask, host: str = "127.0.0.1", port: int = 8000, threads: int = 4) -> None:
    """Serve the app with waitress until interrupted, printing its URL first."""
    shown = f"[{host}]" if ":" in host else host
    print(f"survey at http://{shown}:{port}/ (Ctrl-C stops it)", flush=True)
    waitress.serve(app, host=host, port=port, threads=threads)


# -- helpers ------------------------------------------------------------------------------------


def _state() -> _Survey:
    return flask.current_app.extensions[_EXTENSION]


def _participant(s: Session) -> db.Participant | None:
    """The session's participant of this survey (a stale or foreign id is dropped)."""
    pid = session.get(SESSION_KEY)
    if not isinstance(pid, str):
        return None
    p = s.get(db.Participant, pid)
    if p is None or p.survey != _state().name:
        session.pop(SESSION_KEY, None)
        return None
    st = _state()
    positions = p.positions()
    if set(p.pages()) != set(st.pages) or any(
        sorted(positions[name]) != sorted(page.grasp_ids) for name, page in st.pages.items()
    ):
        abort(409, "This survey's grasps changed after you started it; please tell the researcher.")
    return p


def _submitted(s: Session, p: db.Participant) -> dict[str, db.PageSubmission]:
    found = s.scalars(sa.select(db.PageSubmission).where(db.PageSubmission.participant == p.id))
    return {sub.page: sub for sub in found}


def _current(p: db.Participant, submitted) -> int | None:
    """The 1-based index of the participant's first page not submitted (None when done)."""
    for k, page in enumerate(p.pages(), start=1):
        if page not in submitted:
            return k
    return None


def _resume(p: db.Participant, submitted) -> str:
    k = _current(p, submitted)
    return url_for("thanks") if k is None else url_for("page", k=k)


def _headers(response: flask.Response) -> flask.Response:
    response.headers.update(SECURITY_HEADERS)
    if "Cache-Control" not in response.headers:  # pages and exports are never cached
        response.headers["Cache-Control"] = "no-store"
    return response


_TITLES = {
    400: "Bad request",
    403: "Forbidden",
    404: "Not found",
    405: "Method not allowed",
    409: "Already submitted",
    413: "Request too large",
}


def _error(e):
    code = getattr(e, "code", 500)
    body = render_template(
        "error.html",
        title=_TITLES.get(code, "Error"),
        message=getattr(e, "description", ""),
        next_url=None,
    )
    return body, code


def _conflict(message: str, next_url: str):
    body = render_template("error.html", title=_TITLES[409], message=message, next_url=next_url)
    return body, 409


# -- views --------------------------------------------------------------------------------------


def _index():
    st = _state()
    with Session(st.engine) as s:
        p = _participant(s)
        if p is not None:
            return redirect(_resume(p, _submitted(s, p)))
    return render_template("index.html", n_pages=len(st.pages), error=None)


def _start():
    st = _state()
    with Session(st.engine) as s:
        p = _participant(s)
        if p is not None:
            return redirect(_resume(p, _submitted(s, p)), code=303)
        if request.form.get("consent") != "yes":
            body = render_template(
                "index.html",
                n_pages=len(st.pages),
                error="Please tick the consent box to take part.",
            )
            return body, 400
        rng = secrets.SystemRandom()
        order = list(st.pages)
        rng.shuffle(order)
        positions = {
            name: rng.sample(page.grasp_ids, len(page.grasp_ids)) for name, page in st.pages.items()
        }
        now = db.utcnow()
        p = db.Participant(
            id=db.new_participant_id(),
            survey=st.name,
            created_at=now,
            consented_at=now,
            finished_at=None,
            page_order=json.dumps(order),
            grasp_order=json.dumps(positions),
        )
        s.add(p)
        s.commit()
        session[SESSION_KEY] = p.id
        session.permanent = True
        return redirect(url_for("page", k=1), code=303)


def _grasps(p: db.Participant, page: str, chosen: set[str]) -> list[dict]:
    return [
        {
            "id": gid,
            "img": url_for("image", grasp_id=gid),
            "view": url_for("view", grasp_id=gid),
            "selected": gid in chosen,
        }
        for gid in p.positions()[page]
    ]


def _page(k: int):
    st = _state()
    with Session(st.engine) as s:
        p = _participant(s)
        if p is None:
            return redirect(url_for("index"))
        order = p.pages()
        if not 1 <= k <= len(order):
            abort(404, f"There is no page {k}; this survey has {len(order)} pages.")
        page = st.pages[order[k - 1]]
        submitted = _submitted(s, p)
        context = dict(k=k, n=len(order), hand=page.hand, object=page.object)
        if page.name in submitted:  # read-only: what was recorded
            chosen = set(
                s.scalars(
                    sa.select(db.Response.grasp_id).where(
                        db.Response.participant == p.id,
                        db.Response.page == page.name,
                        db.Response.selected,
                    )
                )
            )
            return render_template(
                "page.html",
                **context,
                grasps=_grasps(p, page.name, chosen),
                readonly=True,
                comment=submitted[page.name].comment or "",
                next_url=_resume(p, submitted),
                max_comment=st.max_comment_chars,
            )
        if k != _current(p, submitted):
            return redirect(_resume(p, submitted))
        if s.get(db.PageView, (p.id, page.name)) is None:
            s.add(db.PageView(participant=p.id, page=page.name, shown_at=db.utcnow()))
            try:
                s.commit()
            except IntegrityError:  # a concurrent request recorded it first
                s.rollback()
        return render_template(
            "page.html",
            **context,
            grasps=_grasps(p, page.name, set()),
            readonly=False,
            comment="",
            next_url=None,
            max_comment=st.max_comment_chars,
        )


def _submit(k: int):
    st = _state()
    with Session(st.engine) as s:
        p = _participant(s)
        if p is None:
            return redirect(url_for("index"), code=303)
        order = p.pages()
        if not 1 <= k <= len(order):
            abort(404, f"There is no page {k}; this survey has {len(order)} pages.")
        page = st.pages[order[k - 1]]
        ids = p.positions()[page.name]
        selected = request.form.getlist("selected")
        unknown = sorted(set(selected) - set(ids))
        if unknown:
            abort(400, f"The selection names grasps that are not on page {k}.")
        comment = request.form.get("comment", "")
        if len(comment.replace("\r\n", "\n")) > st.max_comment_chars:
            abort(400, f"The comment is longer than {st.max_comment_chars} characters.")
        if s.get(db.PageView, (p.id, page.name)) is None:
            if page.name in _submitted(s, p):  # submitted by other means: still a repeat
                return _conflict(f"Page {k} was already submitted.", _resume(p, _submitted(s, p)))
            abort(400, f"Page {k} was not shown yet; open it before submitting it.")
        now = db.utcnow()
        s.add(
            db.PageSubmission(
                participant=p.id, page=page.name, submitted_at=now, comment=comment or None
            )
        )
        chosen = set(selected)
        for position, gid in enumerate(ids):
            s.add(
                db.Response(
                    participant=p.id,
                    page=page.name,
                    hand=page.hand,
                    object=page.object,
                    grasp_id=gid,
                    position=position,
                    n_positions=len(ids),
                    selected=gid in chosen,
                    submitted_at=now,
                )
            )
        if k == len(order):
            p.finished_at = now
        try:
            s.commit()
        except IntegrityError:  # UNIQUE(participant, page): the page was submitted before
            s.rollback()
            return _conflict(
                f"Page {k} was already submitted; your first answers are kept.",
                _resume(p, _submitted(s, p)),
            )
        return redirect(url_for("page", k=k + 1) if k < len(order) else url_for("thanks"), 303)


def _thanks():
    st = _state()
    with Session(st.engine) as s:
        p = _participant(s)
        if p is None:
            return redirect(url_for("index"))
        if p.finished_at is None:
            return redirect(_resume(p, _submitted(s, p)))
    return render_template("thanks.html")


def _export():
    st = _state()
    if st.admin_token is None:
        abort(404)
    header = request.headers.get("Authorization", "")
    scheme, _, token = header.partition(" ")
    if scheme.lower() != "bearer" or not token:
        response = flask.Response("Authorization: Bearer <token> required\n", 401)
        response.headers["WWW-Authenticate"] = 'Bearer realm="survey export"'
        return response
    if not hmac.compare_digest(token.strip().encode(), st.admin_token.encode()):
        abort(403, "Wrong export token.")
    return flask.jsonify(db.rows_from(st.engine, st.name))


def _asset(grasp_id: str, table: dict, mimetype: str):
    st = _state()
    with Session(st.engine) as s:
        if _participant(s) is None:
            abort(403, "Images are shown to survey participants only.")
    if grasp_id not in table:
        abort(404)
    response = flask.Response(table[grasp_id], mimetype=mimetype)
    response.headers["Cache-Control"] = "private, max-age=3600"
    return response


def _image(grasp_id: str):
    return _asset(grasp_id, _state().png, "image/png")


def _view(grasp_id: str):
    return _asset(grasp_id, _state().view, "application/json")
