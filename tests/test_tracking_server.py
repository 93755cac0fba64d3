"""The MLflow tracking server on PostgreSQL (``scripts/tracking-server``, ``tracking=server``).

A real ``glove_summary`` run goes to the session's server (``tests._cluster.tracking_server``);
its rows are read back from PostgreSQL with pg8000 and its artifact files from the shared
artifact root. A second server of its own checks stop, restart and the settings file.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import time
import urllib.request
from pathlib import Path

import mlflow
import pytest

from taskgrasp import paths
from taskgrasp.data.manifest import Provenance
from tests import _cluster
from tests._cluster import running_tracking_server
from tests._helpers import ExperimentRunner, make_glove_table

pytestmark = [pytest.mark.slow, pytest.mark.cluster]
NAME = "glove_trajectories"
MLFLOW_TABLES = {
    "alembic_version", "experiments", "runs", "params", "metrics", "latest_metrics", "tags",
    "experiment_tags", "datasets", "inputs", "input_tags",
}  # fmt: skip


@pytest.fixture(scope="module")
def server_run(tracking_server, tmp_path_factory, warm_starter):
    """One ``glove_summary`` run with ``tracking=server``: (runner, process output, run, digest).

    ``$MLFLOW_TRACKING_URI`` still names the runner's SQLite store, so the run reaching the
    server shows that ``tracking=server`` (``conf/tracking/server.yaml``) picked the URI.
    """
    before = os.environ.get("MLFLOW_TRACKING_URI")
    runner = ExperimentRunner(tmp_path_factory.mktemp("server_run"), starter=warm_starter)
    runner.env["TASKGRASP_TRACKING_URI"] = tracking_server.uri
    manifest = runner.store.write(
        NAME, "1.0.0", make_glove_table(), kind=NAME, provenance=Provenance("test", "synthetic")
    )
    proc = runner("glove_summary", "tracking=server")
    mlflow.set_tracking_uri(tracking_server.uri)
    runs = mlflow.search_runs(experiment_names=["glove_summary"], output_format="list")
    yield runner, proc.stdout + proc.stderr, runs, manifest.digest
    mlflow.set_tracking_uri(before)


def test_experiment_run_finishes_on_the_server(server_run, tracking_server):
    runner, output, runs, digest = server_run
    assert len(runs) == 1
    run = runs[0]
    assert f"{NAME}@1.0.0 (synthetic): logged to run {run.info.run_id}" in output
    assert not (runner.root / "mlflow.db").exists()  # $MLFLOW_TRACKING_URI was not used
    assert run.info.status == "FINISHED"
    assert run.data.params["summary.max_per_type"] == "4"
    assert run.data.params["tracking.uri"] == tracking_server.uri
    assert run.data.params["dataset.name"] == NAME
    assert run.data.metrics == {"frames": 300.0, "trajectories": 6.0, "grasp_types": 12.0}
    assert run.data.tags["taskgrasp.sweep"] == "single"
    assert run.data.tags["taskgrasp.data_source"] == "synthetic"
    [dataset_input] = run.inputs.dataset_inputs
    assert dataset_input.dataset.name == f"{NAME}@1.0.0"
    assert dataset_input.dataset.digest == digest[:36]
    assert {t.key: t.value for t in dataset_input.tags} == {
        "mlflow.data.context": "training",
        "source": "synthetic",
        "num_rows": "300",
    }


def test_artifacts_are_files_under_the_shared_root(server_run, tracking_server):
    _, _, [run], _ = server_run
    experiment_id, run_id = run.info.experiment_id, run.info.run_id
    assert run.info.artifact_uri == f"mlflow-artifacts:/{experiment_id}/{run_id}/artifacts"
    folder = tracking_server.artifact_root / experiment_id / run_id / "artifacts"
    files = sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())
    assert files == [
        "config/config.yaml",
        "figures/glove_trajectories_by_grasp_type.png",
        "tables/glove_summary.csv",
    ]
    table = (folder / "tables" / "glove_summary.csv").read_text().splitlines()
    assert table[0] == "grasp_type,n_trajectories,n_subjects,n_objects,mean_duration_s,mean_frames"
    assert len(table) == 13  # the 12 grasp types
    assert "large_wrap,3,1,1,0.49,50.0" in table and "tripod,3,1,1,0.49,50.0" in table
    served = mlflow.artifacts.load_text(f"{run.info.artifact_uri}/tables/glove_summary.csv")
    assert served.splitlines() == table
    assert "uri: " + tracking_server.uri in (folder / "config" / "config.yaml").read_text()


def test_the_backend_store_is_postgresql(server_run, tracking_server):
    _, _, [run], digest = server_run
    conn = tracking_server.connect()
    try:
        cursor = conn.cursor()
        cursor.execute("SELECT version()")
        assert cursor.fetchone()[0].startswith("PostgreSQL ")
        cursor.execute("SHOW listen_addresses")
        assert cursor.fetchone()[0] == "127.0.0.1"
        cursor.execute("SELECT tablename FROM pg_tables WHERE schemaname = 'public'")
        assert MLFLOW_TABLES <= {row[0] for row in cursor.fetchall()}
        # the server is shared by the session's cluster tests (e.g. the Ray sweeps): this run's row
        cursor.execute("SELECT status, name FROM runs WHERE run_uuid = %s", (run.info.run_id,))
        assert list(cursor.fetchall()) == [["FINISHED", run.info.run_name]]
        cursor.execute(
            "SELECT key, value FROM latest_metrics WHERE run_uuid = %s ORDER BY key",
            (run.info.run_id,),
        )
        assert list(cursor.fetchall()) == [
            ["frames", 300.0], ["grasp_types", 12.0], ["trajectories", 6.0]
        ]  # fmt: skip
        cursor.execute(
            "SELECT value FROM params WHERE run_uuid = %s AND key = 'summary.max_per_type'",
            (run.info.run_id,),
        )
        assert list(cursor.fetchall()) == [["4"]]
        cursor.execute(
            "SELECT d.name, d.digest FROM inputs i JOIN datasets d ON d.dataset_uuid = i.source_id"
            " WHERE i.destination_id = %s",
            (run.info.run_id,),
        )
        assert list(cursor.fetchall()) == [[f"{NAME}@1.0.0", digest[:36]]]
    finally:
        conn.close()


def test_credentials_are_private_and_never_printed(tracking_server):
    settings = tracking_server.settings()
    password = settings["password"]
    assert len(password) == 32  # secrets.token_urlsafe(24)
    assert tracking_server.config.stat().st_mode & 0o777 == 0o600
    status = tracking_server.script("status")
    assert status.returncode == 0, status.stderr
    pg, ml = settings["postgres_port"], settings["port"]
    assert re.fullmatch(
        rf"postgresql: up \(pid \d+, 127\.0\.0\.1:{pg}\)\n"
        rf"mlflow server: up \(pid \d+\)\n"
        rf"tracking URI: http://127\.0\.0\.1:{ml}\n",
        status.stdout,
    ), status.stdout
    assert status.stderr == ""
    assert tracking_server.start_output.endswith(f"tracking URI: {tracking_server.uri}\n")
    for text in (tracking_server.start_output, status.stdout):
        assert password not in text
    for log in ("mlflow.log", "postgres.log"):
        assert password not in (tracking_server.state_dir / log).read_text()
    pid = int((tracking_server.state_dir / "mlflow.pid").read_text().split()[0])
    assert password not in Path(f"/proc/{pid}/cmdline").read_text()  # the environment has it


def test_project_settings_file_is_git_ignored():
    ignored = subprocess.run(
        ["git", "check-ignore", "-q", "conf/local/tracking_server.yaml"],
        cwd=paths.project_root(),
    )
    assert ignored.returncode == 0


def test_stop_ends_everything_and_a_restart_keeps_the_runs(tmp_path):
    with running_tracking_server(tmp_path) as server:
        client = mlflow.MlflowClient(server.uri)
        experiment = client.create_experiment("restart")
        run_id = client.create_run(experiment).info.run_id
        client.log_metric(run_id, "loss", 0.25, step=3)
        client.set_terminated(run_id)
        password = server.settings()["password"]
        again = server.script("start")
        assert again.returncode == 0
        assert "postgresql: already running" in again.stdout
        assert "mlflow server: already running" in again.stdout
        moved = server.script("start", "--port", "1")
        assert moved.returncode == 1
        assert moved.stderr == (
            "tracking-server: error: the server runs with other settings (port): "
            "run `scripts/tracking-server stop` first\n"
        )
        postmaster = int((server.state_dir / "postgres" / "postmaster.pid").read_text().split()[0])
        mlflow_pid = int((server.state_dir / "mlflow.pid").read_text().split()[0])

        stopped = server.script("stop")
        assert stopped.stdout == (
            f"mlflow server: stopped (pid {mlflow_pid})\npostgresql: stopped (pid {postmaster})\n"
        )
        assert not _alive(postmaster) and not _alive(mlflow_pid)
        assert _group(mlflow_pid) == []  # its uvicorn workers too
        down = server.script("status")
        assert down.returncode == 3
        assert down.stdout.splitlines()[:2] == ["postgresql: down", "mlflow server: down"]
        assert server.script("stop").stdout == "tracking server: not running\n"

        restarted = server.script("start")
        assert restarted.returncode == 0, restarted.stderr
        assert server.settings()["password"] == password
        run = mlflow.MlflowClient(server.uri).get_run(run_id)
        assert run.info.status == "FINISHED" and run.data.metrics == {"loss": 0.25}


def _alive(pid: int) -> bool:
    """Whether ``pid`` runs (zombies, which only wait for their parent to reap them, do not)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except FileNotFoundError:
        return False
    return state not in ("Z", "X")


def _group(pgid: int) -> list[int]:
    """The live processes of process group ``pgid``."""
    found = []
    for entry in filter(str.isdigit, os.listdir("/proc")):
        try:
            fields = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
        except FileNotFoundError:
            continue  # it ended meanwhile
        if fields[0] not in ("Z", "X") and int(fields[2]) == pgid:
            found.append(int(entry))
    return found


def test_stop_after_the_server_process_was_killed_ends_its_workers(tmp_path):
    with running_tracking_server(tmp_path) as server:
        leader = int((server.state_dir / "mlflow.pid").read_text().split()[0])
        workers = [p for p in _group(leader) if p != leader]
        assert workers  # uvicorn serves in a process of its own
        os.kill(leader, signal.SIGKILL)
        while _alive(leader):
            time.sleep(0.05)
        assert urllib.request.urlopen(f"{server.uri}/health", timeout=10).read() == b"OK"
        status = server.script("status")
        assert status.returncode == 3
        assert status.stdout.splitlines()[1] == "mlflow server: down"
        stopped = server.script("stop")
        assert stopped.stdout.startswith(f"mlflow server: stopped (pid {leader})\n")
        assert _group(leader) == []


@pytest.mark.parametrize("require", [None, "1"])
def test_no_postgres_skips_unless_the_cluster_is_required(tmp_path, monkeypatch, require):
    message = "tracking-server: error: apt-get could not install postgresql (E: no network)\n"
    calls = []

    def script(*args, timeout=300):
        calls.append(args[0])
        return subprocess.CompletedProcess(args, _cluster.NO_POSTGRES, "", message)

    monkeypatch.setattr(_cluster, "run_script", script)
    if require is None:
        monkeypatch.delenv(_cluster.REQUIRE_ENV, raising=False)
    else:
        monkeypatch.setenv(_cluster.REQUIRE_ENV, require)
    expected = pytest.skip.Exception if require is None else pytest.fail.Exception
    with pytest.raises(expected) as caught:
        with _cluster.running_tracking_server(tmp_path):
            pass
    if require is None:
        reason = "PostgreSQL is absent and cannot be installed"
        assert caught.value.msg == f"{reason}: {message.strip()}"
    else:
        assert caught.value.msg == f"scripts/tracking-server start failed (4):\n{message}"
    assert calls == ["start"]  # no settings file was written, so nothing to stop
