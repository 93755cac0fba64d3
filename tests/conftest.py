"""Shared fixtures: small, seeded tables built by the tests themselves."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import mlflow
import pyarrow as pa
import pytest

from tests._cluster import tracking_server  # noqa: F401 (a fixture: the tests use it by name)
from tests._helpers import make_glove_table
from tests._warm import WarmStarter


@pytest.fixture
def glove_table() -> pa.Table:
    return make_glove_table()


class ExperimentRunner:
    """Runs ``experiments/<name>.py`` in a subprocess against stores under one folder.

    Datasets go to ``<root>/datasets`` (:attr:`store`), MLflow to ``<root>/mlflow.db``
    (:attr:`uri`, also set as this process's tracking URI so a test can search the runs), run
    and sweep folders under ``<root>``: the project's own stores are never touched.

    ``empty_store`` is a migrated MLflow database without runs, copied to ``<root>/mlflow.db``
    so that each experiment test does not migrate its own (seconds of CPU each); without it the
    first experiment creates the store itself. With ``starter`` (a
    :class:`tests._warm.WarmStarter`) each experiment is a process forked from a server that
    has imported MLflow and Hydra once, instead of a cold ``python -m`` (seconds each).
    """

    def __init__(self, root, empty_store=None, starter=None):
        from taskgrasp.data.store import DatasetStore

        self.root = root
        self.starter = starter
        self.store = DatasetStore(root / "datasets")
        self.uri = f"sqlite:///{root / 'mlflow.db'}"
        if empty_store is not None:  # a copy of a migrated, empty MLflow database
            shutil.copyfile(empty_store, root / "mlflow.db")
        self.env = dict(
            os.environ, TASKGRASP_DATASETS=str(root / "datasets"), MLFLOW_TRACKING_URI=self.uri
        )
        mlflow.set_tracking_uri(self.uri)

    def __call__(self, name: str, *overrides: str, check: bool = True):
        """Run one experiment with Hydra overrides; with ``check``, fail on a non-zero exit."""
        from taskgrasp import paths

        # interpolated like the defaults in conf/common.yaml, so their resolution is exercised
        folders = [
            f"hydra.run.dir={self.root}/outputs/${{experiment.name}}/${{now:%H-%M-%S-%f}}",
            f"hydra.sweep.dir={self.root}/multirun/${{experiment.name}}/${{now:%H-%M-%S-%f}}",
        ]
        if self.starter is not None and self.starter.accepts(self.env):
            proc = self.starter.run(f"experiments.{name}", [*overrides, *folders], self.env, 600)
        else:
            proc = subprocess.run(
                [sys.executable, "-m", f"experiments.{name}", *overrides, *folders],
                cwd=paths.project_root(), env=self.env, capture_output=True, text=True,
                timeout=600,
            )  # fmt: skip
        if check:
            assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
        return proc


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
