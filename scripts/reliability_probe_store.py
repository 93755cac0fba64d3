"""Fault-injection probe of the dataset store and the ``taskgrasp datasets`` commands.

Usage (from the project root, with the venv's python)::

    PYTHONPATH=$PWD python scripts/reliability_probe_store.py /tmp/probe-store

Builds two small versions (object_set, thumb_placements) in ``FOLDER/base``, then runs each
fault on a copy of that store (or on the store itself where the fault cannot damage it) and
prints a table: fault, exit code, the first error line, seconds, and the data lost: the
files of every version in the store whose bytes (sha256) are no longer the published ones.
The probe must report "none" in that column for every fault.
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from tabulate import tabulate

from taskgrasp import cli
from taskgrasp.data import recipes
from taskgrasp.data.store import DatasetStore

VERSIONS = {"object_set": "1.1.0", "thumb_placements": "1.1.0"}


def cli_run(root: Path | str, *argv: str) -> tuple[int, str, str]:
    """Run ``taskgrasp --root ROOT ARGV`` in this process: (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(["--root", str(root), *argv])
    return code, out.getvalue(), err.getvalue()


def published_files(root: Path) -> dict[str, str]:
    """{path: sha256} of every data and meta file of the baseline versions."""
    files = {}
    for name, version in VERSIONS.items():
        folder = root / name / f"v{version}"
        body = json.loads((folder / "meta/info.json").read_text())
        for entry in body["data_files"] + body["meta_files"]:
            files[f"{name}/v{version}/{entry['path']}"] = entry["sha256"]
    return files


def data_lost(root: Path | str, expected: dict[str, str]) -> str:
    """Files of the baseline versions that are missing or changed, or "none"."""
    lost, root = [], Path(root)
    for rel, sha in expected.items():
        path = root / rel
        if not path.is_file() or hashlib.sha256(path.read_bytes()).hexdigest() != sha:
            lost.append(rel)
    return ", ".join(lost) or "none"


def first_line(text: str) -> str:
    lines = [line for line in text.splitlines() if line.strip()]
    line = next((x for x in lines if "error" in x or "FAILED" in x), lines[0] if lines else "")
    return line if len(line) <= 110 else line[:107] + "..."


def edit_info(root: Path, rel: str, change) -> None:
    path = root / rel / "meta/info.json"
    body = json.loads(path.read_text())
    change(body)
    path.write_text(json.dumps(body))


class ReadOnlyFilesystem:
    """A pyarrow filesystem that refuses every write (EROFS), as a read-only mount does.

    Reads go to the wrapped filesystem ``fs``. tests/test_cli_store.py and
    tests/data/test_store_faults.py use it too.
    """

    def __init__(self, fs):
        self._fs = fs

    def __getattr__(self, attr):
        return getattr(self._fs, attr)

    def open_output_stream(self, path, *args, **kwargs):
        raise OSError(errno.EROFS, "Read-only file system")


class ReadOnlyStore(DatasetStore):
    """A dataset store on a :class:`ReadOnlyFilesystem`."""

    def __init__(self, root):
        super().__init__(root)
        self.fs = ReadOnlyFilesystem(self.fs)


@contextlib.contextmanager
def patched(obj, attr, value):
    old = getattr(obj, attr)
    setattr(obj, attr, value)
    try:
        yield
    finally:
        setattr(obj, attr, old)


def _writer_script(root: Path, version: str, pause: str) -> str:
    """A child process that builds object_set@version and pauses after its first file."""
    return f"""
import os, sys, time
import taskgrasp.data.store as s
from taskgrasp import cli
real = s.DatasetStore._write_bytes
def slow(self, *a, **k):
    entry = real(self, *a, **k)
    print("wrote", flush=True)
    {pause}
    return entry
s.DatasetStore._write_bytes = slow
argv = ["--root", {str(root)!r}, "datasets", "build", "object_set", "--version", {version!r}]
sys.exit(cli.main(argv))
"""


def killed_writer(root: Path, sig: int) -> tuple[int, str]:
    script = _writer_script(root, "5.0.0", "time.sleep(60)")
    env = {**os.environ, "PYTHONPATH": str(Path.cwd())}
    proc = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, env=env
    )
    proc.stdout.readline()
    proc.send_signal(sig)
    code = proc.wait(timeout=60)
    leftovers = sorted(p.name for p in (root / "object_set").iterdir() if p.name.startswith("."))
    return code, leftovers


def racing_writers(root: Path, n: int = 3) -> list[tuple[int, str]]:
    """n processes build the same version at once; each waits at its rename for the others."""
    barrier = root.parent / "race-barrier"
    barrier.mkdir(exist_ok=True)
    pause = (
        f"open(os.path.join({str(barrier)!r}, str(os.getpid())), 'w').close()\n"
        f"    while len(os.listdir({str(barrier)!r})) < {n}: time.sleep(0.01)"
    )
    script = _writer_script(root, "6.0.0", pause)
    env = {**os.environ, "PYTHONPATH": str(Path.cwd())}
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", script],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=env,
        )
        for _ in range(n)
    ]
    return [(p.wait(timeout=120), p.communicate()[1]) for p in procs]


def main(folder: Path) -> int:
    folder.mkdir(parents=True, exist_ok=True)
    base = folder / "base"
    if not base.exists():
        for name, version in VERSIONS.items():
            code, _, err = cli_run(base, "datasets", "build", name, "--version", version)
            assert code == 0, err
    expected = published_files(base)
    rows = []

    def fresh(label: str) -> Path:
        root = folder / label
        shutil.rmtree(root, ignore_errors=True)
        shutil.copytree(base, root)
        return root

    def record(fault, root, code, text, seconds, damaged=()):
        left = {k: v for k, v in expected.items() if not any(k.startswith(d) for d in damaged)}
        rows.append([fault, code, first_line(text), f"{seconds:.1f}", data_lost(root, left)])

    def probe(fault, root, argv, damaged=(), setup=None, within=None):
        if setup is not None:
            setup(root)
        start = time.perf_counter()
        with within or contextlib.nullcontext():
            code, out, err = cli_run(root, *argv)
        record(fault, root, code, err or out, time.perf_counter() - start, damaged)

    obj = "object_set/v1.1.0"
    verify = ("datasets", "verify", "object_set@1.1.0")
    # integrity
    for fault, change in [
        ("provenance.source -> recorded", lambda b: b["provenance"].update(source="recorded")),
        ("num_rows edited", lambda b: b.update(num_rows=b["num_rows"] + 1)),
        ("meta_files sha edited", lambda b: b["meta_files"][0].update(sha256="0" * 64)),
    ]:
        probe(
            fault,
            fresh("integrity"),
            verify,
            (obj + "/meta/info",),
            setup=lambda r, c=change: edit_info(r, obj, c),
        )
    probe(
        "info.json is []",
        fresh("shape"),
        verify,
        setup=lambda r: (r / obj / "meta/info.json").write_text("[]"),
    )
    # listing
    damaged = fresh("listing")
    (damaged / obj / "meta/info.json").write_text("{oops")
    shutil.copytree(damaged / "thumb_placements/v1.1.0", damaged / "thumb_placements/v1.2.0")
    (damaged / "lost+found").mkdir()
    shutil.copytree(damaged / "thumb_placements/v1.1.0", damaged / "thumb_placements/v1.3.0")
    (damaged / "thumb_placements/v1.3.0/meta/info.json").unlink()
    start = time.perf_counter()
    code, out, err = cli_run(damaged, "datasets", "list")
    broken = sum("BROKEN" in line for line in out.splitlines())
    warned = sum("warning" in line for line in err.splitlines())
    rows.append(
        [
            "list: bad JSON, copied folder, lost+found, no info.json",
            code,
            f"{broken} BROKEN rows, {warned} warnings, thumb_placements@1.1.0 listed: "
            f"{'thumb_placements@1.1.0' in out}",
            f"{time.perf_counter() - start:.1f}",
            data_lost(damaged, {k: v for k, v in expected.items() if "info.json" not in k}),
        ]
    )
    # leftovers
    for fault, sig in (
        ("kill -9 mid-write, then clean --yes", signal.SIGKILL),
        ("SIGTERM mid-write", signal.SIGTERM),
    ):
        root = fresh("killed")
        start = time.perf_counter()
        code, leftovers = killed_writer(root, sig)
        _, out, _ = cli_run(root, "datasets", "clean", "--yes")
        after = sorted(p.name for p in (root / "object_set").iterdir() if p.name.startswith("."))
        text = f"writer exit {code}; leftovers {len(leftovers)}; after clean {len(after)}"
        record(fault, root, code, text, time.perf_counter() - start)
    # I/O errors
    as_file = folder / "root-is-a-file"
    as_file.write_text("x")
    probe("--root is a file (build)", as_file, ("datasets", "build", "object_set"))
    rows[-1][-1] = "none" if as_file.read_text() == "x" else "the file changed"
    root = fresh("readonly")
    generated = []

    def generate(*args):
        generated.append(1)
        raise RuntimeError("the rows were generated for a store that cannot be written")

    with patched(cli, "DatasetStore", ReadOnlyStore), patched(recipes, "generate_table", generate):
        probe(
            "read-only store (EROFS) build",
            root,
            ("datasets", "build", "object_set", "--version", "7.0.0"),
        )
    rows[-1][2] += f" [rows generated first: {bool(generated)}]"

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    root = fresh("full")
    probe(
        "disk full (ENOSPC) mid-build",
        root,
        ("datasets", "build", "object_set", "--version", "7.0.0"),
        within=patched(os, "fsync", full),
    )
    rows[-1][2] += (
        f" [leftovers: {sum(p.name.startswith('.') for p in (root / 'object_set').iterdir())}]"
    )
    root = fresh("race")
    start = time.perf_counter()
    results = racing_writers(root)
    codes = sorted(code for code, _ in results)
    exists = sum("already exists" in err for _, err in results)
    record(
        "3 writers publish one version at once",
        root,
        codes,
        f"winners {codes.count(0)}, 'already exists' {exists}, verify "
        f"{cli_run(root, 'datasets', 'verify', 'object_set@6.0.0')[0]}",
        time.perf_counter() - start,
    )
    s3 = "s3://bucket/prefix?endpoint_override=http://127.0.0.1:9&scheme=http"
    probe("s3:// unreachable endpoint (list)", s3, ("datasets", "list"))
    rows[-1][-1] = "n/a"
    probe("gs:// without credentials (list)", "gs://bucket/prefix", ("datasets", "list"))
    rows[-1][-1] = "n/a"
    probe("hdfs:// store", "hdfs://namenode:8020/x", ("datasets", "list"))
    rows[-1][-1] = "n/a"
    # bad input
    root = fresh("input")
    probe(
        "build glove_trajectories source=recorded",
        root,
        ("datasets", "build", "glove_trajectories", "source=recorded", "--version", "6.0.5"),
    )
    probe(
        "build glove_trajectories params.bogus=1",
        root,
        ("datasets", "build", "glove_trajectories", "params.bogus=1"),
    )
    probe(
        "verify 'abc\\n@1.0.0' (name with a newline)", root, ("datasets", "verify", "abc\n@1.0.0")
    )
    headers = ["fault", "exit", "outcome", "s", "data lost"]
    print(tabulate(rows, headers=headers, maxcolwidths=[40, None, 90, None, 20]))
    return 0 if all(row[-1] in ("none", "n/a") for row in rows) else 1


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python scripts/reliability_probe_store.py FOLDER (a temporary folder)")
    sys.exit(main(Path(sys.argv[1])))
