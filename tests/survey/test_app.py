"""The survey web application and its database (Flask test client, a temp SQLite file each)."""

from __future__ import annotations

import importlib.util
import json
import re
import secrets
import struct
import zlib
from datetime import UTC, datetime, timedelta

import pyarrow as pa
import pytest
import sqlalchemy as sa
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from taskgrasp.data.schemas import SURVEY_ITEMS, SURVEY_RESPONSES
from taskgrasp.survey import app as survey_app
from taskgrasp.survey import db
from taskgrasp.survey.app import create_app, serve

TOKEN = "admin-token-0123456789abcdef"
SURVEY = "pilot-1.0.0"
HAND = "barrett"
#: page -> its grasp ids in table order (random-looking hex, no planner clues)
GRASPS = {f"{HAND}:mug": ["3f9c1a7e", "b40d22c1"], f"{HAND}:bowl": ["c7e1059d", "0a9be4f3"]}
CLUES = ("graspit", "thumb_refine", "thumb_grid", "planner", "_sa")


def _png(rgb: tuple[int, int, int]) -> bytes:
    """A real 1 x 1 RGB PNG of one colour."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", 1, 1, 8, 2, 0, 0, 0)
    pixels = zlib.compress(b"\x00" + bytes(rgb))
    return (
        b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", pixels) + chunk(b"IEND", b"")
    )


def _view(shift: float) -> str:
    """A tetrahedron scene in the view_json format."""
    v = [[shift, 0, 0], [shift + 0.1, 0, 0], [shift, 0.1, 0], [shift, 0, 0.1]]
    f = [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]
    return json.dumps({"parts": [{"rgb": [0.8, 0.2, 0.2], "v": v, "f": f}]})


def make_items(grasps: dict[str, list[str]] = GRASPS) -> pa.Table:
    rows = []
    for page, ids in grasps.items():
        hand, obj = page.split(":")
        for gid in ids:
            n = len(rows)
            rows.append(
                {
                    "grasp_id": gid,
                    "page": page,
                    "hand": hand,
                    "object": obj,
                    "still_png": _png((10 * n, 200, 30)),
                    "view_json": _view(0.01 * n),
                }
            )
    return pa.Table.from_pylist(rows, schema=SURVEY_ITEMS)


ITEMS = make_items()
PNG = dict(zip(ITEMS["grasp_id"].to_pylist(), ITEMS["still_png"].to_pylist(), strict=True))
VIEW = dict(zip(ITEMS["grasp_id"].to_pylist(), ITEMS["view_json"].to_pylist(), strict=True))


@pytest.fixture
def db_url(tmp_path):
    return f"sqlite:///{tmp_path / 'survey.db'}"


@pytest.fixture
def app(db_url):
    return create_app(
        ITEMS, survey=SURVEY, database_url=db_url, admin_token=TOKEN, secret_key=b"k" * 32
    )


@pytest.fixture
def clock(monkeypatch):
    """db.utcnow returns 2026-01-02 03:04:00 UTC + 1 s per call."""
    base = datetime(2026, 1, 2, 3, 4, 0, tzinfo=UTC)
    calls = []

    def now():
        calls.append(None)
        return base + timedelta(seconds=len(calls))

    monkeypatch.setattr(db, "utcnow", now)
    return lambda n: (base + timedelta(seconds=n)).isoformat()


def csrf(html: str) -> str:
    found = re.findall(r'name="csrf_token" value="([^"]+)"', html)
    assert len(found) == 1, html
    return found[0]


def start(client) -> str:
    """Consent; returns the participant id from the session."""
    r = client.post("/start", data={"csrf_token": csrf(client.get("/").text), "consent": "yes"})
    assert r.status_code == 303 and r.headers["Location"] == "/page/1"
    with client.session_transaction() as s:
        return s["participant"]


def open_page(client, k: int) -> tuple[str, str, list[str]]:
    """GET page k: (html, page '<hand>:<object>', grasp ids in display order)."""
    r = client.get(f"/page/{k}")
    assert r.status_code == 200, r.text
    html = r.text
    obj = re.search(r'<span class="object">([^<]*)</span>', html).group(1)
    hand = re.search(r'<span class="hand">([^<]*)</span>', html).group(1)
    ids = re.findall(r'name="selected" value="([^"]+)"', html)
    return html, f"{hand}:{obj}", ids


def submit(client, k: int, selected, comment: str = "", token: str | None = None):
    html = client.get(f"/page/{k}").text if token is None else None
    data = {"csrf_token": token or csrf(html), "selected": list(selected), "comment": comment}
    return client.post(f"/page/{k}", data=data)


def count(app, table) -> int:
    with Session(app.extensions["taskgrasp_survey"].engine) as s:
        return s.scalar(sa.select(sa.func.count()).select_from(table))


def test_consent_page_states_the_task_and_needs_consent(app):
    client = app.test_client()
    r = client.get("/")
    assert r.status_code == 200 and r.mimetype == "text/html"
    words = ["functionality and the shape", "all</strong> the grasps", "or none", "simulated"]
    words += ["2 pages", 'action="/start"', 'name="consent" value="yes" required']
    for w in words:
        assert w in r.text
    r = client.post("/start", data={"csrf_token": csrf(r.text)})
    assert r.status_code == 400 and "tick the consent box" in r.text
    assert count(app, db.Participant) == 0
    assert client.get("/page/1").headers["Location"] == "/"  # still anonymous
    assert client.get("/thanks").headers["Location"] == "/"


def test_a_participant_walks_through_and_response_rows_are_exact(app, db_url, clock):
    client = app.test_client()
    pid = start(client)
    html1, page1, ids1 = open_page(client, 1)
    assert "Page 1 of 2" in html1 and sorted(ids1) == sorted(GRASPS[page1])
    for gid in ids1:  # each grasp: its still, its 3-D view and its checkbox in one figure
        assert re.search(
            rf'<figure class="grasp">\s*<img src="/img/{gid}.png"[^>]*>\s*'
            rf'<canvas class="viewer" data-src="/view/{gid}.json"[^>]*>.*?'
            rf'name="selected" value="{gid}".*?</figure>',
            html1,
            re.S,
        )
    assert '<textarea id="comment" name="comment"' in html1
    r = client.post(
        "/page/1", data={"csrf_token": csrf(html1), "selected": [ids1[1]], "comment": "the handle"}
    )
    assert r.status_code == 303 and r.headers["Location"] == "/page/2"
    html2, page2, ids2 = open_page(client, 2)
    assert "Page 2 of 2" in html2 and {page1, page2} == set(GRASPS)
    r = client.post("/page/2", data={"csrf_token": csrf(html2)})  # none selected, no comment
    assert r.status_code == 303 and r.headers["Location"] == "/thanks"
    r = client.get("/thanks")
    assert r.status_code == 200 and "Thank you" in r.text

    assert db.participant_plan(db_url, pid) == [(page1, ids1), (page2, ids2)]

    def row(page, ids, position, selected, shown, submitted, comment):
        return {
            "survey": SURVEY,
            "participant": pid,
            "page": page,
            "hand": HAND,
            "object": page.split(":")[1],
            "grasp_id": ids[position],
            "position": position,
            "n_positions": 2,
            "selected": selected,
            "shown_at": clock(shown),
            "submitted_at": clock(submitted),
            "comment": comment,
        }

    expected = [
        row(page1, ids1, 0, False, 2, 3, "the handle"),
        row(page1, ids1, 1, True, 2, 3, "the handle"),
        row(page2, ids2, 0, False, 4, 5, None),
        row(page2, ids2, 1, False, 4, 5, None),
    ]
    rows = db.response_rows(db_url, SURVEY)
    assert rows == expected
    assert [list(r) for r in rows] == [list(db.RESPONSE_KEYS)] * 4
    assert set(db.RESPONSE_KEYS) == set(SURVEY_RESPONSES.names) - {"planner"}
    assert clock(3) == "2026-01-02T03:04:03+00:00"
    assert db.response_rows(db_url, "another-survey") == []
    with Session(app.extensions["taskgrasp_survey"].engine) as s:
        p = s.get(db.Participant, pid)
        assert p.consented_at.isoformat() == clock(1) and p.finished_at.isoformat() == clock(5)


def test_resume_after_reload_and_page_navigation(app, clock):
    client = app.test_client()
    pid = start(client)
    assert client.get("/").headers["Location"] == "/page/1"
    assert client.get("/page/2").headers["Location"] == "/page/1"  # beyond progress
    assert client.get("/thanks").headers["Location"] == "/page/1"
    assert client.get("/page/0").status_code == 404 and client.get("/page/3").status_code == 404
    html, page1, ids1 = open_page(client, 1)
    open_page(client, 1)  # a reload keeps the first shown time
    r = client.post("/start", data={"csrf_token": csrf(html), "consent": "yes"})
    assert r.status_code == 303 and r.headers["Location"] == "/page/1"  # no second participant
    assert count(app, db.Participant) == 1
    assert submit(client, 1, [ids1[0]], "first").headers["Location"] == "/page/2"
    assert client.get("/").headers["Location"] == "/page/2"
    html2, _, ids2 = open_page(client, 2)
    assert open_page(client, 1)[2] == ids1  # a submitted page is shown read-only, same order
    review = client.get("/page/1").text
    assert f'value="{ids1[0]}" checked disabled' in review and "already submitted" in review
    assert 'href="/page/2"' in review and "<button" not in review
    assert submit(client, 2, [], token=csrf(html2)).headers["Location"] == "/thanks"
    assert client.get("/").headers["Location"] == "/thanks"
    assert client.get("/page/2").status_code == 200  # read-only
    page2 = db.participant_plan(app.extensions["taskgrasp_survey"].engine, pid)[1][0]
    with Session(app.extensions["taskgrasp_survey"].engine) as s:
        views = s.scalars(sa.select(db.PageView).where(db.PageView.participant == pid)).all()
        assert {v.page: v.shown_at.isoformat() for v in views} == {page1: clock(2), page2: clock(4)}


def test_double_submission_is_409_and_writes_nothing(app):
    client = app.test_client()
    start(client)
    html, _, ids = open_page(client, 1)
    token = csrf(html)
    assert (
        client.post("/page/1", data={"csrf_token": token, "selected": ids[:1]}).status_code == 303
    )
    before = (count(app, db.Response), count(app, db.PageSubmission))
    assert before == (2, 1)
    r = client.post("/page/1", data={"csrf_token": token, "selected": ids, "comment": "again"})
    assert r.status_code == 409 and "already submitted" in r.text and 'href="/page/2"' in r.text
    assert (count(app, db.Response), count(app, db.PageSubmission)) == before
    assert [
        row["selected"] for row in db.rows_from(app.extensions["taskgrasp_survey"].engine, SURVEY)
    ] == [True, False]


def test_the_database_itself_refuses_a_second_submission(app):
    client = app.test_client()
    pid = start(client)
    engine = app.extensions["taskgrasp_survey"].engine
    now = datetime.now(UTC)
    with Session(engine) as s:
        s.add(db.PageSubmission(participant=pid, page="barrett:mug", submitted_at=now))
        s.commit()
        s.add(db.PageSubmission(participant=pid, page="barrett:mug", submitted_at=now))
        with pytest.raises(IntegrityError):
            s.commit()


def test_a_page_not_yet_shown_cannot_be_submitted(app):
    client = app.test_client()
    token = csrf(client.get("/").text)  # the session's token, read before consenting
    start(client)
    r = client.post("/page/1", data={"csrf_token": token})
    assert r.status_code == 400 and "Page 1 was not shown yet" in r.text
    open_page(client, 1)
    r = client.post("/page/2", data={"csrf_token": token})
    assert r.status_code == 400 and "Page 2 was not shown yet" in r.text
    assert count(app, db.PageSubmission) == 0


def test_selected_outside_the_page_is_400(app):
    client = app.test_client()
    start(client)
    html, page, ids = open_page(client, 1)
    other = next(g for p, gs in GRASPS.items() if p != page for g in gs)
    for bad in ([other], [ids[0], "nonexistent"], [""]):
        r = client.post("/page/1", data={"csrf_token": csrf(html), "selected": bad})
        assert r.status_code == 400 and "not on page 1" in r.text
    assert count(app, db.Response) == 0 and count(app, db.PageSubmission) == 0
    r = client.post("/page/1", data={"csrf_token": csrf(html), "selected": [ids[0], ids[0]]})
    assert r.status_code == 303 and count(app, db.Response) == 2  # a repeat is one selection


def test_comment_length_limit(db_url):
    app = create_app(ITEMS, survey=SURVEY, database_url=db_url, max_comment_chars=10)
    client = app.test_client()
    start(client)
    html = open_page(client, 1)[0]
    assert 'maxlength="10"' in html
    r = client.post("/page/1", data={"csrf_token": csrf(html), "comment": "x" * 11})
    assert r.status_code == 400 and "longer than 10 characters" in r.text
    assert count(app, db.PageSubmission) == 0
    comment = "a\r\nbcdefghi"  # 10 characters once the browser's CRLF counts as one
    assert (
        client.post("/page/1", data={"csrf_token": csrf(html), "comment": comment}).status_code
        == 303
    )
    assert db.rows_from(app.extensions["taskgrasp_survey"].engine, SURVEY)[0]["comment"] == comment


@pytest.mark.parametrize("token", [None, "", "wrong-token", "other-session"])
def test_csrf_missing_or_wrong_is_400(app, token):
    assert app.config.get("WTF_CSRF_ENABLED", True)
    client = app.test_client()
    if token == "other-session":
        token = csrf(app.test_client().get("/").text)
    client.get("/")
    data = {"consent": "yes"} | ({} if token is None else {"csrf_token": token})
    r = client.post("/start", data=data)
    assert r.status_code == 400 and "CSRF" in r.text
    assert count(app, db.Participant) == 0
    start(client)
    html, _, ids = open_page(client, 1)
    data = {"selected": ids} | ({} if token is None else {"csrf_token": token})
    r = client.post("/page/1", data=data)
    assert r.status_code == 400 and "CSRF" in r.text
    assert count(app, db.PageSubmission) == 0


def test_an_oversize_body_is_413(app):
    client = app.test_client()
    start(client)
    html = open_page(client, 1)[0]
    r = client.post("/page/1", data={"csrf_token": csrf(html), "comment": "x" * 70_000})
    assert r.status_code == 413 and "Request too large" in r.text
    r = client.post("/start", data={"csrf_token": csrf(html), "consent": "y" * 70_000})
    assert r.status_code == 413
    assert count(app, db.PageSubmission) == 0


def test_a_comment_with_markup_is_stored_verbatim_and_shown_escaped(app, db_url):
    client = app.test_client()
    start(client)
    comment = '<script>alert("x")</script><b>&'
    html, _, ids = open_page(client, 1)
    assert (
        client.post("/page/1", data={"csrf_token": csrf(html), "comment": comment}).status_code
        == 303
    )
    shown = [client.get(u).text for u in ("/page/1", "/page/2", "/")]
    shown.append(client.post("/page/1", data={"csrf_token": csrf(html), "comment": comment}).text)
    for text in shown:
        assert "<script>alert" not in text and "<b>&" not in text
    assert "&lt;script&gt;alert(&#34;x&#34;)&lt;/script&gt;&lt;b&gt;&amp;</textarea>" in shown[0]
    assert {r["comment"] for r in db.response_rows(db_url, SURVEY)} == {comment}
    r = client.get("/admin/export", headers={"Authorization": f"Bearer {TOKEN}"})
    assert {row["comment"] for row in r.json} == {comment}


def test_participant_ids_are_random(app):
    ids = [start(app.test_client()) for _ in range(12)]
    assert len(set(ids)) == 12
    for a, b in zip(ids, ids[1:], strict=False):
        assert len(a) >= 20 and re.fullmatch(r"[A-Za-z0-9_-]+", a) and not a.isdigit()
        prefix = next((i for i, (x, y) in enumerate(zip(a, b, strict=False)) if x != y), len(a))
        assert prefix < 5  # not sequential: neighbours share no long prefix
    assert sorted(ids) != ids or sorted(ids, reverse=True) != ids


def test_page_order_and_positions_are_random_per_participant(db_url):
    grasps = {f"{HAND}:{o}": [f"{o[0]}{i}f3a9" for i in range(4)] for o in ("cup", "pan", "saw")}
    app = create_app(make_items(grasps), survey=SURVEY, database_url=db_url)
    engine = app.extensions["taskgrasp_survey"].engine
    orders, positions = set(), set()
    for _ in range(25):
        client = app.test_client()
        pid = start(client)
        plan = db.participant_plan(engine, pid)
        assert sorted(p for p, _ in plan) == sorted(grasps)
        html, page, ids = open_page(client, 1)
        assert (page, ids) == plan[0]  # served in the recorded positions
        for p, gids in plan:
            assert sorted(gids) == sorted(grasps[p])
            positions.add(tuple(gids))
        orders.add(tuple(p for p, _ in plan))
    assert len(orders) >= 3 and len(positions) >= 12  # 6 orders, 3 x 24 arrangements possible


def test_security_headers_and_cookie(app):
    client = app.test_client()
    r = client.get("/")
    cookie = r.headers["Set-Cookie"]
    assert (
        cookie.startswith("survey_session=") and "HttpOnly" in cookie and "SameSite=Lax" in cookie
    )
    start(client)
    gid = open_page(client, 1)[2][0]
    urls = [
        "/",
        "/page/1",
        "/page/9",
        f"/img/{gid}.png",
        f"/view/{gid}.json",
        "/thanks",
        "/static/viewer.js",
        "/static/style.css",
        "/nowhere",
        "/admin/export",
    ]
    for url in urls:
        with client.get(url) as r:
            headers = r.headers
        assert headers["Content-Security-Policy"] == "default-src 'self'", url
        assert headers["X-Content-Type-Options"] == "nosniff"
        assert headers["X-Frame-Options"] == "DENY"
        assert headers["Referrer-Policy"] == "no-referrer"
    html = client.get("/page/1").text
    assert "<script>" not in html and " style=" not in html and "onclick" not in html
    assert '<script src="/static/viewer.js" defer></script>' in html
    assert client.get("/page/1").headers["Cache-Control"] == "no-store"


def test_admin_export(app, db_url):
    client = app.test_client()
    start(client)
    submit(client, 1, [])
    url = "/admin/export"
    r = client.get(url)
    assert r.status_code == 401 and r.headers["WWW-Authenticate"].startswith("Bearer")
    assert client.get(url, headers={"Authorization": f"Basic {TOKEN}"}).status_code == 401
    assert client.get(url, headers={"Authorization": "Bearer wrong"}).status_code == 403
    assert client.get(url, headers={"Authorization": f"Bearer {TOKEN}x"}).status_code == 403
    r = app.test_client().get(url, headers={"Authorization": f"Bearer {TOKEN}"})
    assert r.status_code == 200 and r.mimetype == "application/json"
    assert r.json == db.response_rows(db_url, SURVEY) and len(r.json) == 2
    plain = create_app(ITEMS, survey=SURVEY, database_url=db_url)
    r = plain.test_client().get(url, headers={"Authorization": f"Bearer {TOKEN}"})
    assert r.status_code == 404


def test_images_and_views_only_to_participants(app):
    anonymous = app.test_client()
    gid = GRASPS[f"{HAND}:mug"][0]
    assert anonymous.get(f"/img/{gid}.png").status_code == 403
    assert anonymous.get(f"/view/{gid}.json").status_code == 403
    client = app.test_client()
    start(client)
    for g in PNG:
        r = client.get(f"/img/{g}.png")
        assert r.status_code == 200 and r.mimetype == "image/png" and r.data == PNG[g]
        assert r.data.startswith(b"\x89PNG\r\n\x1a\n")
        r = client.get(f"/view/{g}.json")
        assert r.status_code == 200 and r.mimetype == "application/json"
        assert r.data.decode() == VIEW[g] and len(r.json["parts"][0]["f"]) == 4
    assert client.get("/img/ffff0000.png").status_code == 404
    assert client.get("/view/ffff0000.json").status_code == 404


def test_nothing_served_names_a_planner(app):
    client = app.test_client()
    served = [client.get("/").data]
    start(client)
    for k in (1, 2):
        html, _, ids = open_page(client, k)
        served.append(html.encode())
        for g in ids:
            for url in (f"/img/{g}.png", f"/view/{g}.json"):
                served += [url.encode(), client.get(url).data]
        served.append(submit(client, k, ids[:1], "ok").data)
    served.append(submit(client, 1, []).data)  # the 409 page
    for url in (
        "/page/1",
        "/page/2",
        "/thanks",
        "/static/viewer.js",
        "/static/style.css",
        "/page/7",
        "/admin/export",
    ):
        with client.get(url) as r:  # static files are streamed: close them
            served.append(r.data)
    served.append(client.get("/admin/export", headers={"Authorization": f"Bearer {TOKEN}"}).data)
    text = b"\n".join(served).lower()
    for clue in CLUES:
        assert clue.encode() not in text, clue


def test_items_are_checked(db_url):
    with_planner = ITEMS.append_column("planner", pa.array(["graspit"] * ITEMS.num_rows))
    with pytest.raises(ValueError, match=r"extra \['planner'\].*survey_key"):
        create_app(with_planner, survey=SURVEY, database_url=db_url)
    bad_page = ITEMS.set_column(1, "page", pa.array(["mug"] * ITEMS.num_rows))
    with pytest.raises(ValueError, match="is not '<hand>:<object>'"):
        create_app(bad_page, survey=SURVEY, database_url=db_url)
    twice = make_items({f"{HAND}:mug": ["aa11", "aa11"]})
    with pytest.raises(ValueError, match="'aa11' appears twice"):
        create_app(twice, survey=SURVEY, database_url=db_url)
    slash = make_items({f"{HAND}:mug": ["aa/11"]})
    with pytest.raises(ValueError, match=r"not 1-128 characters of \[A-Za-z0-9_-\]"):
        create_app(slash, survey=SURVEY, database_url=db_url)


def test_database_urls(tmp_path):
    if importlib.util.find_spec("psycopg") is None:  # a driver named but not installed
        with pytest.raises(ValueError, match=r"pip install psycopg\[binary\]"):
            create_app(ITEMS, survey=SURVEY, database_url="postgresql+psycopg://a@localhost/s")
    path = tmp_path / "sub" / "plain.db"  # a plain path is a SQLite file, its folder made
    app = create_app(ITEMS, survey=SURVEY, database_url=str(path))
    start(app.test_client())
    assert path.exists() and db.response_rows(str(path), SURVEY) == []
    with pytest.raises(ValueError, match="no SQLite file"):
        db.response_rows(str(tmp_path / "missing.db"), SURVEY)


@pytest.mark.slow
@pytest.mark.cluster
def test_a_postgresql_database_holds_the_same_rows(tracking_server):
    """A bare ``postgresql://`` URL (driver pg8000) on the tracking server's PostgreSQL, in a
    database of its own: the same walk-through gives the same rows as on SQLite."""
    name = f"survey_{secrets.token_hex(4)}"
    conn = tracking_server.connect()
    conn.autocommit = True
    conn.cursor().execute(f'CREATE DATABASE "{name}"')
    conn.close()
    url = sa.make_url(tracking_server.db_url).set(drivername="postgresql", database=name)
    url = url.render_as_string(hide_password=False)
    app = create_app(ITEMS, survey=SURVEY, database_url=url, secret_key=b"k" * 32)
    client = app.test_client()
    pid = start(client)
    html, page, ids = open_page(client, 1)
    r = client.post("/page/1", data={"csrf_token": csrf(html), "selected": [ids[0]]})
    assert r.status_code == 303
    assert client.post("/page/1", data={"csrf_token": csrf(html)}).status_code == 409
    rows = db.response_rows(url, SURVEY)
    got = [(r["participant"], r["page"], r["grasp_id"], r["position"], r["selected"]) for r in rows]
    assert got == [(pid, page, ids[0], 0, True), (pid, page, ids[1], 1, False)]
    app.extensions["taskgrasp_survey"].engine.dispose()


def test_a_random_secret_key_per_app(db_url):
    a = create_app(ITEMS, survey=SURVEY, database_url=db_url)
    b = create_app(ITEMS, survey=SURVEY, database_url=db_url)
    assert len(a.secret_key) == 32 and a.secret_key != b.secret_key


def test_serve_runs_waitress(app, monkeypatch, capsys):
    calls = []
    monkeypatch.setattr(survey_app.waitress, "serve", lambda a, **kw: calls.append((a, kw)))
    serve(app, port=8123, threads=2)
    assert calls == [(app, {"host": "127.0.0.1", "port": 8123, "threads": 2})]
    assert "http://127.0.0.1:8123/" in capsys.readouterr().out
