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
