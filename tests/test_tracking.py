"""MLflow helpers: param flattening and the tracking-store precedence."""

from __future__ import annotations

from experiments._tracking import flatten, tracking_uri


def test_flatten_gives_dotted_valid_keys():
    config = {
        "dataset": {"name": "glove", "params": {"n_trials": 5, "rate_hz": 100.0}},
        "sensors": ["thumb_mp", "index_mp"],
        "grid": [{"a": 1}, {"a": 2}],
        "weird key!": None,
        "empty": {},
    }
    assert flatten(config) == {
        "dataset.name": "glove",
        "dataset.params.n_trials": "5",
        "dataset.params.rate_hz": "100.0",
        "sensors": '["thumb_mp", "index_mp"]',
        "grid.0.a": "1",
        "grid.1.a": "2",
        "weird key_": "None",
        "empty": "{}",
    }


def test_long_values_are_cut_to_mlflow_limit():
    assert len(flatten({"x": "y" * 10_000})["x"]) == 6000


def test_tracking_uri_precedence(monkeypatch, tmp_path):
    monkeypatch.setenv("TASKGRASP_ROOT", str(tmp_path))
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    assert tracking_uri(None) == f"sqlite:///{tmp_path / 'mlruns' / 'mlflow.db'}"
    monkeypatch.setenv("MLFLOW_TRACKING_URI", "http://example.invalid:5000")
    assert tracking_uri(None) == "http://example.invalid:5000"
    assert tracking_uri("http://127.0.0.1:5000") == "http://127.0.0.1:5000"


def test_sqlite_store_keeps_artifacts_beside_the_database(tmp_path):
    import mlflow

    from experiments._tracking import experiment_id

    mlflow.set_tracking_uri(f"sqlite:///{tmp_path / 'store' / 'mlflow.db'}")
    (tmp_path / "store").mkdir()
    experiment = mlflow.get_experiment(experiment_id("probe"))
    assert experiment.artifact_location == (tmp_path / "store" / "artifacts" / "probe").as_uri()
    assert experiment_id("probe") == experiment.experiment_id


# -- reliability: early config checks, owner tags and reaping, the first SQLite setup --------

import os  # noqa: E402
import sqlite3  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402

import pytest  # noqa: E402

from experiments import _tracking  # noqa: E402


@pytest.mark.parametrize(
    ("config", "start"),
    [
        ({"summary": {"max_per_type": "abc"}}, "summary.max_per_type='abc' must be a positive"),
        ({"summary": {"sensors": 5}}, "summary.sensors=5 must be a list of names"),
        ({"dataset": {"name": "glove", "version": "banana", "kind": "k"}}, "dataset.version:"),
        ({"dataset": {"name": "../../etc", "version": "1.0.0", "kind": "k"}}, "dataset.name:"),
        ({"recorded": {"name": "twc", "version": "1.0", "builder": "b"}}, "recorded.version:"),
        ({"seed": 1.5}, "seed=1.5 must be an integer"),
    ],
)
def test_bad_config_values_name_the_key(config, start):
    with pytest.raises(_tracking.ConfigError) as err:
        _tracking.validate_config(config)
    assert str(err.value).startswith(start) and "\n" not in str(err.value)


def test_good_config_passes():
    _tracking.validate_config(
        {
            "seed": 0,
            "summary": {"max_per_type": 4, "sensors": ["thumb_mp"]},
            "dataset": {"name": "glove_trajectories", "version": "1.0.0", "kind": "k"},
            "latest": {"name": "twc", "version": None, "kind": "k"},
        }
    )


def test_process_start_tells_a_dead_pid_and_a_live_one():
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    assert _tracking.process_start(proc.pid) is None
    assert _tracking.process_start(os.getpid()) == _tracking.owner_tags()["taskgrasp.pid_start"]


def test_reaping_kills_runs_of_dead_and_reused_pids_only(tmp_path):
    import mlflow

    mlflow.set_tracking_uri(_tracking.prepare_store(f"sqlite:///{tmp_path / 'mlflow.db'}"))
    client = mlflow.MlflowClient()
    experiment = _tracking.experiment_id("probe")
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    me = _tracking.owner_tags()
    owners = {
        "dead": dict(me, **{"taskgrasp.pid": str(dead.pid)}),
        "reused": dict(me, **{"taskgrasp.pid_start": str(int(me["taskgrasp.pid_start"]) - 1)}),
        "alive": me,
        "other_host": dict(me, **{"taskgrasp.host": "elsewhere", "taskgrasp.pid": str(dead.pid)}),
        "untagged": {},
    }
    ids = {k: client.create_run(experiment, tags=t).info.run_id for k, t in owners.items()}
    assert sorted(_tracking.reap_runs(client)) == sorted([ids["dead"], ids["reused"]])
    status = {k: client.get_run(i).info.status for k, i in ids.items()}
    assert status == {
        "dead": "KILLED", "reused": "KILLED", "alive": "RUNNING",
        "other_host": "RUNNING", "untagged": "RUNNING",
    }  # fmt: skip
    reaped = client.get_run(ids["dead"])
    assert reaped.info.end_time is not None
    assert f"process {dead.pid}" in reaped.data.tags["taskgrasp.reaped"]


_SETUP = "import sys; from experiments._tracking import prepare_store; prepare_store(sys.argv[1])"


def test_concurrent_first_setups_of_one_database_both_succeed(tmp_path):
    from mlflow.store.db.utils import _get_latest_schema_revision

    for round_ in range(3):
        uri = f"sqlite:///{tmp_path / str(round_) / 'mlflow.db'}"
        procs = [
            subprocess.Popen([sys.executable, "-c", _SETUP, uri], stderr=subprocess.PIPE)
            for _ in range(2)
        ]
        assert [p.wait() for p in procs] == [0, 0], [p.stderr.read() for p in procs]
        with sqlite3.connect(tmp_path / str(round_) / "mlflow.db") as db:
            assert db.execute("select version_num from alembic_version").fetchall() == [
                (_get_latest_schema_revision(),)
            ]


def test_disk_full_mid_migration_leaves_no_database(tmp_path, monkeypatch):
    """ENOSPC injected after the first migrations: no db in place, the next setup works."""
    import alembic.command

    upgrade = alembic.command.upgrade

    def partial_upgrade(config, revision):
        upgrade(config, "0a8213491aaa")  # a few revisions in, then the disk is "full"
        raise sqlite3.OperationalError("database or disk is full")

    monkeypatch.setattr(alembic.command, "upgrade", partial_upgrade)
    database = tmp_path / "mlflow.db"
    with pytest.raises(_tracking.TrackingStoreError) as err:
        _tracking.prepare_store(f"sqlite:///{database}")
    message = str(err.value)
    assert message.startswith(f"cannot create the MLflow store {database}: database or disk")
    assert not database.exists() and os.listdir(tmp_path) == ["mlflow.db.lock"]
    monkeypatch.setattr(alembic.command, "upgrade", upgrade)
    _tracking.prepare_store(f"sqlite:///{database}")
    _tracking._check_database(database)


def test_a_foreign_database_is_one_line_with_the_fix(tmp_path):
    database = tmp_path / "mlflow.db"
    with sqlite3.connect(database) as db:
        db.execute("create table _alembic_tmp_experiments (x integer)")
    with pytest.raises(_tracking.TrackingStoreError) as err:
        _tracking.prepare_store(f"sqlite:///{database}")
    assert f"mv {database} {database}.broken" in str(err.value)


def test_a_signal_while_the_run_is_created_is_held_until_armed():
    import os
    import signal
    import time

    from experiments._tracking import RunInterrupted, _signals_raise

    with _signals_raise() as arm:
        os.kill(os.getpid(), signal.SIGTERM)  # as if inside mlflow.start_run
        time.sleep(0.05)  # the handler has run: held, not raised
        with pytest.raises(RunInterrupted) as held:
            arm()
    assert held.value.signum == signal.SIGTERM
    with _signals_raise() as arm:
        arm()
        with pytest.raises(RunInterrupted) as at_once:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1.0)
    assert at_once.value.signum == signal.SIGINT
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # handlers restored
