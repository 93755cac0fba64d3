"""recognition_cv and benchmark_recognition end to end on a small temporary dataset.

Run in subprocesses against a temporary dataset store and MLflow store (the project's own
stores are never touched).
"""

from __future__ import annotations

import io

import mlflow
import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.compute as pc
import pytest

from taskgrasp.data.manifest import Provenance
from taskgrasp.recognition.glove_synth import GloveSynthConfig, generate_glove_trajectories
from tests.recognition.recorded_tables import SENSORS, recorded_like_table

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
    assert "## Recognition from glove trajectories" in markdown
    assert "SYNTHETIC" in markdown
    data = _table(child.info.run_id, "recognition_data").set_index("field")["value"]
    assert data["label kind"] == "grasp_type" and data["channels"].startswith("14: thumb_")


def test_recognition_cv_on_an_imported_23_channel_dataset_keeps_every_cell(experiment, tmp_path):
    table = recorded_like_table(np.random.default_rng(0), n_per_class=4, frames=20)
    # session s1 holds 3 of the 6 objects only: trained on s1, 3 classes are never seen
    dropped = pc.and_(pc.equal(table["session"], "s1"),
                      pc.is_in(table["object"], pa.array(["ball", "bottle", "key"])))  # fmt: skip
    table = table.filter(pc.invert(dropped))
    provenance = Provenance("test", "imported")
    experiment.store.write("my_glove", "1.0.0", table, kind="glove_recordings",
                           schema=table.schema, provenance=provenance)  # fmt: skip
    common = ("dataset.name=my_glove", "dataset.version=1.0.0", "recognition.n_jobs=1",
              "recognition.methods=[raw_hausdorff,screen_raw_hausdorff,lda_final_pose_knn]",
              "recognition.figure_protocol=session_transfer")  # fmt: skip
    experiment("recognition_cv", *common,
               "recognition.protocols=[unknown_sessions,session_transfer,unknown_users]",
               "selection.enabled=true", "selection.outer=[session_transfer]",
               "selection.candidates=[{name: dissertation, method: lpp_hausdorff, params: "
               "{frame_stride: 2}}, {name: screen_raw, method: raw_hausdorff, params: "
               "{screen: true}}]")  # fmt: skip
    experiment("recognition_cv", *common, "recognition.protocols=[known_objects_kfold]",
               "protocols.known_objects_kfold.n_splits=4")  # fmt: skip
    runs = mlflow.search_runs(experiment_names=["recognition_cv"], output_format="list",
                              order_by=["attributes.start_time ASC"])  # fmt: skip
    first, second = (r.info.run_id for r in runs)
    data = _table(first, "recognition_data").set_index("field")["value"]
    assert data["label kind"] == "object" and data["source"] == "imported"
    assert data["channels"] == f"23: {', '.join(SENSORS)}"
    assert data["classes"].startswith("6: ")
    folds = _table(first, "recognition_folds").set_index(["protocol", "fold"])
    # trained on s1 (3 objects, 12 recordings), tested on s2 (24 recordings, 12 unseen)
    s1_to_s2 = folds.loc[("session_transfer", "0")]
    assert (s1_to_s2["train"], s1_to_s2["test"]) == ("s1", "s2")
    assert s1_to_s2["missing_classes"] == "ball;bottle;key"
    assert s1_to_s2["max_accuracy"] == pytest.approx(0.5)
    assert folds.loc[("session_transfer", "all"), "max_accuracy"] == pytest.approx(24 / 36)
    t2 = _table(first, "recognition_table").set_index("protocol")
    assert list(t2.index) == [
        "leave one session out, 2 folds",
        "train on one session, test on another (every ordered pair), 2 folds",
    ]
    assert set(t2["dissertation: our approach (trajectories)"]) == {"-"}  # objects: no 61 %
    assert set(t2["classes"]) == {"6 (object)"}
    notes = _table(first, "recognition_notes")
    assert any("unknown_users" == p and "only 1 subject" in n
               for p, n in zip(notes["protocol"], notes["note"], strict=True))  # fmt: skip
    capped = notes[notes["method"] == "lda_final_pose_knn"]["note"].tolist()
    assert "fold 1: LDA dimension capped at 2 (asked 3): the training part has 3 classes" in (
        " ".join(capped)
    )
    screening = _table(first, "channel_screening").set_index("channel")
    assert screening.loc["palm_arch", "flag"] == "session_confounded"
    summary = _table(first, "selection_summary")
    assert "dissertation config (LPP(3) + Hausdorff 5-NN)" in summary
    # the second run (another protocol set) keeps the first one's table in the history
    history = _table(second, "recognition_history")
    assert history["run"].tolist()[:1] == [second[:12]] and first[:12] in set(history["run"])
    assert len(history) == 3
    assert history["protocol"].tolist()[0] == "stratified 4-fold, 4 folds"
    from reports.build import build_report

    md_path, _ = build_report(tmp_path / "report", experiment.uri)
    markdown = md_path.read_text()
    assert "imported third-party data" in markdown and "palm_arch" in markdown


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
