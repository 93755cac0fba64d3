"""``taskgrasp survey build | serve | export``: run a grasp preference survey.

    taskgrasp survey build comparison_grasps    # -> survey_comparison_grasps@1.0.N (+ _key)
    taskgrasp survey serve survey_comparison_grasps --db sqlite:///survey.db [--port 8000]
    taskgrasp survey export survey_comparison_grasps --db sqlite:///survey.db
    # -> survey_responses@1.0.N
    taskgrasp run survey_analysis survey.responses=survey_responses@1.0.N

``serve`` binds 127.0.0.1 unless ``--host`` says otherwise (``--host 0.0.0.0`` for a lab
network). The session cookies are signed with the key in ``$TASKGRASP_SURVEY_SECRET_KEY``, else
in ``--secret-key-file`` (default: beside a SQLite database, ``<db>.secret``, made on first
use with mode 600), so a restart keeps participants' sessions. The admin export
(``GET /admin/export`` with ``Authorization: Bearer <token>``) takes the token in
``$TASKGRASP_SURVEY_ADMIN_TOKEN``; without one a token is made and printed once at start.
"""

from __future__ import annotations

import os
import secrets
from pathlib import Path

from taskgrasp.data.store import DatasetStore

from .app import create_app, serve
from .build import build_survey
from .db import parse_url, public_url
from .export import SOURCES, export_responses

__all__ = ["add_survey_parser"]

SECRET_ENV, TOKEN_ENV = "TASKGRASP_SURVEY_SECRET_KEY", "TASKGRASP_SURVEY_ADMIN_TOKEN"


def cmd_build(args) -> int:
    store = DatasetStore(args.root)
    planners = args.planners.split(",") if args.planners else None
    built = build_survey(
        store,
        args.grasps,
        name=args.name,
        per_planner=args.per_planner,
        planners=planners,
        progress=True,
    )
    print(
        f"built {built.items_ref} ({built.pages} pages, {built.grasps} grasps; SIMULATED "
        f"grasps) and its key {built.key_ref} (never served)"
    )
    for page in built.skipped:
        print(f"  left out: {page}")
    print(f"serve it with: taskgrasp survey serve {built.items_ref} --db sqlite:///survey.db")
    return 0


def secret_key(database_url: str, key_file: str | None) -> bytes:
    """The session-signing key: ``$TASKGRASP_SURVEY_SECRET_KEY``, else the key file (made on
    first use, mode 600; default ``<sqlite file>.secret``)."""
    if os.environ.get(SECRET_ENV):
        return os.environ[SECRET_ENV].encode()
    if key_file is None:
        url = parse_url(database_url)
        if url.get_backend_name() != "sqlite" or not url.database:
            raise ValueError(
                f"set ${SECRET_ENV} or --secret-key-file for a non-SQLite "
                "database (sessions must survive a restart)"
            )
        key_file = f"{url.database}.secret"
    path = Path(key_file)
    if not path.exists():
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        with os.fdopen(fd, "w") as f:
            f.write(secrets.token_hex(32))
    return path.read_text().strip().encode()


def cmd_serve(args) -> int:
    store = DatasetStore(args.root)
    ref = store.resolve(args.survey)
    manifest = store.manifest(ref)
    if manifest.kind != "survey_items":
        raise ValueError(
            f"{ref} is a {manifest.kind} dataset; serve a survey_items version "
            "(taskgrasp survey build ...)"
        )
    token = os.environ.get(TOKEN_ENV) or secrets.token_urlsafe(24)
    app = create_app(
        store.load(ref),
        survey=str(ref),
        database_url=args.db,
        admin_token=token,
        secret_key=secret_key(args.db, args.secret_key_file),
    )
    print(f"survey {ref}: {manifest.num_rows} grasps; responses to {public_url(args.db)}")
    if not os.environ.get(TOKEN_ENV):
        print(f"admin export token (shown once; set ${TOKEN_ENV} to choose it): {token}")
    serve(app, host=args.host, port=args.port, threads=args.threads)
    return 0


def cmd_export(args) -> int:
    store = DatasetStore(args.root)
    manifest = export_responses(store, args.db, args.survey, name=args.name, source=args.source)
    print(
        f"exported {manifest.num_rows} rows to {manifest.ref} (source {args.source}); "
        f"analyse with: taskgrasp run survey_analysis survey.responses={manifest.ref}"
    )
    return 0


def add_survey_parser(commands) -> None:
    """Register ``survey`` (``build``, ``serve``, ``export``) on the ``taskgrasp`` command."""
    p = commands.add_parser(
        "survey",
        help="build, serve and export a grasp preference survey",
        description=__doc__.split("\n\n", 2)[2],
    )
    sub = p.add_subparsers(dest="action", required=True)
    b = sub.add_parser("build", help="render a blinded survey from grasps versions")
    b.add_argument(
        "grasps",
        nargs="+",
        metavar="GRASPS[@VERSION]",
        help="grasps versions of at least two planners (newest when no version)",
    )
    b.add_argument(
        "--name", help="publishes survey_<name> (default: the first grasps dataset's name)"
    )
    b.add_argument("--per-planner", type=int, default=1, help="grasps per planner and page")
    b.add_argument("--planners", help="comma-separated planners to compare (default: all)")
    b.set_defaults(func=cmd_build)
    s = sub.add_parser("serve", help="serve a survey in the browser (127.0.0.1 by default)")
    s.add_argument("survey", metavar="SURVEY[@VERSION]", help="a survey_items version")
    s.add_argument(
        "--db",
        default="sqlite:///survey.db",
        help="SQLAlchemy URL of the "
        "responses database (default sqlite:///survey.db; postgresql://... works)",
    )
    s.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    s.add_argument("--port", type=int, default=8000)
    s.add_argument("--threads", type=int, default=4, help="request threads (waitress)")
    s.add_argument("--secret-key-file", help="session-signing key file (default <db>.secret)")
    s.set_defaults(func=cmd_serve)
    e = sub.add_parser("export", help="publish a survey's responses as a dataset version")
    e.add_argument("survey", metavar="SURVEY[@VERSION]", help="the survey_items version served")
    e.add_argument("--db", default="sqlite:///survey.db", help="the server's --db")
    e.add_argument("--name", default="survey_responses", help="dataset name of the export")
    e.add_argument(
        "--source",
        default="recorded",
        choices=SOURCES,
        help="recorded (people) or synthetic (scripted raters)",
    )
    e.set_defaults(func=cmd_export)
