"""Tracking under faults: killed sweeps, SIGTERM, concurrent and disk-full first setups.

Each test runs a fault of scripts/reliability_probe_tracking.py (the real glove_summary
experiment on a tiny synthetic table, with its stores under ``tmp_path``) and checks that no
run is left RUNNING, no data is lost and every error is one line.

The faults about runs (SIGTERM, kill -9 of a sweep's launcher or worker) start from a copy of
an empty migrated store (``migrated``); the faults about the first setup (two first runs at
once, a full disk) and the broken store make theirs as a new machine does, migrating for real.
"""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow
_SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "reliability_probe_tracking.py"
_spec = importlib.util.spec_from_file_location("reliability_probe_tracking", _SCRIPT)
probe = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(probe)


@pytest.fixture
def migrated(tmp_path, empty_mlflow_store):
    """``tmp_path``, holding a copy of an empty migrated MLflow store where the probe looks."""
    shutil.copyfile(empty_mlflow_store, tmp_path / "mlflow.db")
    return tmp_path


def test_sigterm_to_taskgrasp_run_leaves_no_orphan_and_a_killed_run(migrated):
    result = probe.fault_sigterm_cli(migrated)
    assert result["code"] == 143
    assert not result["orphan"]
    assert result["status"] == "KILLED"
    assert result["running"] == 0 and result["lost"] == "none"


def test_kill_9_of_the_launcher_leaves_no_running_run_after_the_next_run(migrated):
    result = probe.fault_kill_launcher(migrated)
    assert result["workers_gone"]  # the loky workers die with their launcher
    assert result["follow"].returncode == 0
    assert result["statuses"]["parent"] == ["KILLED"]
    assert "parent" in result["reaped"]  # by the next run (or a job started after the kill)
    assert "RUNNING" not in result["statuses"]["child"]
    assert result["running"] == 0 and result["lost"] == "none"


def test_kill_9_of_one_worker_leaves_no_running_run(migrated):
    result = probe.fault_kill_worker(migrated)
    assert result["workers_gone"]
    assert result["statuses"]["parent"] == ["FAILED"]
    assert "KILLED" in result["statuses"]["child"]
    assert result["running"] == 0 and result["lost"] == "none"


def test_two_first_runs_at_once_on_an_empty_database_both_succeed(tmp_path):
    result = probe.fault_concurrent_first_setup(tmp_path, rounds=3)
    assert result["codes"] == [0] * 6, result["outcome"]
    assert result["lost"] == "none"


@pytest.mark.skipif(not probe.enospc_supported(), reason="needs unshare -rm to mount a tmpfs")
def test_disk_full_during_the_first_setup_leaves_the_store_usable(tmp_path):
    result = probe.fault_enospc_first_setup(tmp_path)
    assert result["first"] == "1"
    assert len(result["first_err"]) == 1
    assert result["first_err"][0].startswith("taskgrasp: error: cannot create the MLflow store")
    assert "mlflow.db" not in result["listing"]  # nothing half-migrated in place
    assert result["second"] == "0" and result["runs_status"] == "FINISHED"


def test_each_bad_override_is_one_line_and_exit_2(tmp_path):
    result = probe.fault_bad_overrides(tmp_path)
    keys = {o: o.split("=")[0] for o in probe.BAD_OVERRIDES}
    for override, (code, err) in result["lines"].items():
        assert code == 2 and len(err) == 1, (override, err)
        assert err[0].startswith(f"taskgrasp: error: {keys[override]}")
    assert result["running"] == 0


def test_a_broken_store_is_one_line_naming_the_database(tmp_path):
    result = probe.fault_broken_store(tmp_path)
    assert result["code"] == 1 and len(result["err"]) == 1
    assert str(tmp_path / "mlflow.db") in result["err"][0] and "mv " in result["err"][0]
