"""The motion_effort and benchmark_kinematics experiments end to end (small sizes), and their
report section. Temporary MLflow store: the project's store is never touched."""

from __future__ import annotations

import mlflow
import pytest

pytestmark = pytest.mark.slow


def test_motion_effort_and_benchmark_runs_and_report(experiment, tmp_path):
    small = [f"tasks.{task}.params.n=60" for task in ("light_bulb", "hammer", "cup")]
    proc = experiment("motion_effort", *small)
    assert "SYNTHETIC" in proc.stdout and "G1_top_aligned" in proc.stdout
    proc = experiment(
        "benchmark_kinematics",
        "benchmark.waypoints=200",
        "benchmark.repeats=1",
        "benchmark.peer_repeats=1",
    )
    assert "speed-up over roboticstoolbox" in proc.stdout
    (run,) = mlflow.search_runs(experiment_names=["benchmark_kinematics"], output_format="list")
    metrics = run.data.metrics
    assert metrics["peer_feasible_branches"] == metrics["feasible_branches"] >= 1
    assert metrics["q_e_abs_diff"] <= 1e-9 * metrics["q_e"]  # same answer as the peer
    (effort_run,) = mlflow.search_runs(experiment_names=["motion_effort"], output_format="list")
    assert effort_run.data.tags["taskgrasp.data_source"] == "synthetic"
    assert effort_run.data.metrics["grasps_evaluated"] == 18

    from reports.build import build_report

    md_path, _ = build_report(tmp_path / "report", experiment.uri)
    markdown = md_path.read_text()
    assert "## Task motion effort of hand-chosen grasps" in markdown
    assert "SYNTHETIC data made by taskgrasp's generator" in markdown
    assert "| G1_top_aligned" in markdown and "unreachable" in markdown.lower()
    assert "## Benchmark: motion effort of one grasp over 1,000 waypoints" in markdown
