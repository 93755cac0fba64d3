"""The motion_effort and benchmark_kinematics experiments end to end (small sizes), and their
report section. Temporary MLflow store: the project's store is never touched."""

from __future__ import annotations

import os
import subprocess
import sys

import mlflow
import pytest

from taskgrasp import paths

pytestmark = pytest.mark.slow


def _run(tmp_path, name, *overrides):
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    mlflow.set_tracking_uri(uri)
    env = dict(os.environ, MLFLOW_TRACKING_URI=uri)
    command = [
        sys.executable,
        "-m",
        f"experiments.{name}",
        *overrides,
        f"hydra.run.dir={tmp_path}/outputs/{name}",
    ]
    proc = subprocess.run(
        command, cwd=paths.project_root(), env=env, capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc, uri


def test_motion_effort_and_benchmark_runs_and_report(tmp_path):
    small = [f"tasks.{task}.params.n=60" for task in ("light_bulb", "hammer", "cup")]
    proc, uri = _run(tmp_path, "motion_effort", *small)
    assert "SYNTHETIC" in proc.stdout and "G1_top_aligned" in proc.stdout
    proc, _ = _run(
        tmp_path,
        "benchmark_kinematics",
        "benchmark.waypoints=200",
        "benchmark.repeats=1",
        "benchmark.peer_repeats=1",
    )
    assert "speed-up over roboticstoolbox" in proc.stdout
    mlflow.set_tracking_uri(uri)
    (run,) = mlflow.search_runs(experiment_names=["benchmark_kinematics"], output_format="list")
    metrics = run.data.metrics
    assert metrics["peer_feasible_branches"] == metrics["feasible_branches"] >= 1
    assert metrics["q_e_abs_diff"] <= 1e-9 * metrics["q_e"]  # same answer as the peer
    (effort_run,) = mlflow.search_runs(experiment_names=["motion_effort"], output_format="list")
    assert effort_run.data.tags["taskgrasp.data_source"] == "synthetic"
    assert effort_run.data.metrics["grasps_evaluated"] == 18

    from reports.build import build_report

    md_path, _ = build_report(tmp_path / "report", uri)
    markdown = md_path.read_text()
    assert "## Task motion effort of hand-chosen grasps" in markdown
    assert "SYNTHETIC data made by taskgrasp's generator" in markdown
    assert "| G1_top_aligned" in markdown and "unreachable" in markdown.lower()
    assert "## Benchmark: motion effort of one grasp over 1,000 waypoints" in markdown
