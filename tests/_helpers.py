"""Test helpers shared between modules, imported as ``tests._helpers`` (never through a
conftest by name: under xdist ``from conftest import`` may resolve to another folder's conftest).

``make_glove_table`` builds the small glove table of the ``glove_table`` fixture; subprocess
scripts of the store tests import it from here too (the project root is on their path).
``ExperimentRunner`` runs experiments against stores under one folder (the ``experiment``
fixtures, and module-scoped runs of the tracking-server tests).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import numpy as np
import pyarrow as pa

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
        import mlflow  # here: the store tests' subprocess scripts import this module too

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
