"""The README's path for a researcher's own glove recordings, end to end (issue #16).

A folder of header-less, recorded-like files (SYNTHETIC: written by the project's fixture
generator, 23 channels, 2 IMUs, 2 sessions, a session-pinned, a stuck and a two-level channel,
gaps, mixed delimiters) goes through exactly the documented commands:
``taskgrasp datasets import-glove`` then ``taskgrasp run recognition_cv`` with the session
protocols and model selection, then the report. The import and the first run call the
command's ``main(argv)`` in this process (the run still starts the experiment as its own
process); the second run is the installed ``taskgrasp`` executable in a subprocess, so the
path is covered end to end from the shell without paying every command's start-up.
"""

from __future__ import annotations

import io
import os
import shutil
import subprocess
import sys

import mlflow
import numpy as np
import pandas as pd
import pytest

from taskgrasp import cli, paths
from taskgrasp.recognition.recorded_fixture import (
    PINNED,
    STUCK,
    SWITCH,
    FixtureConfig,
    write_recorded_like,
)

pytestmark = pytest.mark.slow

PROTOCOLS = "recognition.protocols=[known_objects,unknown_sessions,session_transfer]"
METHODS = "recognition.methods=[lpp_hausdorff,raw_hausdorff,screen_raw_hausdorff]"


def _taskgrasp(env, *argv) -> subprocess.CompletedProcess:
    command = [os.path.join(os.path.dirname(sys.executable), "taskgrasp"), *argv]
    proc = subprocess.run(command, cwd=paths.project_root(), env=env, capture_output=True,
                          text=True, timeout=900)  # fmt: skip
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc


def _table(run_id: str, name: str) -> pd.DataFrame:
    text = mlflow.artifacts.load_text(f"runs:/{run_id}/tables/{name}.csv")
    return pd.read_csv(io.StringIO(text))


@pytest.fixture
def stores(tmp_path, empty_mlflow_store, monkeypatch):
    """The environment of the commands: a dataset store and a (copied, empty) MLflow store under
    ``tmp_path``; the tracking URI is restored afterwards, so no later test sees this store."""
    shutil.copyfile(empty_mlflow_store, tmp_path / "mlflow.db")
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    before = os.environ.get("MLFLOW_TRACKING_URI")
    monkeypatch.setenv("TASKGRASP_DATASETS", str(tmp_path / "datasets"))
    monkeypatch.setenv("MLFLOW_TRACKING_URI", uri)  # for the in-process commands' children
    mlflow.set_tracking_uri(uri)
    yield uri
    mlflow.set_tracking_uri(before)


def test_a_folder_of_recordings_to_table2_through_the_documented_commands(tmp_path, stores, capsys):
    fixture = write_recorded_like(
        tmp_path / "recordings", np.random.default_rng(3), FixtureConfig(n_per_class_session=4)
    )
    assert cli.main(fixture.import_argv("my_glove")) == 0
    imported = capsys.readouterr().out
    assert "imported 48 files (0 skipped) as my_glove@1.0.0 (kind glove_recordings" in imported
    lines = [x for x in imported.splitlines() if x.startswith("screening: ")]
    flagged = {x.split(": ")[1]: x.split(": ")[2] for x in lines}
    assert flagged == {PINNED: "session_confounded", STUCK: "stuck", SWITCH: "two_level"}

    common = ("run", "recognition_cv", "dataset.name=my_glove", "dataset.version=1.0.0",
              PROTOCOLS, METHODS, "recognition.n_jobs=1")  # fmt: skip
    assert cli.main([*common, f"hydra.run.dir={tmp_path}/outputs/plain"]) == 0
    _taskgrasp(dict(os.environ), *common, "recognition.exclude_channels=flagged",
               "selection.enabled=true", "selection.outer=[session_transfer]",
               f"hydra.run.dir={tmp_path}/outputs/run")  # fmt: skip
    plain, run = mlflow.search_runs(experiment_names=["recognition_cv"], output_format="list",
                                    order_by=["attributes.start_time ASC"])  # fmt: skip
    rid = run.info.run_id
    data = _table(rid, "recognition_data").set_index("field")["value"]
    assert data["source"] == "synthetic" and data["label kind"] == "object"
    assert data["classes"].startswith("6: ") and data["channels"].startswith("20: thumb_mp")
    assert data["excluded channels"].startswith(f"3: {SWITCH}, {PINNED}, {STUCK} (flagged")

    # both sessions hold every object: no fold misses a class, so every ceiling is 1
    folds = _table(rid, "recognition_folds")
    transfer = folds[(folds.protocol == "session_transfer") & (folds.fold != "all")]
    assert sorted(zip(transfer.train, transfer.test, strict=True)) == [
        ("20240312", "20240319"), ("20240319", "20240312")]  # fmt: skip
    assert (folds.max_accuracy == 1.0).all() and folds.missing_classes.isna().all()

    scores = {r.info.run_id: _table(r.info.run_id, "recognition_scores")
              .set_index(["protocol", "method"])["accuracy"] for r in (plain, run)}  # fmt: skip
    assert all(len(s) == 9 for s in scores.values())  # 3 protocols x 3 methods, none lost
    # a channel pinned in one session misleads every fold trained on the other session (its
    # training part sees it vary); left out of every fold, session transfer recovers
    before, after = scores[plain.info.run_id], scores[rid]
    for method in ("raw_hausdorff", "screen_raw_hausdorff"):
        assert after[("session_transfer", method)] > before[("session_transfer", method)] + 0.2
    table2 = _table(rid, "recognition_table")
    assert set(table2["dissertation: our approach (trajectories)"]) == {"-"}  # object labels
    summary = _table(rid, "selection_summary").iloc[0]
    assert summary["outer protocol"].startswith("train on one session, test on another")
    assert summary.filter(like="dissertation config").str.endswith("]").all()  # a rate + CI

    from reports.build import build_report

    markdown = build_report(tmp_path / "report", stores)[0].read_text()
    assert "Table 2, newest finished run of (dataset my_glove@1.0.0" in markdown
    assert "20: thumb_mp" in markdown and "SYNTHETIC" in markdown
