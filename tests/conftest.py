"""Shared fixtures: small, seeded tables built by the tests themselves."""

from __future__ import annotations

import os
import subprocess
import sys

import mlflow
import numpy as np
import pyarrow as pa
import pytest

from taskgrasp.data.schemas import GLOVE_N_SENSORS, GLOVE_TRAJECTORIES


def make_glove_table(n_traj: int = 6, frames: int = 50, seed: int = 0) -> pa.Table:
    """A small table with the glove schema: ``n_traj`` ramps of ``frames`` frames each."""
    rng = np.random.default_rng(seed)
    n = n_traj * frames
    traj = np.repeat(np.arange(n_traj), frames)
    frame = np.tile(np.arange(frames, dtype=np.int32), n_traj)
    values = np.clip(
        frame[:, None] / frames + rng.normal(0, 0.01, (n, GLOVE_N_SENSORS)), 0, 1
    ).astype(np.float32)
    arrays = [
        pa.array([f"t{i:03d}" for i in traj]),
        pa.array([f"s{i % 2 + 1:02d}" for i in traj]),
        pa.array(["mug"] * n),
        pa.array(["large_wrap" if i % 2 else "tripod" for i in traj]),
        pa.array((traj % 5).astype(np.int16)),
        pa.array(frame),
        pa.array(frame / 100.0),
        pa.FixedSizeListArray.from_arrays(pa.array(values.ravel()), GLOVE_N_SENSORS),
    ]
    return pa.Table.from_arrays(arrays, schema=GLOVE_TRAJECTORIES)


@pytest.fixture
def glove_table() -> pa.Table:
    return make_glove_table()


class ExperimentRunner:
    """Runs ``experiments/<name>.py`` in a subprocess against stores under one folder.

    Datasets go to ``<root>/datasets`` (:attr:`store`), MLflow to ``<root>/mlflow.db``
    (:attr:`uri`, also set as this process's tracking URI so a test can search the runs), run
    and sweep folders under ``<root>``: the project's own stores are never touched.
    """

    def __init__(self, root):
        from taskgrasp.data.store import DatasetStore

        self.root = root
        self.store = DatasetStore(root / "datasets")
        self.uri = f"sqlite:///{root / 'mlflow.db'}"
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
        proc = subprocess.run(
            [sys.executable, "-m", f"experiments.{name}", *overrides, *folders],
            cwd=paths.project_root(), env=self.env, capture_output=True, text=True, timeout=600,
        )  # fmt: skip
        if check:
            assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
        return proc


@pytest.fixture
def experiment(tmp_path) -> ExperimentRunner:
    """An :class:`ExperimentRunner` with its stores under ``tmp_path``."""
    return ExperimentRunner(tmp_path)
