"""MLflow plumbing shared by the experiments (the library itself never imports MLflow).

- Tracking store: ``tracking.uri`` from the config, else ``$MLFLOW_TRACKING_URI``, else the
  project's SQLite store ``<project>/mlruns/mlflow.db`` (artifacts in ``mlruns/artifacts``).
- A multirun is one parent run (made by :class:`MlflowSweepCallback` in the launching process)
  with one child run per job. The parent's id reaches the jobs through the environment (which
  joblib's worker processes inherit) and a file in the sweep folder (for launchers whose
  workers start elsewhere but share the filesystem, as on SLURM or a Ray cluster). A child
  run is tagged with its job number (``taskgrasp.sweep.job``), by which the Ray launcher
  (:mod:`experiments._ray_launcher`) sets FAILED the run of a job whose worker died.
- Every run logs the resolved config as flattened params and as YAML, tags for the experiment,
  the code commit and each dataset used (name@version, digest, source), and its datasets as
  run inputs carrying the manifest's digest.
- Every run is tagged with the host and PID (and the PID's start time) of the process that
  owns it. A run whose process is gone (or whose PID now belongs to another process) is set
  KILLED at the next run start on the same host, with a ``taskgrasp.reaped`` tag; a sweep that
  ends marks its children still RUNNING as KILLED; SIGTERM/SIGINT end a run KILLED.
- A SQLite store is created under a file lock (``<db>.lock``) in a temporary file renamed into
  place, so concurrent first runs and a full disk never leave it half-migrated.
- Overrides are checked before any data loading (:func:`validate_config`): one line, exit 2.
- Every run is tagged with its profile (``taskgrasp.profile``: ``full``, or ``quick`` for the
  smoke profile, whose local store is ``mlruns/quick/mlflow.db``) and its fingerprint
  (``taskgrasp.fingerprint``, :mod:`experiments._fingerprint`). With ``skip_unchanged=true`` a
  single run is skipped when the run the report shows (:func:`newest_finished_run`) has the
  fingerprint this run would have.
"""

from __future__ import annotations

import atexit
import contextlib
import fcntl
import io
import json
import logging
import os
import re
import signal
import socket
import sys
import tempfile
import threading
import time
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import mlflow
from hydra.core.hydra_config import HydraConfig
from hydra.experimental.callback import Callback
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from experiments import _fingerprint
from taskgrasp import paths
from taskgrasp.data.errors import DatasetError
from taskgrasp.data.refs import Version, check_name
from taskgrasp.data.store import DatasetStore

PARENT_RUN_ENV = "TASKGRASP_MLFLOW_PARENT_RUN_ID"
PARENT_RUN_FILE = ".mlflow_parent_run_id"
LAUNCHER_ENV = "TASKGRASP_SWEEP_LAUNCHER"  # host:pid:start of the launcher
JOB_TAG = "taskgrasp.sweep.job"  # a child run's job number in its sweep (hydra.job.num)
_MAX_PARAM_VALUE = 6000  # MLflow's limit on a param value


FULL, QUICK = "full", "quick"  # profiles (conf/profile/): the real runs and the smoke runs
PROFILE_TAG = "taskgrasp.profile"


def local_store(profile: str = FULL) -> Path:
    """The project's MLflow folder: ``<project>/mlruns``, ``<project>/mlruns/<profile>`` else."""
    root = paths.project_root() / "mlruns"
    return root if profile == FULL else root / profile


def tracking_uri(configured: str | None = None, profile: str = FULL) -> str:
    """Resolve the tracking URI: config, then ``$MLFLOW_TRACKING_URI``, then local SQLite.

    The local store of the ``quick`` profile is ``mlruns/quick/mlflow.db``, so smoke runs never
    share the real runs' store unless a store is named explicitly (they are tagged
    ``taskgrasp.profile=quick`` there, and the report leaves them out).
    """
    if configured:
        return configured
    if os.environ.get("MLFLOW_TRACKING_URI"):
        return os.environ["MLFLOW_TRACKING_URI"]
    local_store(profile).mkdir(parents=True, exist_ok=True)
    return f"sqlite:///{local_store(profile) / 'mlflow.db'}"


def run_profile(run) -> str:
    """The profile of an MLflow run (runs made before profiles existed are ``full``)."""
    return run.data.tags.get(PROFILE_TAG, FULL)


def config_profile(cfg: DictConfig) -> str:
    """The profile a config selects (``profile=quick``), ``full`` by default."""
    return str(OmegaConf.select(cfg, "profile.name", default=FULL))


def newest_finished_run(experiment: str, profile: str = FULL, client=None):
    """The newest FINISHED run of ``experiment`` and ``profile`` that is not a sweep's parent.

    This is the run the report shows for the experiment (and the one a skipped run reuses).

    Returns
    -------
    mlflow.entities.Run or None
    """
    client = client or mlflow.MlflowClient()
    found = client.get_experiment_by_name(experiment)
    if found is None:
        return None
    token = None
    while True:
        page = client.search_runs(
            [found.experiment_id],
            filter_string="attributes.status = 'FINISHED' and tags.`taskgrasp.sweep` != 'parent'",
            order_by=["attributes.start_time DESC"],
            max_results=200,
            page_token=token,
        )
        for run in page:
            if run_profile(run) == profile:
                return run
        token = page.token
        if not token:
            return None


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


# -- a safe first setup of a SQLite store ---------------------------------------------------


class TrackingStoreError(Exception):
    """The MLflow store cannot be created or opened (one line naming the database and the fix)."""


def _sqlite_path(uri: str) -> Path | None:
    """The database file of a ``sqlite:///`` URI, else None."""
    return Path(uri.removeprefix("sqlite:///")).resolve() if uri.startswith("sqlite:///") else None


@contextlib.contextmanager
def _store_lock(database: Path) -> Iterator[None]:
    """Hold an exclusive ``fcntl.flock`` on ``<database>.lock`` (released when the process dies)."""
    with open(database.with_name(database.name + ".lock"), "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def _build_database(database: Path) -> None:
    """Create and migrate a fresh MLflow database in a temporary file, then rename it in place.

    A failure (a full disk, a kill) leaves no ``database``, only a temporary file that is removed
    here or replaced by the next attempt: never a half-migrated store.
    """
    import sqlalchemy
    from mlflow.store.db.utils import _initialize_tables, _verify_schema

    partial = database.with_name(f".{database.name}.init-{os.getpid()}")
    engine = sqlalchemy.create_engine(f"sqlite:///{partial}")
    quiet = [logging.getLogger(n) for n in ("mlflow.store.db.utils", "alembic")]
    levels = [logger.level for logger in quiet]
    try:
        for logger in quiet:  # their INFO lines would precede a one-line error
            logger.setLevel(logging.WARNING)
        _initialize_tables(engine)
        _verify_schema(engine)
        engine.dispose()
        with open(partial, "rb+") as handle:
            os.fsync(handle.fileno())
        os.replace(partial, database)
        folder = os.open(database.parent, os.O_RDONLY)
        try:
            os.fsync(folder)
        finally:
            os.close(folder)
    finally:
        for logger, level in zip(quiet, levels, strict=True):
            logger.setLevel(level)
        engine.dispose()
        for leftover in (partial, partial.with_name(partial.name + "-journal")):
            leftover.unlink(missing_ok=True)


def _check_database(database: Path) -> None:
    """Raise if ``database`` is not a fully migrated MLflow store."""
    import sqlalchemy
    from mlflow.store.db.utils import _all_tables_exist, _verify_schema

    engine = sqlalchemy.create_engine(f"sqlite:///{database}")
    try:
        if not _all_tables_exist(engine):
            raise TrackingStoreError("it lacks MLflow's tables")
        _verify_schema(engine)
    finally:
        engine.dispose()


def prepare_store(uri: str) -> str:
    """Make sure a ``sqlite:///`` store exists and is fully migrated; return ``uri``.

    Creation happens under a file lock next to the database, so two experiments started at once
    on a fresh store both succeed. Other URIs are returned unchanged (MLflow opens them).

    Raises
    ------
    TrackingStoreError
        One line naming the database, what is wrong and how to recover.
    """
    database = _sqlite_path(uri)
    if database is None:
        return uri
    stage = "create"
    try:
        database.parent.mkdir(parents=True, exist_ok=True)
        with _store_lock(database):
            if not database.exists() or database.stat().st_size == 0:
                _build_database(database)
            stage = "open"
            _check_database(database)
    except Exception as err:  # OSError, sqlite/SQLAlchemy errors, MlflowException
        reason = " ".join(str(getattr(err, "orig", None) or err).split())[:300]
        if stage == "create":
            fix = "free space or fix the folder's permissions and rerun (nothing was written)"
        else:
            fix = (
                f"move it aside (mv {database} {database}.broken) and rerun to start a fresh "
                f"store, or migrate it with `mlflow db upgrade sqlite:///{database}`"
            )
        raise TrackingStoreError(
            f"cannot {stage} the MLflow store {database}: {reason}; {fix}"
        ) from None
    return uri


def _connect(configured: str | None, profile: str = FULL) -> None:
    """Point MLflow at the tracking store (created if new) or exit with one line."""
    try:
        mlflow.set_tracking_uri(prepare_store(tracking_uri(configured, profile)))
    except TrackingStoreError as err:
        print(f"taskgrasp: error: {err}", file=sys.stderr)
        raise SystemExit(1) from None


# -- runs reach a terminal state ------------------------------------------------------------

HOST_TAG, PID_TAG, PID_START_TAG = "taskgrasp.host", "taskgrasp.pid", "taskgrasp.pid_start"
REAPED_TAG = "taskgrasp.reaped"


def process_start(pid: int) -> str | None:
    """The start time of process ``pid`` (clock ticks after boot), None if it is not running.

    Zombies count as not running. Without ``/proc`` (not Linux) a live PID gives ``""``: its
    start time is unknown.
    """
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except FileNotFoundError:
        if Path("/proc/self/stat").exists():
            return None
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return None
        except PermissionError:
            pass
        return ""
    fields = text.rsplit(")", 1)[1].split()  # after "pid (comm)": field 3 onwards
    return None if fields[0] in ("Z", "X") else fields[19]  # field 22: starttime


def owner_tags() -> dict[str, str]:
    """Tags naming this process: host, PID and the PID's start time."""
    pid = os.getpid()
    return {
        HOST_TAG: socket.gethostname(),
        PID_TAG: str(pid),
        PID_START_TAG: process_start(pid) or "",
    }


def _owner_alive(tags: dict[str, str]) -> bool:
    """Whether the process named by a run's owner tags still runs (and is the same process)."""
    try:
        pid = int(tags[PID_TAG])
    except (KeyError, ValueError):
        return True  # not ours to judge
    start = process_start(pid)
    if start is None:
        return False
    recorded = tags.get(PID_START_TAG, "")
    return not (start and recorded) or start == recorded


def _terminate(client, run_id: str, status: str, reason: str) -> bool:
    """End a run found RUNNING with ``status``; False when it ended meanwhile (e.g. a launcher
    set it FAILED after the search that found it): its own status then stands."""
    if client.get_run(run_id).info.status != "RUNNING":
        return False
    client.set_tag(run_id, REAPED_TAG, reason[:5000])
    client.set_terminated(run_id, status, end_time=int(time.time() * 1000))
    return True


def reap_runs(client=None) -> list[str]:
    """Set KILLED every RUNNING run of this store owned by a process of this host that is gone.

    A PID that is alive but started at another time is another process (the PID was reused).
    Runs without owner tags, or of other hosts, are left alone.

    Returns
    -------
    list of str
        The ids of the runs reaped.
    """
    client = client or mlflow.MlflowClient()
    host = socket.gethostname()
    experiments = [e.experiment_id for e in client.search_experiments()]
    if not experiments:
        return []
    quoted = host.replace("'", "\\'")
    running = client.search_runs(
        experiments,
        filter_string=f"attributes.status = 'RUNNING' and tags.{HOST_TAG} = '{quoted}'",
        max_results=50000,
    )
    reaped = []
    stamp = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    for run in running:
        if not _owner_alive(run.data.tags):
            pid = run.data.tags.get(PID_TAG)
            if _terminate(
                client, run.info.run_id, "KILLED",
                f"process {pid} on {host} ended without closing the run; "
                f"reaped at {stamp} by process {os.getpid()}",
            ):  # fmt: skip
                reaped.append(run.info.run_id)
    if reaped:
        print(
            f"taskgrasp: set {len(reaped)} run(s) left RUNNING by dead processes to KILLED: "
            + ", ".join(reaped),
            file=sys.stderr,
        )
    return reaped


def _end_children(parent_id: str, status: str) -> None:
    """Set KILLED the children of a sweep's parent run that are still RUNNING when it ends."""
    client = mlflow.MlflowClient()
    parent = client.get_run(parent_id)
    children = client.search_runs(
        [parent.info.experiment_id],
        filter_string=f"tags.mlflow.parentRunId = '{parent_id}' and attributes.status = 'RUNNING'",
    )
    for child in children:
        _terminate(client, child.info.run_id, "KILLED", f"its sweep ended ({status}) first")


class RunInterrupted(BaseException):
    """Raised in an experiment by SIGTERM/SIGINT (a BaseException: ``except Exception`` won't
    swallow it)."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


@contextlib.contextmanager
def _signals_raise() -> Iterator[Callable[[], None]]:
    """While inside, SIGTERM and SIGINT raise :class:`RunInterrupted` (once; repeats ignored).

    Yields ``arm``: a signal that comes before ``arm()`` (while MLflow creates the run) is held
    and raised by ``arm()``, inside the code that ends the run KILLED; after it, at once.
    """
    if threading.current_thread() is not threading.main_thread():
        yield lambda: None
        return
    fired, armed = [], []

    def handler(signum, frame):
        if not fired:
            fired.append(signum)
            if armed:
                raise RunInterrupted(signum)

    def arm() -> None:
        armed.append(True)
        if fired:
            raise RunInterrupted(fired[0])

    previous = {s: signal.signal(s, handler) for s in (signal.SIGTERM, signal.SIGINT)}
    try:
        yield arm
    finally:
        for signum, old in previous.items():
            signal.signal(signum, old)


_WATCHING: list[int] = []  # the launcher PID this worker process already watches


def _die_with_parent() -> None:
    """In a sweep's worker: end this process when its launcher (the parent) is gone.

    A daemon thread, started once per worker and kept across its jobs, polls the parent PID
    once a second (loky workers, busy or idle, outlive a killed launcher otherwise). It sends
    SIGTERM, which ends a job's run KILLED, then exits the process 10 s later at the latest.
    """
    parent = os.getppid()
    if parent in _WATCHING:
        return
    _WATCHING.append(parent)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(1.0)
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(10.0)
        os._exit(128 + signal.SIGTERM)

    threading.Thread(target=watch, name="taskgrasp-parent-watch", daemon=True).start()


def _watch_launcher() -> None:
    """In a sweep's job on the launcher's host: die with the launcher, or refuse to start
    if it is already gone (a job a loky worker took from its queue after the launcher died)."""
    host, _, rest = os.environ.get(LAUNCHER_ENV, "").partition(":")
    pid, _, start = rest.partition(":")
    if host != socket.gethostname() or not pid.isdigit() or int(pid) == os.getpid():
        return  # another host (SLURM, Ray) or the launcher itself runs the job
    if not _owner_alive({PID_TAG: pid, PID_START_TAG: start}):
        print(f"taskgrasp: error: the sweep's launcher (process {pid}) is gone", file=sys.stderr)
        os._exit(1)
    if os.getppid() == int(pid):
        _die_with_parent()


# -- overrides checked before any data loading ----------------------------------------------


class ConfigError(ValueError):
    """A bad config value (one line naming the key and the fix)."""


def _positive_int(key: str, value: Any) -> None:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ConfigError(f"{key}={value!r} must be a positive integer, e.g. {key}=4")


def _name_list(key: str, value: Any) -> None:
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise ConfigError(
            f"{key}={value!r} must be a list of names, e.g. {key}=[thumb_mp,index_mp]"
        )


def _integer(key: str, value: Any) -> None:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(f"{key}={value!r} must be an integer, e.g. {key}=0")


#: Checks of config keys shared by experiments: ``key -> check(key, value)``.
CHECKS = {
    "seed": _integer,
    "summary.max_per_type": _positive_int,
    "summary.sensors": _name_list,
}


def _dataset_specs(node: Any, prefix: str = "") -> Iterator[tuple[str, dict]]:
    """Every ``{name, version, ...}`` dataset spec in a resolved config, with its key."""
    if isinstance(node, dict):
        if "name" in node and "version" in node and ("builder" in node or "kind" in node):
            yield prefix.rstrip("."), node
        for key, value in node.items():
            yield from _dataset_specs(value, f"{prefix}{key}.")


def _check_dataset(key: str, spec: dict) -> None:
    try:
        check_name(str(spec["name"]))
    except ValueError as err:
        raise ConfigError(f"{key}.name: {err}") from None
    if spec["version"] is not None:
        try:
            Version.parse(str(spec["version"]))
        except ValueError as err:
            raise ConfigError(f"{key}.version: {err}") from None


def validate_config(resolved: dict[str, Any]) -> None:
    """Check the keys in :data:`CHECKS` and every dataset spec of a resolved config.

    Raises
    ------
    ConfigError
        On the first bad value, naming the key and a valid example.
    """
    for key, check in CHECKS.items():
        node: Any = resolved
        for part in key.split("."):
            node = node.get(part, _MISSING) if isinstance(node, dict) else _MISSING
        if node is not _MISSING:
            check(key, node)
    for key, spec in _dataset_specs(resolved):
        _check_dataset(key, spec)


_MISSING = object()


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
        profile = config_profile(config)
        _connect(config.tracking.uri, profile)
        reap_runs()
        overrides = list(config.hydra.overrides.task)
        client = mlflow.MlflowClient()
        run = client.create_run(
            experiment_id(config.experiment.name),
            run_name=f"sweep {' '.join(overrides)}"[:250],
            tags={
                "taskgrasp.experiment": config.experiment.name,
                "taskgrasp.sweep": "parent",
                PROFILE_TAG: profile,
                "taskgrasp.code_commit": paths.code_commit(),
                **owner_tags(),
            },
        )
        client.log_param(run.info.run_id, "sweep.overrides", " ".join(overrides)[:6000])
        self._parent = run.info.run_id
        os.environ[PARENT_RUN_ENV] = self._parent
        owner = owner_tags()  # local workers watch this process
        os.environ[LAUNCHER_ENV] = f"{owner[HOST_TAG]}:{owner[PID_TAG]}:{owner[PID_START_TAG]}"
        sweep_dir = Path(config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        (sweep_dir / PARENT_RUN_FILE).write_text(self._parent)
        # Hydra skips on_multirun_end when a job fails: the parent must not stay RUNNING.
        atexit.register(self._close, "FAILED")
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGTERM, self._on_signal)

    def _on_signal(self, signum, frame) -> None:
        """SIGTERM to the launcher: the sweep ends KILLED (joblib stops its workers)."""
        signal.signal(signum, signal.SIG_IGN)
        self._close("KILLED")
        raise SystemExit(128 + signum)

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        try:  # a summary that fails leaves the jobs' parent FINISHED (Hydra shows the error)
            if self._parent is not None and OmegaConf.select(config, "sweep_summary") is not None:
                sweep_summary(self._parent, config.sweep_summary)
        finally:
            self._close("FINISHED")

    def _close(self, status: str) -> None:
        if self._parent is not None:
            parent, self._parent = self._parent, None
            mlflow.MlflowClient().set_terminated(parent, status)
            _end_children(parent, status)
            os.environ.pop(PARENT_RUN_ENV, None)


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
        self.datasets_read: dict[str, str] = {}  # name@version -> content digest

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
        self.datasets_read[manifest.ref] = manifest.digest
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


# -- fingerprints and reuse ------------------------------------------------------------------

FINGERPRINT_TAG = "taskgrasp.fingerprint"
#: ``taskgrasp.fingerprint.<part>`` holds each part; ``...datasets_read`` the refs a run read.
PART_TAG = "taskgrasp.fingerprint.{}"
READ_TAG = "taskgrasp.fingerprint.datasets_read"


def _dataset_digests(refs, store=None) -> dict[str, str]:
    """``{ref: content digest}`` in the current dataset store (``absent`` when not there)."""
    store = store or DatasetStore(paths.datasets_root())
    digests = {}
    for ref in refs:
        try:
            digests[ref] = store.manifest(ref).digest
        except (DatasetError, OSError, ValueError):
            digests[ref] = "absent"
    return digests


def input_parts(resolved: dict[str, Any]) -> dict[str, str]:
    """The fingerprint parts known before a run: config, code, packages and named files."""
    return {
        "config": _fingerprint.config_part(resolved),
        "code": _fingerprint.code_part(),
        "packages": _fingerprint.packages_part(),
        "files": _fingerprint.files_part(resolved),
    }


def run_fingerprint(parts: dict[str, str], datasets_read, store=None) -> tuple[str | None, str]:
    """The full fingerprint of ``parts`` and the datasets (read ones + default recipes).

    Returns
    -------
    (fingerprint or None, datasets part)
    """
    refs = sorted(set(datasets_read) | set(_fingerprint.recipe_refs()))
    datasets = _fingerprint.datasets_part(_dataset_digests(refs, store))
    return _fingerprint.combine({**parts, "datasets": datasets}), datasets


def reusable_run(experiment: str, profile: str, parts: dict[str, str], store=None):
    """The run the report shows for ``experiment`` if this run's fingerprint equals its own.

    The datasets part is recomputed from the refs that run read (``taskgrasp.fingerprint.
    datasets_read``) and the default recipes, with the digests of the current store.

    Returns
    -------
    (mlflow.entities.Run or None, str)
        The run to reuse (None: run again) and a reason, e.g. ``"its code changed"``.
    """
    run = newest_finished_run(experiment, profile)
    if run is None:
        return None, f"no finished {profile} run yet"
    tags, short = run.data.tags, run.info.run_id[:12]
    if FINGERPRINT_TAG not in tags:
        return None, f"the newest run {short} has no fingerprint"
    changed = [n for n, v in parts.items() if tags.get(PART_TAG.format(n)) != v]
    if _fingerprint.UNHASHABLE in parts.values():
        return None, "a folder it names is too large to fingerprint"
    read = [r for r in tags.get(READ_TAG, "").split(",") if r]
    fingerprint, datasets = run_fingerprint(parts, read, store)
    if tags.get(PART_TAG.format("datasets")) != datasets:
        changed.append("datasets")
    if changed or fingerprint != tags[FINGERPRINT_TAG]:
        what = " and ".join(changed) or "fingerprint"
        return None, f"its {what} changed since the newest run {short}"
    return run, "unchanged"


def _skip_if_unchanged(cfg: DictConfig, parts: dict[str, str]) -> None:
    """With ``skip_unchanged=true``: exit 0 with one line when the newest run can be reused."""
    name, profile = cfg.experiment.name, config_profile(cfg)
    run, reason = reusable_run(name, profile, parts)
    if run is None:
        print(f"taskgrasp: {name}: running ({reason})")
        return
    finished = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime(run.info.end_time / 1000))
    print(
        f"taskgrasp: {name} unchanged: reused run {run.info.run_id} (finished {finished}, "
        f"fingerprint {run.data.tags[FINGERPRINT_TAG][:12]}); no new run"
    )
    raise SystemExit(0)


def _parent_run_id(hydra_cfg) -> str | None:
    if os.environ.get(PARENT_RUN_ENV):
        return os.environ[PARENT_RUN_ENV]
    marker = Path(hydra_cfg.sweep.dir) / PARENT_RUN_FILE
    return marker.read_text().strip() if marker.is_file() else None


@contextlib.contextmanager
def tracked_run(cfg: DictConfig) -> Iterator[TrackedRun]:
    """Start the MLflow run of one Hydra job (a child of the sweep's parent in a multirun).

    Before the run: the config is validated (a bad override exits 2 with one line, no run made),
    the store is prepared and runs left RUNNING by dead processes of this host are reaped. In
    the run: SIGTERM/SIGINT end it KILLED (exit 128 + signal); in a sweep's worker, the death of
    the launcher does too. The run is tagged with its profile and fingerprint parts, and on
    success with its full fingerprint. With ``skip_unchanged=true`` (single runs) nothing runs
    when :func:`reusable_run` finds the newest run reusable: one line naming it, exit 0.
    """
    resolved = _job_config(cfg)
    try:
        validate_config(resolved)
    except ConfigError as err:
        print(f"taskgrasp: error: {err}", file=sys.stderr)
        raise SystemExit(2) from None
    profile = config_profile(cfg)
    _connect(cfg.tracking.uri, profile)
    reap_runs()
    name = cfg.experiment.name
    hydra_cfg = HydraConfig.get()
    overrides = list(hydra_cfg.overrides.task)
    multirun = hydra_cfg.mode == RunMode.MULTIRUN
    parts = input_parts(resolved)
    if OmegaConf.select(cfg, "skip_unchanged", default=False):
        if multirun:
            print(f"taskgrasp: {name}: skip_unchanged applies to single runs; running the job")
        else:
            _skip_if_unchanged(cfg, parts)
    parent = _parent_run_id(hydra_cfg) if multirun else None
    tags = {
        "taskgrasp.experiment": name,
        "taskgrasp.code_commit": paths.code_commit(),
        "taskgrasp.overrides": " ".join(overrides)[:5000],
        "taskgrasp.sweep": "child" if parent else "single",
        PROFILE_TAG: profile,
        **{PART_TAG.format(n): v for n, v in parts.items()},
        **owner_tags(),
    }
    if parent:
        tags[JOB_TAG] = str(hydra_cfg.job.num)
        _watch_launcher()
    run_name = f"{name} {' '.join(overrides)}".strip()[:250]
    with (
        _signals_raise() as arm,
        mlflow.start_run(
            experiment_id=experiment_id(name), run_name=run_name, parent_run_id=parent, tags=tags
        ) as run,
    ):
        try:
            arm()  # a signal that came while the run was created ends it KILLED here
            params = flatten(resolved)
            keys = sorted(params)
            for start in range(0, len(keys), 100):  # MLflow takes at most 100 params per call
                mlflow.log_params({k: params[k] for k in keys[start : start + 100]})
            with tempfile.TemporaryDirectory() as tmp:
                path = Path(tmp) / "config.yaml"
                path.write_text(OmegaConf.to_yaml(cfg, resolve=True))
                mlflow.log_artifact(str(path), "config")
            tracked = TrackedRun(run)
            yield tracked
            fingerprint, datasets = run_fingerprint(parts, tracked.datasets_read)
            mlflow.set_tags(
                {
                    READ_TAG: ",".join(sorted(tracked.datasets_read))[:5000],
                    PART_TAG.format("datasets"): datasets,
                    FINGERPRINT_TAG: fingerprint or "none",
                }
            )
        except DatasetError as err:  # a user mistake: one line, not a traceback
            mlflow.set_tag("taskgrasp.error", str(err)[:5000])
            raise SystemExit(f"taskgrasp: error: {err}") from None
        except RunInterrupted as err:
            mlflow.set_tag("taskgrasp.error", f"interrupted by {err}")
            mlflow.end_run("KILLED")
            print(f"taskgrasp: run {run.info.run_id} interrupted by {err}: KILLED", file=sys.stderr)
            raise SystemExit(128 + err.signum) from None
