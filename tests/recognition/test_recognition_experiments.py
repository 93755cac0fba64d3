"""recognition_cv and benchmark_recognition end to end on a small temporary dataset.

Run in subprocesses against a temporary dataset store and MLflow store (the project's own
stores are never touched).
"""

from __future__ import annotations

import io

import mlflow
import numpy as np
import pandas as pd
import pytest

from taskgrasp.data.manifest import Provenance
from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories

pytestmark = pytest.mark.slow
NAME = "glove_trajectories"


@pytest.fixture
def run(experiment):
    """The experiment runner with a small synthetic glove dataset in its store."""
    table = generate_glove_trajectories(
        GloveSynthConfig(n_subjects=2, n_trials=1), np.random.default_rng(0)
    )
    experiment.store.write(
        NAME, "1.0.0", table, kind=NAME, provenance=Provenance("test", "synthetic")
    )
    return experiment


def _table(run_id: str, name: str) -> pd.DataFrame:
    text = mlflow.artifacts.load_text(f"runs:/{run_id}/tables/{name}.csv")
    return pd.read_csv(io.StringIO(text))


def test_recognition_cv_single_run_logs_table2_and_figures(run, tmp_path):
    run(
        "recognition_cv",
        "recognition.protocols=[unknown_users,unknown_sessions]",
        "recognition.methods=[lpp_hausdorff_prep,lda_final_pose_knn]",
        "recognition.n_jobs=1", "recognition.figure_protocol=unknown_users",
    )  # fmt: skip
    (child,) = mlflow.search_runs(experiment_names=["recognition_cv"], output_format="list")
    metrics = child.data.metrics
    for method in ("lpp_hausdorff_prep", "lda_final_pose_knn"):
        acc = metrics[f"unknown_users.{method}.accuracy"]
        assert metrics[f"unknown_users.{method}.ci_low"] <= acc
        assert acc <= metrics[f"unknown_users.{method}.ci_high"]
    assert not any(k.startswith("unknown_sessions.") for k in metrics)  # no sessions: no score
    notes = mlflow.artifacts.load_text(f"runs:/{child.info.run_id}/notes/recognition_cv.md")
    assert "unknown_sessions: not evaluated" in notes and "carry no session" in notes
    t2 = _table(child.info.run_id, "recognition_table")
    assert t2["data"].tolist() == ["synthetic"]
    assert t2["dissertation: our approach (trajectories)"].tolist() == ["61%"]
    dropped = _table(child.info.run_id, "dropped_channels")
    assert set(dropped["method"]) == {"lpp_hausdorff_prep", "lda_final_pose_knn"}
    assert (_table(child.info.run_id, "type_mapping")["barrett_type"].nunique()) == 5
    artifacts = {a.path for a in mlflow.MlflowClient().list_artifacts(child.info.run_id, "figures")}
    assert {"figures/per_type_rates.png", "figures/lpp_embedding_3d.png",
            "figures/confusion_matrices.png"} <= artifacts  # fmt: skip
    from reports.build import build_report

    md_path, _ = build_report(tmp_path / "report", run.uri)
    markdown = md_path.read_text()
    assert "## Grasp-type recognition from glove trajectories" in markdown
    assert "SYNTHETIC" in markdown


def test_recognition_cv_sweep_gives_one_child_per_method(run):
    run(
        "recognition_cv", "--multirun", "recognition.protocols=[unknown_users]",
        "recognition.methods=[lda_final_pose],[lda_final_pose_knn]", "recognition.n_jobs=1",
    )  # fmt: skip
    runs = mlflow.search_runs(experiment_names=["recognition_cv"], output_format="list")
    children = [r for r in runs if r.data.tags.get("taskgrasp.sweep") == "child"]
    assert len(runs) == 3 and len(children) == 2
    keys = sorted(k for r in children for k in r.data.metrics if k.endswith(".accuracy"))
    assert keys == ["unknown_users.lda_final_pose.accuracy",
                    "unknown_users.lda_final_pose_knn.accuracy"]  # fmt: skip


def test_benchmark_recognition_small(run):
    proc = run(
        "benchmark_recognition", "benchmark.n_trajectories=40", "benchmark.frames=30",
        "benchmark.scipy_subset=10", "benchmark.lpp_frames=2000",
        "benchmark.lpp_scaling=[1000]", "benchmark.repeats=1",
    )  # fmt: skip
    (child,) = mlflow.search_runs(experiment_names=["benchmark_recognition"], output_format="list")
    assert child.data.metrics["hausdorff_exact"] == 1.0
    assert child.data.metrics["hausdorff_speedup_glove"] > 0
    lpp = _table(child.info.run_id, "lpp_benchmark")
    assert lpp["frames"].tolist() == [1000, 2000]
    assert "speedup" in proc.stdout
