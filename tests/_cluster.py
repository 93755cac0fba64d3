"""Services on loopback for the tests of sweeps on a cluster, imported as ``tests._cluster``.

``tracking_server`` (a session fixture, registered in ``tests/conftest.py``) starts PostgreSQL
and ``mlflow server`` through the real ``scripts/tracking-server`` on free loopback ports, with
its settings file, state dir and artifact root under a pytest temporary folder, and stops both
when the session ends (also after failures). Without the fixture,
:func:`running_tracking_server` is the same as a context manager.

It skips only when PostgreSQL is absent and apt-get cannot install it, and fails instead when
``TASKGRASP_REQUIRE_CLUSTER=1`` (as ``make test`` sets).
"""

from __future__ import annotations

import contextlib
import os
import socket
import subprocess
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

from taskgrasp import paths

SCRIPT = paths.project_root() / "scripts" / "tracking-server"
NO_POSTGRES = 4  # scripts/tracking-server's exit code: PostgreSQL absent, not installable
REQUIRE_ENV = "TASKGRASP_REQUIRE_CLUSTER"


@dataclass(frozen=True)
class TrackingServer:
    """A running tracking server made by :func:`running_tracking_server`.

    Attributes
    ----------
    uri : str
        The tracking URI, ``http://127.0.0.1:<port>`` (no credentials).
    artifact_root : pathlib.Path
        The folder the server keeps the runs' artifacts in (``--artifacts-destination``).
    db_url : str
        The backend store's SQLAlchemy URL, ``postgresql+pg8000://user:password@127.0.0.1:
        <port>/mlflow`` (with the password).
    config : pathlib.Path
        The script's settings file (mode 600).
    state_dir : pathlib.Path
        PostgreSQL's data directory (``postgres/``), logs and PID files.
    start_output : str
        What ``start`` printed (stdout, then stderr).
    """

    uri: str
    artifact_root: Path
    db_url: str
    config: Path
    state_dir: Path
    start_output: str = ""

    def settings(self) -> dict:
        """The settings file's contents (host, ports, state dir, user, password, ...)."""
        return yaml.safe_load(self.config.read_text())

    def connect(self, database: str = "mlflow"):
        """A pg8000 DB-API connection to the server's PostgreSQL (close it after use)."""
        import pg8000.dbapi

        s = self.settings()
        return pg8000.dbapi.connect(
            user=s["user"], password=s["password"], host="127.0.0.1",
            port=int(s["postgres_port"]), database=database,
        )  # fmt: skip

    def script(self, *args: str, timeout: float = 300) -> subprocess.CompletedProcess:
        """Run ``scripts/tracking-server <args> --config <config>`` (exit code unchecked)."""
        return run_script(*args, "--config", str(self.config), timeout=timeout)


def run_script(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    """Run ``scripts/tracking-server`` with this interpreter (the project's venv)."""
    return subprocess.run(
        [sys.executable, str(SCRIPT), *args], cwd=paths.project_root(), capture_output=True,
        text=True, timeout=timeout, stdin=subprocess.DEVNULL,
    )  # fmt: skip


def free_port() -> int:
    """A TCP port of 127.0.0.1 free at the time of the call."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _start(root: Path, workers: int) -> subprocess.CompletedProcess:
    return run_script(
        "start", "--config", str(root / "tracking_server.yaml"),
        "--state-dir", str(root / "state"), "--artifact-root", str(root / "artifacts"),
        "--port", str(free_port()), "--postgres-port", str(free_port()),
        "--workers", str(workers),
    )  # fmt: skip


@contextlib.contextmanager
def running_tracking_server(root: Path, workers: int = 1) -> Iterator[TrackingServer]:
    """Start PostgreSQL + ``mlflow server`` under ``root`` through the script; stop them after.

    Ports are free loopback ports (a start that loses a port to another process is retried
    with new ones, twice at most).

    Yields
    ------
    TrackingServer
    """
    root.mkdir(parents=True, exist_ok=True)
    config = root / "tracking_server.yaml"
    try:
        for _attempt in range(3):
            started = _start(root, workers)
            output = started.stdout + started.stderr
            if not any(s in output for s in ("is the port taken", "already answers on")):
                break
        if started.returncode == NO_POSTGRES and os.environ.get(REQUIRE_ENV) != "1":
            pytest.skip(f"PostgreSQL is absent and cannot be installed: {output.strip()}")
        if started.returncode != 0:
            pytest.fail(f"scripts/tracking-server start failed ({started.returncode}):\n{output}")
        s = yaml.safe_load(config.read_text())
        yield TrackingServer(
            uri=f"http://{s['host']}:{s['port']}",
            artifact_root=Path(s["artifact_root"]),
            db_url=(
                f"postgresql+pg8000://{s['user']}:{s['password']}@127.0.0.1:"
                f"{s['postgres_port']}/{s['database']}"
            ),
            config=config,
            state_dir=Path(s["state_dir"]),
            start_output=output,
        )
    finally:
        if config.exists():
            stopped = run_script("stop", "--config", str(config))
            assert stopped.returncode == 0, stopped.stdout + stopped.stderr


@pytest.fixture(scope="session")
def tracking_server(tmp_path_factory) -> Iterator[TrackingServer]:
    """A :class:`TrackingServer` on loopback for this test session (one per xdist worker)."""
    with running_tracking_server(tmp_path_factory.mktemp("tracking_server")) as server:
        yield server
