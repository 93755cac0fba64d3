"""Hydra's Ray launcher (hydra-ray-launcher) made to finish a sweep whatever its jobs do.

Selected by ``hydra/launcher=ray`` (``conf/hydra/launcher/ray.yaml``), whose launcher class,
``hydra_plugins.taskgrasp_ray_launcher.tracked_ray_launcher.TrackedRayLauncher`` (Hydra loads
launchers from the ``hydra_plugins`` package only), subclasses the plugin's ``RayLauncher``
and calls :func:`launch` here. The plugin's launcher submits every job as a Ray task and then
collects the results in order, raising at the first job whose task failed, so a job whose Ray
worker died stops the sweep and leaves its MLflow run RUNNING. :func:`launch` keeps the
plugin's submission (its ``_run_job`` runs each job in a Ray worker) and changes what is around
it:

- every job is waited for; a job whose task failed in Ray (its worker was killed, its node
  died, it called ``sys.exit``) becomes a FAILED :class:`~hydra.core.utils.JobReturn`, and its
  child run (found by the ``taskgrasp.sweep.job`` tag) is set FAILED with a ``taskgrasp.error``
  tag. Hydra's sweeper then raises for the first failed job, which ends the parent run FAILED
  (:class:`experiments._tracking.MlflowSweepCallback`);
- the workers get the launcher's environment that matters (the tracking URI the sweep
  connected to, the dataset store, the parent run's id) and the launcher's checkout first on
  ``PYTHONPATH``, through Ray's job ``runtime_env``: workers started by
  ``ray start`` do not inherit the launching shell's environment;
- the sweep folder is made absolute in the launcher (workers may start in another folder).
"""

from __future__ import annotations

import logging
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import mlflow
from hydra.core.singleton import Singleton
from hydra.core.utils import JobReturn, JobStatus, configure_log, filter_overrides, setup_globals
from hydra_plugins.hydra_ray_launcher._launcher_util import launch_job_on_ray
from hydra_plugins.hydra_ray_launcher.ray_launcher import RayLauncher
from omegaconf import DictConfig, OmegaConf, open_dict

from experiments._tracking import JOB_TAG, PARENT_RUN_ENV
from taskgrasp import paths

log = logging.getLogger(__name__)

#: Prefixes of the launcher's environment variables copied into the workers': the project's
#: (the sweep's parent run, also in the sweep folder's marker file; ``TASKGRASP_ROOT``;
#: ``TASKGRASP_TRACKING_URI``, read by ``tracking=server`` where the job's config is resolved,
#: in the worker) and MLflow's (its tracking URI and credentials).
FORWARDED = ("TASKGRASP_", "MLFLOW_")
#: Ray's default object store on a local Ray (``address: null``) is 30 % of the memory; a sweep
#: passes configs and JobReturns only. Not set when joining a cluster (Ray refuses it there).
_LOCAL_OBJECT_STORE = 78_643_200


class RayJobFailed(RuntimeError):
    """A sweep job whose Ray task failed (one line: the job, the Ray error, its run's status)."""


def worker_env() -> dict[str, str]:
    """The environment variables every worker of a sweep gets (before ``env_vars``).

    ``MLFLOW_TRACKING_URI`` is the store the sweep's parent run is in, ``TASKGRASP_DATASETS``
    the launcher's dataset store, ``PYTHONPATH`` starts with the launcher's checkout (on a
    cluster: the same path on every node, e.g. a shared filesystem), and the variables named
    by :data:`FORWARDED` are copied.
    """
    env = {k: v for k, v in os.environ.items() if k.startswith(FORWARDED) and v}
    env["MLFLOW_TRACKING_URI"] = mlflow.get_tracking_uri()
    env.setdefault("TASKGRASP_DATASETS", paths.datasets_root())
    path = [str(paths.project_root()), *os.environ.get("PYTHONPATH", "").split(os.pathsep)]
    env["PYTHONPATH"] = os.pathsep.join(dict.fromkeys(os.path.abspath(p) for p in path if p))
    return env


def start_ray(init: dict[str, Any]) -> None:
    """``ray.init(**init)`` unless Ray is up; logs the address and the variables' names only
    (not their values: a tracking URI or MLflow's variables may hold credentials)."""
    import ray

    if ray.is_initialized():
        log.info("Ray is already running")
        return
    names = ", ".join(sorted(init.get("runtime_env", {}).get("env_vars", {})))
    log.info(f"ray.init(address={init.get('address')!r}); the workers get {names}")
    ray.init(**init)


def init_config(init_cfg: DictConfig | None) -> dict[str, Any]:
    """``ray.init``'s arguments: the config's, with :func:`worker_env` in the job's
    ``runtime_env.env_vars`` (the config's variables win) and a small object store for a local
    Ray."""
    init: dict[str, Any] = OmegaConf.to_container(init_cfg, resolve=True) if init_cfg else {}
    runtime_env = dict(init.get("runtime_env") or {})
    runtime_env["env_vars"] = {**worker_env(), **(runtime_env.get("env_vars") or {})}
    init["runtime_env"] = runtime_env
    if init.get("address") is None:
        init.setdefault("object_store_memory", _LOCAL_OBJECT_STORE)
    return init


def launch(
    launcher: RayLauncher, job_overrides: Sequence[Sequence[str]], initial_job_idx: int
) -> list[JobReturn]:
    """Submit every job to Ray, wait for all of them, return their results in order.

    ``launcher`` is the plugin's launcher after ``setup`` (config, Hydra context, task).
    """
    config, context = launcher.config, launcher.hydra_context
    assert config is not None and context is not None and launcher.task_function is not None
    setup_globals()
    configure_log(config.hydra.hydra_logging, config.hydra.verbose)
    sweep_dir = Path(str(config.hydra.sweep.dir)).absolute()
    sweep_dir.mkdir(parents=True, exist_ok=True)
    log.info(f"Ray launcher: {len(job_overrides)} jobs, sweep output dir: {sweep_dir}")
    start_ray(init_config(launcher.ray_cfg.init))
    submitted = []
    for idx, overrides in enumerate(job_overrides, initial_job_idx):
        log.info(f"\t#{idx} : {' '.join(filter_overrides(overrides))}")
        sweep_config = context.config_loader.load_sweep_config(config, list(overrides))
        with open_dict(sweep_config):
            sweep_config.hydra.job.id = f"ray_{idx}"
            sweep_config.hydra.job.num = idx
            sweep_config.hydra.sweep.dir = str(sweep_dir)
            ref = launch_job_on_ray(
                context,
                launcher.ray_cfg.remote,
                sweep_config,
                launcher.task_function,
                Singleton.get_state(),
            )
        submitted.append((idx, list(overrides), sweep_config, ref))
    results = [wait(*job) for job in submitted]
    # A job that started after a crash may have reaped the dead job's run (KILLED) while it was
    # being set FAILED; now that no job of this sweep runs, settle those runs as FAILED.
    for (idx, *_), result in zip(submitted, results, strict=True):
        if isinstance(result._return_value, RayJobFailed):
            fail_job_runs(os.environ.get(PARENT_RUN_ENV), idx, str(result._return_value))
    return results


def wait(idx: int, overrides: list[str], sweep_config: DictConfig, ref) -> JobReturn:
    """The result of job ``idx``; a failed Ray task gives a FAILED JobReturn, its run FAILED."""
    import ray

    try:
        return ray.get(ref)
    except ray.exceptions.RayError as err:
        first = (str(err).strip().splitlines() or [""])[0][:300]
        reason = f"its Ray task failed: {type(err).__name__}: {first}"
        runs = fail_job_runs(os.environ.get(PARENT_RUN_ENV), idx, reason)
        where = f"run {', '.join(runs)} set FAILED" if runs else "no run of it was left running"
        message = f"sweep job #{idx} ({' '.join(overrides)}): {reason} ({where})"
        log.error(message)
        return JobReturn(
            overrides=overrides,
            cfg=sweep_config,
            working_dir=str(Path(str(sweep_config.hydra.sweep.dir)) / str(idx)),
            task_name=str(sweep_config.hydra.job.name),
            status=JobStatus.FAILED,
            _return_value=RayJobFailed(message),
        )


def fail_job_runs(parent_id: str | None, job: int, reason: str) -> list[str]:
    """Set FAILED the child runs of job ``job`` of the sweep ``parent_id`` still RUNNING.

    A run already set KILLED by :func:`experiments._tracking.reap_runs` (another job on the
    same host saw its process gone) is set FAILED too: the launcher knows why it ended. A run
    that ended itself (FINISHED, or FAILED with its own error, e.g. a job that exited with
    ``taskgrasp: error: ...``, which Ray reports as a crashed worker) is left as it is.

    Returns
    -------
    list of str
        The ids of the runs set FAILED.
    """
    if not parent_id:
        return []
    client = mlflow.MlflowClient()
    parent = client.get_run(parent_id)
    runs = client.search_runs(
        [parent.info.experiment_id],
        filter_string=f"tags.mlflow.parentRunId = '{parent_id}' and tags.`{JOB_TAG}` = '{job}'",
    )
    failed = []
    for run in runs:
        if run.info.status in ("RUNNING", "KILLED"):
            client.set_tag(run.info.run_id, "taskgrasp.error", reason[:5000])
            client.set_terminated(run.info.run_id, "FAILED")
            failed.append(run.info.run_id)
    return failed
