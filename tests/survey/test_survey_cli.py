"""`taskgrasp survey` helpers: the session key file and database URLs as users type them."""

from __future__ import annotations

import stat

import pytest

from taskgrasp.survey.cli import SECRET_ENV, secret_key
from taskgrasp.survey.db import parse_url, public_url


def test_the_session_key_is_made_once_beside_a_plain_sqlite_path(tmp_path, monkeypatch):
    monkeypatch.delenv(SECRET_ENV, raising=False)
    monkeypatch.chdir(tmp_path)
    key = secret_key("survey.db", None)  # a plain path, as in `--db survey.db`
    path = tmp_path / "survey.db.secret"
    assert stat.S_IMODE(path.stat().st_mode) == 0o600 and len(key) == 64
    assert secret_key(f"sqlite:///{tmp_path / 'survey.db'}", None) == key  # kept: same sessions
    monkeypatch.setenv(SECRET_ENV, "from-the-environment")
    assert secret_key("survey.db", None) == b"from-the-environment"


def test_a_server_database_needs_a_key_that_survives_restarts(monkeypatch):
    monkeypatch.delenv(SECRET_ENV, raising=False)
    with pytest.raises(ValueError, match=r"TASKGRASP_SURVEY_SECRET_KEY or --secret-key-file"):
        secret_key("postgresql://lab@db.example/survey", None)


def test_urls_as_typed():
    assert parse_url("postgresql://lab:pw@db.example/survey").drivername == "postgresql+pg8000"
    assert public_url("postgresql://lab:pw@db.example/survey") == (
        "postgresql+pg8000://lab:***@db.example/survey"
    )
    assert parse_url("survey.db").get_backend_name() == "sqlite"
    with pytest.raises(ValueError, match="neither a SQLAlchemy URL"):
        parse_url("post gres://lab@db/survey")
