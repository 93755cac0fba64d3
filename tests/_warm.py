"""A warm starter of experiment processes for the tests (imported as ``tests._warm``).

An experiment process spends seconds importing MLflow, Hydra, SQLAlchemy and the project
before it runs anything. :class:`WarmStarter` keeps one server process (``python -m
tests._warm``) that has imported them once, and forks a child from it for every experiment:
the child takes the request's working folder, environment, stdin (``/dev/null``), stdout and
stderr (files), sets ``sys.argv`` and runs ``experiments.<name>`` as ``__main__`` with
:func:`runpy.run_module`, as ``python -m experiments.<name>`` does. It is a process of its own
(its own PID, exit code, signals and child processes); only the import work is shared.

The server never starts a thread and handles one request at a time (a test process runs its
experiments one after the other), so every fork happens in a single-threaded process.
Requests whose environment names another ``PYTHONPATH`` than the server's are refused by the
client (:meth:`WarmStarter.accepts`), which then starts a cold process.
"""

from __future__ import annotations

import json
import os
import runpy
import selectors
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

#: What most experiments import, imported once by the server: the tracking plumbing (MLflow,
#: Hydra, SQLAlchemy), pandas, matplotlib's figure and Agg canvas (the project draws with the
#: object API, no pyplot backend), the object catalogue (trimesh, scipy). An experiment's other
#: modules are imported in its child, as in a cold process.
PRELOAD = (
    "experiments._tracking",
    "hydra.main",
    "mlflow.store.tracking.sqlalchemy_store",
    "mlflow.store.db.utils",
    "pandas",
    "matplotlib.figure",
    "matplotlib.backends.backend_agg",
    "taskgrasp.catalog",
)


# -- the server ------------------------------------------------------------------------------


def _child(request: dict) -> None:
    """In the forked child: become ``python -m <module> <args>``; never returns."""
    os.chdir(request["cwd"])
    os.environ.clear()
    os.environ.update(request["env"])
    for fd, path, flags in (
        (0, os.devnull, os.O_RDONLY),
        (1, request["stdout"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC),
        (2, request["stderr"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC),
    ):
        opened = os.open(path, flags, 0o644)
        os.dup2(opened, fd)
        os.close(opened)
    sys.path[0] = request["cwd"]  # as python -m: the working folder first
    sys.argv = [request["module"], *request["args"]]
    runpy.run_module(request["module"], run_name="__main__", alter_sys=True)
    raise SystemExit(0)  # the experiment returned: exit 0 as python -m does


def serve() -> None:
    """Preload, say ``ready``, then fork one child per request line and report its exit."""
    import importlib
    import threading

    for name in PRELOAD:
        importlib.import_module(name)
    if threading.active_count() != 1:  # forking a threaded process is unsafe
        raise SystemExit(f"tests._warm: the preloaded modules started threads: {PRELOAD}")
    reply = sys.stdout
    print("ready", file=reply, flush=True)
    for line in sys.stdin:
        request = json.loads(line)
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            _child(request)
        print(json.dumps({"pid": pid}), file=reply, flush=True)
        _, status, usage = os.wait4(pid, 0)
        cpu = usage.ru_utime + usage.ru_stime  # the child's own CPU seconds
        print(json.dumps({"code": os.waitstatus_to_exitcode(status), "cpu": cpu}), file=reply,
              flush=True)  # fmt: skip


# -- the client ------------------------------------------------------------------------------


class WarmStarter:
    """The test process's end of a warm server (started lazily, stopped by :meth:`close`)."""

    def __init__(self, cwd: Path):
        self.cwd = Path(cwd)
        self._server: subprocess.Popen | None = None
        self.last_cpu: float | None = None

    def accepts(self, env: dict[str, str]) -> bool:
        """Whether a child of the server is the process ``env`` asks for (same path setup).

        Only on Linux: elsewhere (macOS) forking a process that has loaded system frameworks is
        unsafe, and the runner starts cold processes.
        """
        same_path = env.get("PYTHONPATH") == os.environ.get("PYTHONPATH")
        return sys.platform == "linux" and same_path

    def _start(self) -> subprocess.Popen:
        if self._server is None or self._server.poll() is not None:
            self._server = subprocess.Popen(
                [sys.executable, "-m", "tests._warm"], cwd=self.cwd, stdin=subprocess.PIPE,
                stdout=subprocess.PIPE, text=True, env=dict(os.environ),
            )  # fmt: skip
            if self._server.stdout.readline().strip() != "ready":
                raise RuntimeError("tests._warm: the server did not start")
        return self._server

    def _reply(self, server: subprocess.Popen, timeout: float | None) -> dict:
        with selectors.DefaultSelector() as selector:
            selector.register(server.stdout, selectors.EVENT_READ)
            if not selector.select(timeout):
                raise TimeoutError
        line = server.stdout.readline()
        if not line:
            raise RuntimeError("tests._warm: the server died")
        return json.loads(line)

    def run(
        self, module: str, args: list[str], env: dict[str, str], timeout: float
    ) -> subprocess.CompletedProcess:
        """``python -m module *args`` in ``self.cwd`` with ``env``, output captured as text."""
        server = self._start()
        argv = [sys.executable, "-m", module, *args]
        with tempfile.TemporaryDirectory(prefix="taskgrasp-warm-") as tmp:
            out, err = Path(tmp) / "stdout", Path(tmp) / "stderr"
            request = {"module": module, "args": list(args), "env": dict(env),
                       "cwd": str(self.cwd), "stdout": str(out), "stderr": str(err)}  # fmt: skip
            server.stdin.write(json.dumps(request) + "\n")
            server.stdin.flush()
            pid = self._reply(server, 60)["pid"]
            try:
                done = self._reply(server, timeout)
            except TimeoutError:
                os.kill(pid, signal.SIGKILL)
                self._reply(server, 60)
                raise subprocess.TimeoutExpired(argv, timeout) from None
            self.last_cpu = done["cpu"]  # CPU seconds of that child (the tests never assert it)
            return subprocess.CompletedProcess(argv, done["code"], out.read_text(), err.read_text())

    def close(self) -> None:
        if self._server is not None:
            self._server.stdin.close()
            self._server.wait(timeout=60)
            self._server = None


if __name__ == "__main__":
    serve()
