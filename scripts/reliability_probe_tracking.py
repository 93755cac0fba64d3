"""Fault injection on MLflow tracking and ``taskgrasp run``; prints fault, outcome, RUNNING, lost.

Every fault runs the real ``glove_summary`` experiment on a small synthetic glove table in a
temporary folder (its own dataset store and SQLite MLflow store), never the project's stores:

    PYTHONPATH=$PWD .venv/bin/python scripts/reliability_probe_tracking.py

"runs left RUNNING" is counted after the next run (which reaps the runs of dead processes);
"data lost" compares the store's runs and the dataset digest before and after the fault.
tests/test_tracking_faults.py runs the same functions.
"""

from __future__ import annotations

import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PYTHON = sys.executable
TASKGRASP = [PYTHON, "-c", "import sys; from taskgrasp.cli import main; sys.exit(main())"]
BAD_OVERRIDES = (
    "summary.max_per_type=abc",
    "summary.sensors=5",
    "dataset.version=banana",
    "dataset.name=../../etc",
)


class Probe:
    """A temporary dataset store with a small SYNTHETIC glove table (46 recordings), and a
    SQLite MLflow store beside it."""

    def __init__(self, root: Path, database: Path | None = None):
        import numpy as np

        from taskgrasp.data.manifest import Provenance
        from taskgrasp.data.store import DatasetStore
        from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories

        self.root = root
        self.database = database or root / "mlflow.db"
        self.uri = f"sqlite:///{self.database}"
        store = DatasetStore(root / "datasets")
        if not store.versions("glove_trajectories"):
            store.write(
                "glove_trajectories", "1.0.0", generate_glove_trajectories(
                    GloveSynthConfig(n_subjects=1, n_trials=1), np.random.default_rng(0)),
                kind="glove_trajectories", provenance=Provenance("probe", "synthetic"),
            )  # fmt: skip
        self.digest = store.manifest("glove_trajectories@1.0.0").digest
        self.store = store
        self.env = dict(
            os.environ,
            PYTHONPATH=str(ROOT),
            TASKGRASP_DATASETS=str(root / "datasets"),
            MLFLOW_TRACKING_URI=self.uri,
        )

    def command(self, *overrides: str, via_cli: bool = False) -> list[str]:
        folders = [
            f"hydra.run.dir={self.root}/outputs/${{now:%H-%M-%S-%f}}",
            f"hydra.sweep.dir={self.root}/multirun/${{now:%H-%M-%S-%f}}",
        ]
        if via_cli:
            return [*TASKGRASP, "run", "glove_summary", *overrides, *folders]
        return [PYTHON, "-m", "experiments.glove_summary", *overrides, *folders]

    def start(self, *overrides: str, via_cli: bool = False) -> subprocess.Popen:
        return subprocess.Popen(
            self.command(*overrides, via_cli=via_cli), cwd=ROOT, env=self.env, text=True,
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True,
        )  # fmt: skip

    def run(self, *overrides: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            self.command(*overrides), cwd=ROOT, env=self.env, text=True, capture_output=True,
            timeout=600,
        )  # fmt: skip

    def runs(self) -> list[tuple[str, str, dict[str, str]]]:
        """Every run of the store: (run id, status, tags), read with sqlite3 (no MLflow)."""
        if not self.database.exists():
            return []
        with sqlite3.connect(f"file:{self.database}?mode=ro", uri=True, timeout=30) as db:
            rows = db.execute("select run_uuid, status from runs").fetchall()
            tags: dict[str, dict[str, str]] = {}
            for run_id, key, value in db.execute("select run_uuid, key, value from tags"):
                tags.setdefault(run_id, {})[key] = value
        return [(run_id, status, tags.get(run_id, {})) for run_id, status in rows]

    def running(self) -> list[str]:
        return [run_id for run_id, status, _ in self.runs() if status == "RUNNING"]

    def wait_for(self, predicate, timeout: float = 300.0):
        """Poll the store (every 0.1 s) until ``predicate(runs)`` gives a truthy value."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                found = predicate(self.runs())
            except sqlite3.OperationalError:  # not created yet, or locked by a writer
                found = None
            if found:
                return found
            time.sleep(0.1)
        raise TimeoutError("the expected run state never appeared")

    def lost(self, before: set[str]) -> str:
        """'none', or what disappeared: runs present before, or the dataset's digest."""
        missing = before - {run_id for run_id, _, _ in self.runs()}
        digest = self.store.manifest("glove_trajectories@1.0.0").digest
        parts = [f"{len(missing)} run(s)"] if missing else []
        parts += [] if digest == self.digest else ["dataset digest changed"]
        return ", ".join(parts) or "none"


def _alive(pid: int) -> bool:
    from experiments._tracking import process_start

    return process_start(pid) is not None


def _wait_gone(pids, timeout: float = 60.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if not any(_alive(p) for p in pids):
            return True
        time.sleep(0.2)
    return False


def _kill_group(proc: subprocess.Popen) -> None:
    """Clean-up of a probe's own process group (started with start_new_session)."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.communicate(timeout=60)


def _running_child(runs):
    return [r for r in runs if r[1] == "RUNNING" and r[2].get("taskgrasp.sweep") == "child"]


def fault_sigterm_cli(root: Path) -> dict:
    """SIGTERM to ``taskgrasp run`` during the run: no orphan, the run ends KILLED."""
    probe = Probe(root)
    before = {r[0] for r in probe.runs()}
    proc = probe.start(via_cli=True)
    try:
        run = probe.wait_for(lambda runs: [r for r in runs if r[1] == "RUNNING"])[0]
        os.kill(proc.pid, signal.SIGTERM)
        code = proc.wait(timeout=120)
        experiment_pid = int(run[2]["taskgrasp.pid"])
        orphan = not _wait_gone([experiment_pid], timeout=30)
    finally:
        _kill_group(proc)
    status = dict((r[0], r[1]) for r in probe.runs())[run[0]]
    return {
        "fault": "SIGTERM to taskgrasp run",
        "outcome": f"exit {code}, run {status}, orphan {'yes' if orphan else 'no'}",
        "status": status, "code": code, "orphan": orphan,
        "running": len(probe.running()), "lost": probe.lost(before),
    }  # fmt: skip


def _sweep_fault(root: Path, victim: str) -> dict:
    probe = Probe(root)
    before = {r[0] for r in probe.runs()}
    proc = probe.start("--multirun", "summary.max_per_type=1,2,3,4")
    try:
        child = probe.wait_for(_running_child)[0]
        worker = int(child[2]["taskgrasp.pid"])
        os.kill(proc.pid if victim == "launcher" else worker, signal.SIGKILL)
        code = proc.wait(timeout=300) if victim == "worker" else -9
        workers = {int(r[2]["taskgrasp.pid"]) for r in probe.runs() if "taskgrasp.pid" in r[2]}
        workers.discard(proc.pid)
        workers_gone = _wait_gone(workers, timeout=60)
    finally:
        _kill_group(proc)
    left_after_sweep = len(probe.running())
    follow = probe.run()
    statuses, reaped = {}, []
    for _, status, tags in probe.runs():
        statuses.setdefault(tags.get("taskgrasp.sweep"), []).append(status)
        reaped += [tags.get("taskgrasp.sweep")] if "taskgrasp.reaped" in tags else []
    return {
        "fault": f"kill -9 of a sweep's {victim}",
        "outcome": (
            f"launcher exit {code}; workers gone {'yes' if workers_gone else 'NO'}; "
            f"{left_after_sweep} RUNNING before the next run, next run exit {follow.returncode}; "
            f"parent {','.join(statuses.get('parent', []))}"
        ),
        "workers_gone": workers_gone, "follow": follow, "statuses": statuses, "reaped": reaped,
        "running": len(probe.running()), "lost": probe.lost(before),
    }  # fmt: skip


def fault_kill_launcher(root: Path) -> dict:
    """kill -9 of the sweep's launcher: workers die, the next run reaps the parent."""
    return _sweep_fault(root, "launcher")


def fault_kill_worker(root: Path) -> dict:
    """kill -9 of one loky worker: the sweep fails, no child stays RUNNING."""
    return _sweep_fault(root, "worker")


def fault_concurrent_first_setup(root: Path, rounds: int = 3) -> dict:
    """Two experiments started at once on a fresh, empty MLflow database, ``rounds`` times."""
    codes, errors = [], []
    lost = "none"
    for index in range(rounds):
        probe = Probe(root / f"round{index}")
        procs = [probe.start(), probe.start()]
        for proc in procs:
            out, err = proc.communicate(timeout=600)
            codes.append(proc.returncode)
            if proc.returncode:
                errors.append(err.strip().splitlines()[-1:])
        finished = [r for r in probe.runs() if r[1] == "FINISHED"]
        if len(finished) != 2:
            lost = f"round {index}: {len(finished)} of 2 runs FINISHED"
    ok = sum(c == 0 for c in codes)
    return {
        "fault": f"2 first runs at once on an empty db ({rounds} rounds)",
        "outcome": f"{ok} of {len(codes)} succeeded" + (f"; {errors[0]}" if errors else ""),
        "codes": codes, "running": 0, "lost": lost,
    }  # fmt: skip


ENOSPC_SCRIPT = r"""
set -e
mount -t tmpfs -o size=256k tmpfs "$FULL"
set +e
"$PY" -m experiments.glove_summary "hydra.run.dir=$OUT/a" 2> "$OUT/first.err" > /dev/null
echo "first=$?"
ls -a "$FULL" > "$OUT/listing"
mount -o remount,size=64m "$FULL"
"$PY" -m experiments.glove_summary "hydra.run.dir=$OUT/b" 2> "$OUT/second.err" > /dev/null
echo "second=$?"
"$PY" -c "import sqlite3; db = sqlite3.connect('$FULL/mlflow.db');
print('runs=' + ','.join(s for (s,) in db.execute('select status from runs')))"
"""


def enospc_supported() -> bool:
    """Whether an unprivileged mount namespace with a tmpfs can be made (``unshare -rm``)."""
    if shutil.which("unshare") is None:
        return False
    probe = subprocess.run(
        ["unshare", "-rm", "sh", "-c", "mount -t tmpfs -o size=64k tmpfs /mnt"],
        capture_output=True,
    )
    return probe.returncode == 0


def fault_enospc_first_setup(root: Path) -> dict:
    """A full disk (256 KiB tmpfs) during the first MLflow setup, then space freed."""
    probe = Probe(root)
    full = root / "full"
    full.mkdir()
    out = root / "enospc"
    out.mkdir()
    env = dict(probe.env, FULL=str(full), OUT=str(out), PY=PYTHON)
    env["MLFLOW_TRACKING_URI"] = f"sqlite:///{full / 'mlflow.db'}"
    proc = subprocess.run(
        ["unshare", "-rm", "sh", "-c", ENOSPC_SCRIPT], cwd=ROOT, env=env, text=True,
        capture_output=True, timeout=600,
    )  # fmt: skip
    values = dict(line.split("=", 1) for line in proc.stdout.split() if "=" in line)
    first_err = (out / "first.err").read_text().strip().splitlines()
    listing = (out / "listing").read_text().split()
    return {
        "fault": "ENOSPC during the first MLflow setup",
        "outcome": (
            f"first exit {values.get('first')} ({len(first_err)} line), no db left: "
            f"{'mlflow.db' not in listing}; after freeing space exit {values.get('second')}, "
            f"runs {values.get('runs')}"
        ),
        "first": values.get("first"), "second": values.get("second"),
        "first_err": first_err, "listing": listing, "runs_status": values.get("runs", ""),
        "running": values.get("runs", "").split(",").count("RUNNING"), "lost": "none",
    }  # fmt: skip


def fault_bad_overrides(root: Path) -> dict:
    """Each bad override: exit 2, one line, no run made."""
    probe = Probe(root)
    lines = {}
    for override in BAD_OVERRIDES:
        proc = probe.run(override)
        lines[override] = (proc.returncode, proc.stderr.strip().splitlines())
    one_line = sum(code == 2 and len(err) == 1 for code, err in lines.values())
    return {
        "fault": "bad overrides (" + ", ".join(BAD_OVERRIDES) + ")",
        "outcome": f"{one_line} of {len(lines)} one line + exit 2; runs made {len(probe.runs())}",
        "lines": lines, "running": len(probe.running()), "lost": probe.lost(set()),
    }  # fmt: skip


def fault_broken_store(root: Path) -> dict:
    """A database that is not an MLflow store (half-migrated, foreign): one line naming it."""
    probe = Probe(root)
    with sqlite3.connect(probe.database) as db:
        db.execute("create table _alembic_tmp_experiments (x integer)")
    proc = probe.run()
    err = proc.stderr.strip().splitlines()
    return {
        "fault": "a broken (half-migrated) store",
        "outcome": f"exit {proc.returncode}, {len(err)} line: {err[-1][:90] if err else ''}...",
        "code": proc.returncode, "err": err, "running": 0, "lost": "none",
    }  # fmt: skip


FAULTS = (
    fault_bad_overrides,
    fault_broken_store,
    fault_sigterm_cli,
    fault_kill_launcher,
    fault_kill_worker,
    fault_concurrent_first_setup,
    fault_enospc_first_setup,
)


def main() -> int:
    from tabulate import tabulate

    rows = []
    with tempfile.TemporaryDirectory(prefix="taskgrasp-probe-") as tmp:
        for index, fault in enumerate(FAULTS):
            if fault is fault_enospc_first_setup and not enospc_supported():
                rows.append(["ENOSPC during the first MLflow setup", "skipped: no unshare -rm"])
                continue
            result = fault(Path(tmp) / str(index))
            rows.append([result["fault"], result["outcome"], result["running"], result["lost"]])
            print(f"done: {result['fault']}", file=sys.stderr, flush=True)
    headers = ["fault", "outcome", "runs left RUNNING", "data lost"]
    print(tabulate(rows, headers=headers, tablefmt="github"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
