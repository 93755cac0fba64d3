"""A Ray head node on 127.0.0.1 for the Ray sweep test and scripts/benchmark-launchers.

``ray start --head --block`` in a new session, with every port, the token and Ray's temporary
folder chosen here, so that it touches nothing of another Ray on the machine: stopping it ends
the ``ray start`` process (which stops what it started) and then, by PID, every process left of
its session or naming its temporary folder. ``ray stop`` is not used: it stops every Ray of
the machine.

Ray binds to the node's address; ``--node-ip-address=127.0.0.1`` alone is turned into the
machine's address by Ray (``resolve_ip_for_localhost``), so ``RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0``
(Ray's single-machine mode) keeps every service on the loopback interface.
"""

from __future__ import annotations

import os
import secrets
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

_READY = "Ray runtime started"


def free_port() -> int:
    """A TCP port free on 127.0.0.1 now."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _processes() -> dict[int, tuple[int, int, str]]:
    """``{pid: (ppid, session id, command line)}`` of the machine's processes."""
    found = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
            cmdline = Path(f"/proc/{entry}/cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        if stat[0] != "Z":
            found[int(entry)] = (int(stat[1]), int(stat[3]), cmdline)
    return found


class RayHead:
    """A one-node Ray cluster on 127.0.0.1 with ``num_cpus`` cores, its files in ``folder``.

    Parameters
    ----------
    folder : Path
        Holds Ray's temporary folder (``ray/``; keep the path short: Ray's sockets live
        there), the token (``token``) and the output of ``ray start`` (``ray-start.log``).
    num_cpus : int
        The CPU resources of the node (jobs with ``num_cpus: 1`` run this many at once).
    """

    def __init__(self, folder: Path, num_cpus: int = 2) -> None:
        self.folder = Path(folder)
        self.num_cpus = num_cpus
        self.port = free_port()
        self.temp_dir = self.folder / "ray"
        self.token = self.folder / "token"
        self.log = self.folder / "ray-start.log"
        self.proc: subprocess.Popen | None = None

    @property
    def address(self) -> str:
        """The head's GCS address, ``hydra.launcher.ray.init.address`` of a sweep."""
        return f"127.0.0.1:{self.port}"

    @property
    def env(self) -> dict[str, str]:
        """What a driver (the sweep's launcher) needs in its environment to join this head."""
        return {"RAY_AUTH_TOKEN_PATH": str(self.token), "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}

    def start(self, timeout: float = 120.0) -> RayHead:
        """Start the head and wait until it accepts drivers."""
        self.folder.mkdir(parents=True, exist_ok=True)
        self.token.write_text(secrets.token_hex(32))
        self.token.chmod(0o600)
        ray = Path(sys.executable).with_name("ray")
        command = [
            str(ray), "start", "--head", "--block", "--disable-usage-stats",
            "--node-ip-address=127.0.0.1", f"--port={self.port}",
            f"--num-cpus={self.num_cpus}", "--num-gpus=0", "--include-dashboard=false",
            f"--ray-client-server-port={free_port()}", f"--dashboard-port={free_port()}",
            f"--dashboard-agent-listen-port={free_port()}",
            f"--temp-dir={self.temp_dir}",
        ]  # fmt: skip
        with open(self.log, "wb") as out:
            self.proc = subprocess.Popen(
                command, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                env={**os.environ, **self.env}, start_new_session=True,
            )  # fmt: skip
        deadline = time.monotonic() + timeout
        while _READY not in self.log.read_text(errors="replace"):
            if self.proc.poll() is not None or time.monotonic() > deadline:
                tail = self.log.read_text(errors="replace")[-2000:]
                self.stop()
                raise RuntimeError(f"ray start --head did not start (see {self.log}):\n{tail}")
            time.sleep(0.2)
        return self

    def owned(self) -> set[int]:
        """PIDs of the processes of this head: its session, its temp folder, their children."""
        if self.proc is None:
            return set()
        table = _processes()
        mine = {
            pid
            for pid, (_, session, cmdline) in table.items()
            if session == self.proc.pid or str(self.temp_dir) in cmdline or self.address in cmdline
        }
        mine.discard(os.getpid())
        grew = True
        while grew:
            children = {pid for pid, (ppid, _, _) in table.items() if ppid in mine} - mine
            mine |= children
            grew = bool(children)
        return mine

    def stop(self, timeout: float = 30.0) -> set[int]:
        """End the head: SIGTERM to ``ray start --block``, then SIGKILL what is left (by PID).

        Returns
        -------
        set of int
            PIDs of the head's processes still there after ``timeout`` s (empty: all ended).
        """
        if self.proc is None:
            return set()
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        deadline = time.monotonic() + timeout
        while (left := self.owned()) and time.monotonic() < deadline:
            for pid in left:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
            time.sleep(0.2)
        self.proc = None
        return left

    def __enter__(self) -> RayHead:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()
