"""Shared fixtures: small, seeded tables built by the tests themselves."""

from __future__ import annotations

import os

import mlflow
import pyarrow as pa
import pytest

from tests._cluster import tracking_server  # noqa: F401 (a fixture: the tests use it by name)
from tests._helpers import ExperimentRunner, make_glove_table
from tests._warm import WarmStarter


@pytest.fixture
def glove_table() -> pa.Table:
    return make_glove_table()


@pytest.fixture(scope="session")
def empty_mlflow_store(tmp_path_factory):
    """A freshly created and migrated MLflow SQLite database, made once per test process.

    Made by the experiments' own :func:`experiments._tracking.prepare_store` (whose first-run
    creation tests/test_tracking.py tests), so a copy is what an experiment's first run makes.
    """
    from experiments._tracking import prepare_store

    database = tmp_path_factory.mktemp("empty_mlflow") / "mlflow.db"
    prepare_store(f"sqlite:///{database}")
    return database


@pytest.fixture(scope="session")
def warm_starter():
    """The :class:`tests._warm.WarmStarter` of this test process (started on first use)."""
    from taskgrasp import paths

    starter = WarmStarter(paths.project_root())
    yield starter
    starter.close()


@pytest.fixture
def experiment(tmp_path, empty_mlflow_store, warm_starter):
    """An :class:`ExperimentRunner` with its stores under ``tmp_path`` (MLflow's copied empty).

    The tracking URI it sets (in mlflow and ``$MLFLOW_TRACKING_URI``) is restored afterwards, so
    no later test sees this test's store.
    """
    before = os.environ.get("MLFLOW_TRACKING_URI")
    yield ExperimentRunner(tmp_path, empty_mlflow_store, warm_starter)
    mlflow.set_tracking_uri(before)


@pytest.fixture
def fresh_experiment(tmp_path, warm_starter):
    """An :class:`ExperimentRunner` whose first experiment creates the MLflow store itself."""
    before = os.environ.get("MLFLOW_TRACKING_URI")
    yield ExperimentRunner(tmp_path, starter=warm_starter)
    mlflow.set_tracking_uri(before)
