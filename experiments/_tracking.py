"""MLflow plumbing shared by the experiments (the library itself never imports MLflow).

- Tracking store: ``tracking.uri`` from the config, else ``$MLFLOW_TRACKING_URI``, else the
  project's SQLite store ``<project>/mlruns/mlflow.db`` (artifacts in ``mlruns/artifacts``).
- A multirun is one parent run (made by :class:`MlflowSweepCallback` in the launching process)
  with one child run per job. The parent's id reaches the jobs through the environment (which
  joblib's worker processes inherit) and a file in the sweep folder (for launchers whose
  workers start elsewhere but share the filesystem, as on SLURM or a Ray cluster).
- Every run logs the resolved config as flattened params and as YAML, tags for the experiment,
  the code commit and each dataset used (name@version, digest, source), and its datasets as
  run inputs carrying the manifest's digest.
"""

from __future__ import annotations

import atexit
import contextlib
import io
import json
import os
import re
import tempfile
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import mlflow
from hydra.core.hydra_config import HydraConfig
from hydra.experimental.callback import Callback
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from taskgrasp import paths
from taskgrasp.data.errors import DatasetError

PARENT_RUN_ENV = "TASKGRASP_MLFLOW_PARENT_RUN_ID"
PARENT_RUN_FILE = ".mlflow_parent_run_id"
_MAX_PARAM_VALUE = 6000  # MLflow's limit on a param value


def local_store() -> Path:
    """The project's MLflow folder ``<project>/mlruns``."""
    return paths.project_root() / "mlruns"


def tracking_uri(configured: str | None = None) -> str:
    """Resolve the tracking URI: config, then ``$MLFLOW_TRACKING_URI``, then local SQLite."""
    if configured:
        return configured
    if os.environ.get("MLFLOW_TRACKING_URI"):
        return os.environ["MLFLOW_TRACKING_URI"]
    local_store().mkdir(parents=True, exist_ok=True)
    return f"sqlite:///{local_store() / 'mlflow.db'}"


def experiment_id(name: str) -> str:
    """The MLflow experiment ``name``, created if new.

    With a SQLite store, a new experiment keeps its artifacts beside the database file
    (``<folder of mlflow.db>/artifacts/<name>``), so a temporary store stays self-contained.
    """
    found = mlflow.get_experiment_by_name(name)
    if found is not None:
        return found.experiment_id
    location = None
    uri = mlflow.get_tracking_uri()
    if uri.startswith("sqlite:///"):
        database = Path(uri.removeprefix("sqlite:///")).resolve()
        location = (database.parent / "artifacts" / name).as_uri()
    try:
        return mlflow.create_experiment(name, artifact_location=location)
    except mlflow.exceptions.MlflowException:  # created meanwhile by a parallel job
        return mlflow.get_experiment_by_name(name).experiment_id


def flatten(config: Any, prefix: str = "") -> dict[str, str]:
    """Flatten a nested dict/list config into ``{"a.b.0": "value"}`` with valid MLflow keys."""
    items: dict[str, str] = {}
    if isinstance(config, dict) and config:
        for key, value in config.items():
            items.update(flatten(value, f"{prefix}{key}."))
    elif isinstance(config, list) and config and any(isinstance(v, dict | list) for v in config):
        for index, value in enumerate(config):
            items.update(flatten(value, f"{prefix}{index}."))
    else:
        key = re.sub(r"[^A-Za-z0-9_\-./ ]", "_", prefix.rstrip("."))
        text = json.dumps(config) if isinstance(config, list | dict) else str(config)
        items[key] = text[:_MAX_PARAM_VALUE]
    return items


def _job_config(cfg: DictConfig) -> dict[str, Any]:
    return OmegaConf.to_container(cfg, resolve=True)


class MlflowSweepCallback(Callback):
    """Hydra callback: one MLflow parent run around a multirun; the jobs become its children."""

    def __init__(self) -> None:
        self._parent: str | None = None

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        mlflow.set_tracking_uri(tracking_uri(config.tracking.uri))
        overrides = list(config.hydra.overrides.task)
        client = mlflow.MlflowClient()
        run = client.create_run(
            experiment_id(config.experiment.name),
            run_name=f"sweep {' '.join(overrides)}"[:250],
            tags={
                "taskgrasp.experiment": config.experiment.name,
                "taskgrasp.sweep": "parent",
                "taskgrasp.code_commit": paths.code_commit(),
            },
        )
        client.log_param(run.info.run_id, "sweep.overrides", " ".join(overrides)[:6000])
        self._parent = run.info.run_id
        os.environ[PARENT_RUN_ENV] = self._parent
        sweep_dir = Path(config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        (sweep_dir / PARENT_RUN_FILE).write_text(self._parent)
        # Hydra skips on_multirun_end when a job fails: the parent must not stay RUNNING.
        atexit.register(self._close, "FAILED")

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        try:  # a summary that fails leaves the jobs' parent FINISHED (Hydra shows the error)
            if self._parent is not None and OmegaConf.select(config, "sweep_summary") is not None:
                sweep_summary(self._parent, config.sweep_summary)
        finally:
            self._close("FINISHED")

    def _close(self, status: str) -> None:
        if self._parent is not None:
            mlflow.MlflowClient().set_terminated(self._parent, status)
            os.environ.pop(PARENT_RUN_ENV, None)
            self._parent = None


def sweep_summary(parent_id: str, spec) -> Any:
    """Log the table of a sweep's children on its parent run and print it.

    ``spec.params`` and ``spec.metrics`` name the columns (a child's param and metric values;
    empty where a child has none). Written as ``tables/sweep_summary.csv`` and ``.md``.

    Returns
    -------
    pandas.DataFrame
        One row per child run, in start order.
    """
    import pandas as pd
    from tabulate import tabulate

    client = mlflow.MlflowClient()
    parent = client.get_run(parent_id)
    children = client.search_runs(
        [parent.info.experiment_id], filter_string=f"tags.mlflow.parentRunId = '{parent_id}'"
    )
    rows = []
    for child in sorted(children, key=lambda r: r.info.start_time):
        row = {"run": child.info.run_name, "status": child.info.status}
        row.update({p: child.data.params.get(p) for p in spec.params})
        row.update({m: child.data.metrics.get(m) for m in spec.metrics})
        rows.append(row)
    table = pd.DataFrame(rows)
    buffer = io.StringIO()
    table.to_csv(buffer, index=False)
    client.log_text(parent_id, buffer.getvalue(), "tables/sweep_summary.csv")
    markdown = tabulate(table, headers="keys", floatfmt=".3g", showindex=False, tablefmt="github")
    client.log_text(parent_id, markdown + "\n", "tables/sweep_summary.md")
    print(f"sweep summary ({len(rows)} runs, parent run {parent_id}):\n{markdown}")
    return table


class TrackedRun:
    """What an experiment logs through: datasets, metrics, tables and figures."""

    def __init__(self, run: mlflow.ActiveRun):
        self.run = run
        self.run_id = run.info.run_id
        self._sources: set[str] = set()

    def use_dataset(self, store, dataset_cfg, context: str = "training"):
        """Resolve ``dataset_cfg.name@version`` in ``store``, log it as a run input, tag it.

        Returns the dataset's :class:`~taskgrasp.data.manifest.Manifest`.
        """
        from mlflow.data.dataset_source_registry import resolve_dataset_source
        from mlflow.data.meta_dataset import MetaDataset

        manifest = store.manifest(f"{dataset_cfg.name}@{dataset_cfg.version}")
        location = f"{store.uri.rstrip('/')}/{manifest.name}/v{manifest.version}"
        with warnings.catch_warnings():  # MLflow warns that a local path is ambiguous
            warnings.simplefilter("ignore", UserWarning)
            source = resolve_dataset_source(location)
        mlflow.log_input(
            MetaDataset(source=source, name=manifest.ref, digest=manifest.digest[:36]),
            context=context,
            tags={"source": manifest.provenance.source, "num_rows": str(manifest.num_rows)},
        )
        mlflow.set_tags(
            {
                f"taskgrasp.dataset.{manifest.name}": manifest.ref,
                f"taskgrasp.dataset.{manifest.name}.digest": manifest.digest,
            }
        )
        self.label_source(manifest.provenance.source)
        return manifest

    def label_source(self, source: str) -> None:
        """Record where the run's data came from (``synthetic``, ``simulated``, ...).

        Datasets are labelled by :meth:`use_dataset`; call this for data made in the run.
        The tag ``taskgrasp.data_source`` lists every source, and the report prints it.
        """
        from taskgrasp.data.manifest import SOURCES

        if source not in SOURCES:
            raise ValueError(f"data source {source!r} is not one of {', '.join(SOURCES)}")
        self._sources.add(source)
        mlflow.set_tag("taskgrasp.data_source", ",".join(sorted(self._sources)))

    def log_metrics(self, metrics: dict[str, float]) -> None:
        """Log scalar metrics (finite floats; NaN stays NaN with its reason elsewhere)."""
        mlflow.log_metrics({k: float(v) for k, v in metrics.items()})

    def log_table(self, frame, name: str) -> None:
        """Log a pandas DataFrame as ``tables/<name>.csv`` (the report reads it back).

        A named index (e.g. ``grasp_type``) becomes the first column.
        """
        if frame.index.name is not None:
            frame = frame.reset_index()
        buffer = io.StringIO()
        frame.to_csv(buffer, index=False)
        mlflow.log_text(buffer.getvalue(), f"tables/{name}.csv")

    def log_figure(self, figure, name: str) -> None:
        """Log a matplotlib figure as ``figures/<name>.png`` (150 dpi)."""
        mlflow.log_figure(figure, f"figures/{name}.png", save_kwargs={"dpi": 150})

    def log_text(self, text: str, name: str) -> None:
        """Log free text, e.g. ``notes/<name>.md``."""
        mlflow.log_text(text, name)


def _parent_run_id(hydra_cfg) -> str | None:
    if os.environ.get(PARENT_RUN_ENV):
        return os.environ[PARENT_RUN_ENV]
    marker = Path(hydra_cfg.sweep.dir) / PARENT_RUN_FILE
    return marker.read_text().strip() if marker.is_file() else None


@contextlib.contextmanager
def tracked_run(cfg: DictConfig) -> Iterator[TrackedRun]:
    """Start the MLflow run of one Hydra job (a child of the sweep's parent in a multirun)."""
    mlflow.set_tracking_uri(tracking_uri(cfg.tracking.uri))
    name = cfg.experiment.name
    hydra_cfg = HydraConfig.get()
    overrides = list(hydra_cfg.overrides.task)
    parent = _parent_run_id(hydra_cfg) if hydra_cfg.mode == RunMode.MULTIRUN else None
    tags = {
        "taskgrasp.experiment": name,
        "taskgrasp.code_commit": paths.code_commit(),
        "taskgrasp.overrides": " ".join(overrides)[:5000],
        "taskgrasp.sweep": "child" if parent else "single",
    }
    run_name = f"{name} {' '.join(overrides)}".strip()[:250]
    with mlflow.start_run(
        experiment_id=experiment_id(name), run_name=run_name, parent_run_id=parent, tags=tags
    ) as run:
        resolved = _job_config(cfg)
        params = flatten(resolved)
        keys = sorted(params)
        for start in range(0, len(keys), 100):  # MLflow takes at most 100 params per call
            mlflow.log_params({k: params[k] for k in keys[start : start + 100]})
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "config.yaml"
            path.write_text(OmegaConf.to_yaml(cfg, resolve=True))
            mlflow.log_artifact(str(path), "config")
        try:
            yield TrackedRun(run)
        except DatasetError as err:  # a user mistake: one line, not a traceback
            mlflow.set_tag("taskgrasp.error", str(err)[:5000])
            raise SystemExit(f"taskgrasp: error: {err}") from None
