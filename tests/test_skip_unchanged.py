"""``skip_unchanged``: a run whose fingerprint equals the newest finished run's is not made.

The experiment runs in subprocesses against temporary dataset and MLflow stores (conftest's
``experiment`` runner); the report is built from the same temporary store.
"""

from __future__ import annotations

import re
import shutil

import mlflow
import pyarrow.compute as pc
import pytest

from experiments import _tracking
from taskgrasp import cli
from taskgrasp.data.manifest import Provenance

NAME = "glove_trajectories"


def _runs(experiment="glove_summary"):
    return mlflow.search_runs(experiment_names=[experiment], output_format="list")


def _report(tmp_path, uri, folder):
    from reports.build import build_report

    md_path, _ = build_report(tmp_path / folder, uri)
    text = md_path.read_text()
    return re.sub(r"^Built .*$", "", text, flags=re.M)  # the build time is the only difference


def _publish(runner, table):
    return runner.store.write(
        NAME, "1.0.0", table, kind=NAME, provenance=Provenance("test", "synthetic")
    ).digest


@pytest.mark.slow
def test_second_run_reuses_the_first_and_a_change_runs_again(experiment, glove_table, tmp_path):
    digest = _publish(experiment, glove_table)
    first = experiment("glove_summary", "skip_unchanged=true")
    assert "running (no finished full run yet)" in first.stdout
    (run,) = _runs()
    tags = run.data.tags
    assert tags[_tracking.PROFILE_TAG] == "full"
    assert re.fullmatch(r"[0-9a-f]{64}", tags[_tracking.FINGERPRINT_TAG])
    assert tags[_tracking.READ_TAG] == f"{NAME}@1.0.0"
    assert tags[f"taskgrasp.dataset.{NAME}.digest"] == digest
    report_before = _report(tmp_path, experiment.uri, "before")
    assert run.info.run_id in report_before

    again = experiment("glove_summary", "skip_unchanged=true")
    lines = [line for line in again.stdout.splitlines() if line.startswith("taskgrasp:")]
    assert len(lines) == 1, again.stdout
    assert lines[0].startswith(f"taskgrasp: glove_summary unchanged: reused run {run.info.run_id} ")
    assert tags[_tracking.FINGERPRINT_TAG][:12] in lines[0] and "no new run" in lines[0]
    assert "logged to run" not in again.stdout  # the experiment's own last line: it did not run
    assert [r.info.run_id for r in _runs()] == [run.info.run_id]  # no new run
    assert _report(tmp_path, experiment.uri, "after") == report_before

    # the same values given explicitly compose the same config: reused
    experiment("glove_summary", "skip_unchanged=true", "summary.max_per_type=4")
    assert len(_runs()) == 1
    # an override that changes the config: runs again, then that run is reused
    changed = experiment("glove_summary", "skip_unchanged=true", "summary.max_per_type=2")
    assert f"its config changed since the newest run {run.info.run_id[:12]}" in changed.stdout
    assert len(_runs()) == 2
    experiment("glove_summary", "skip_unchanged=true", "summary.max_per_type=2")
    assert len(_runs()) == 2
    # back to the defaults: the newest run (the one the report shows) has max_per_type=2,
    # so the default run is made again rather than reusing the older run
    experiment("glove_summary", "skip_unchanged=true")
    assert len(_runs()) == 3
    # without the flag, every call runs
    experiment("glove_summary")
    assert len(_runs()) == 4


@pytest.mark.slow
def test_a_changed_dataset_digest_runs_again(experiment, glove_table):
    _publish(experiment, glove_table)
    experiment("glove_summary", "skip_unchanged=true")
    # the same version rebuilt with other content (by hand: versions are immutable)
    shutil.rmtree(experiment.root / "datasets" / NAME / "v1.0.0")
    # other content: the table without its first recording (not ``from conftest import``:
    # under xdist that name may resolve to another folder's conftest)
    ids = glove_table.column("trajectory_id")
    _publish(experiment, glove_table.filter(pc.not_equal(ids, ids[0])))
    proc = experiment("glove_summary", "skip_unchanged=true")
    assert "its datasets changed since the newest run" in proc.stdout
    assert len(_runs()) == 2


def _fake_run(client, experiment_id, profile, start):
    tags = {"taskgrasp.sweep": "single"}
    if profile is not None:
        tags[_tracking.PROFILE_TAG] = profile
    run = client.create_run(experiment_id, start_time=start, tags=tags)
    client.set_terminated(run.info.run_id, "FINISHED", end_time=start + 1)
    return run.info.run_id


def test_report_never_shows_a_quick_run(tmp_path):
    from reports.build import build_report

    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    mlflow.set_tracking_uri(_tracking.prepare_store(uri))
    client = mlflow.MlflowClient()
    exp = client.create_experiment("coverage_curves")
    legacy = _fake_run(client, exp, None, 1_000)  # made before profiles: a full run
    full = _fake_run(client, exp, "full", 2_000)
    quick = _fake_run(client, exp, "quick", 3_000)  # the newest
    assert _tracking.newest_finished_run("coverage_curves").info.run_id == full
    assert _tracking.newest_finished_run("coverage_curves", "quick").info.run_id == quick
    text = build_report(tmp_path / "full", uri)[0].read_text()
    assert f"Run `{full}`" in text and quick not in text and legacy not in text
    assert "QUICK" not in text
    text = build_report(tmp_path / "quick", uri, profile="quick")[0].read_text()
    assert f"Run `{quick}`" in text and full not in text
    assert "QUICK SMOKE RUNS" in text
    # only quick runs: the full report shows none
    client.delete_run(full)
    client.delete_run(legacy)
    text = build_report(tmp_path / "full2", uri)[0].read_text()
    assert quick not in text and "_Not run yet: `taskgrasp run coverage_curves`._" in text


def test_quick_profile_has_its_own_local_store(tmp_path, monkeypatch):
    monkeypatch.setenv("TASKGRASP_ROOT", str(tmp_path))
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    assert _tracking.tracking_uri(None) == f"sqlite:///{tmp_path / 'mlruns' / 'mlflow.db'}"
    quick = _tracking.tracking_uri(None, "quick")
    assert quick == f"sqlite:///{tmp_path / 'mlruns' / 'quick' / 'mlflow.db'}"
    assert _tracking.tracking_uri("http://h:5000", "quick") == "http://h:5000"  # named: wins


def test_cli_passes_skip_unchanged_as_a_config_value(monkeypatch):
    seen = []

    class Child:
        def __init__(self, command, cwd):
            seen.append(command)

        def wait(self):
            return 0

    monkeypatch.setattr(cli.subprocess, "Popen", Child)
    assert cli.main(["run", "glove_summary", "--skip-unchanged", "seed=1"]) == 0
    assert cli.main(["run", "--skip-unchanged", "glove_summary"]) == 0
    assert cli.main(["run", "glove_summary", "profile=quick"]) == 0
    assert [c[2:] for c in seen] == [
        ["experiments.glove_summary", "seed=1", "skip_unchanged=true"],
        ["experiments.glove_summary", "skip_unchanged=true"],
        ["experiments.glove_summary", "profile=quick"],
    ]
    code = cli.main(["run", "glove_summary", "--skip-unchanged", "--multirun", "seed=1,2"])
    assert code == cli.EXIT_USAGE and len(seen) == 3
