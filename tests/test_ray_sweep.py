"""Sweeps on a Ray cluster (hydra/launcher=ray) against a Ray head started on 127.0.0.1.

One head (2 CPUs, ``tests._ray_head.RayHead``) serves both tests and is stopped afterwards,
with every process it started. Each test runs a 4-job sweep of the real planner_comparison
experiment (Barrett hand, two objects x two seeds, one label per object, 30 annealing steps)
as ``python -m experiments.planner_comparison --multirun hydra/launcher=ray`` joining the head,
with its datasets in a store under ``tmp_path`` (``thumb_placements`` built first, by the
test: the jobs only read) and its MLflow store from :func:`tracking_uri`.
"""

from __future__ import annotations

import io
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mlflow
import pandas as pd
import pytest

from tests._ray_head import RayHead

pytestmark = [pytest.mark.slow, pytest.mark.cluster]

#: The 4 jobs: (objects, seed) of each, as MLflow params.
JOBS = {('["mug"]', "0"), ('["mug"]', "1"), ('["banana"]', "0"), ('["banana"]', "1")}
SWEEP = [
    "comparison.objects=[mug],[banana]",
    "seed=0,1",
    "comparison.hands=[barrett]",
    "comparison.max_labels.barrett=1",
    "comparison.both_directions=false",
    "comparison.sa_budget.barrett=30",
    "comparison.with_tasks=false",
    "comparison.workers=1",
    "comparison.render=false",
    "comparison.publish_grasps=null",  # jobs never publish datasets
]


@pytest.fixture(scope="module")
def ray_head():
    """A Ray head on 127.0.0.1 with 2 CPUs for this module; stopped with all it started.

    Its folder is a short one in /tmp, not pytest's: Ray's Unix socket paths must stay under
    107 bytes, and pytest's folders under xdist (``.../pytest-N/popen-gwK/ray0/``) are too long.
    """
    folder = tempfile.mkdtemp(prefix="tgray-", dir="/tmp")
    head = RayHead(Path(folder), num_cpus=2).start()
    yield head
    left = head.stop()
    shutil.rmtree(folder, ignore_errors=True)
    assert left == set()  # no process of the head is left


@pytest.fixture
def tracking_uri(tracking_server):
    """The MLflow store of the sweep: the PostgreSQL-backed tracking server on loopback
    (``tests._cluster``; the tests pick their sweep's runs by the launcher's PID, so the
    server's other runs do not matter)."""
    return tracking_server.uri


@pytest.fixture
def store(tmp_path):
    """A dataset store under ``tmp_path`` holding ``thumb_placements`` (built here)."""
    from taskgrasp.data.store import DatasetStore
    from taskgrasp.planning.inputs import load_labels

    store = DatasetStore(tmp_path / "datasets")
    load_labels(store, "mug")  # builds the default thumb_placements version
    return store


def _sweep(ray_head, tracking_uri, store, tmp_path, *extra) -> subprocess.Popen:
    """Start the sweep joining ``ray_head``; its output goes to ``tmp_path/sweep.log``."""
    from taskgrasp import paths

    env = {
        **os.environ,
        **ray_head.env,
        "MLFLOW_TRACKING_URI": tracking_uri,
        "TASKGRASP_DATASETS": str(store.root),
        "PYTHONPATH": str(paths.project_root()),
    }
    command = [
        sys.executable, "-m", "experiments.planner_comparison", "--multirun",
        "hydra/launcher=ray", f"hydra.launcher.ray.init.address={ray_head.address}",
        f"hydra.sweep.dir={tmp_path}/multirun", *SWEEP, *extra,
    ]  # fmt: skip
    with open(tmp_path / "sweep.log", "wb") as log:
        return subprocess.Popen(
            command, cwd=paths.project_root(), env=env, stdout=log, stderr=subprocess.STDOUT
        )


def _finish(proc: subprocess.Popen, tmp_path) -> tuple[int, str]:
    code = proc.wait(timeout=600)
    return code, (tmp_path / "sweep.log").read_text(errors="replace")


def _runs(tracking_uri, launcher: subprocess.Popen):
    """The parent runs made by ``launcher`` (its PID) and their children, by job number.

    Runs of other sweeps in the same store (a shared tracking server) are left out.
    """
    mlflow.set_tracking_uri(tracking_uri)
    runs = mlflow.search_runs(experiment_names=["planner_comparison"], output_format="list")
    parents = [
        r
        for r in runs
        if r.data.tags.get("taskgrasp.sweep") == "parent"
        and r.data.tags.get("taskgrasp.pid") == str(launcher.pid)
    ]
    ids = {r.info.run_id for r in parents}
    children = [r for r in runs if r.data.tags.get("mlflow.parentRunId") in ids]
    assert {r.data.tags["taskgrasp.sweep"] for r in children} <= {"child"}
    return parents, sorted(children, key=lambda r: int(r.data.tags["taskgrasp.sweep.job"]))


def _artifacts(client, run_id, path=None):
    for item in client.list_artifacts(run_id, path):
        yield from _artifacts(client, run_id, item.path) if item.is_dir else [item.path]


def test_ray_sweep_gives_one_parent_and_four_finished_children(
    ray_head, tracking_uri, store, tmp_path
):
    proc = _sweep(ray_head, tracking_uri, store, tmp_path)
    code, log = _finish(proc, tmp_path)
    assert code == 0, log[-4000:]
    (parent,), children = _runs(tracking_uri, proc)
    assert parent.info.status == "FINISHED"
    assert [c.info.status for c in children] == ["FINISHED"] * 4
    assert [c.data.tags["taskgrasp.sweep.job"] for c in children] == ["0", "1", "2", "3"]
    assert {c.data.tags["mlflow.parentRunId"] for c in children} == {parent.info.run_id}
    # the jobs ran in Ray's worker processes, not in the launcher
    assert parent.data.tags["taskgrasp.pid"] not in {c.data.tags["taskgrasp.pid"] for c in children}
    assert {(c.data.params["comparison.objects"], c.data.params["seed"]) for c in children} == JOBS
    assert {c.data.params["comparison.sa_budget.barrett"] for c in children} == {"30"}
    manifest = store.manifest("thumb_placements@1.1.0")
    client = mlflow.MlflowClient()
    for child in children:
        assert child.data.metrics["plans"] == 2.0
        assert child.data.metrics["seconds_total"] > 0
        (used,) = child.inputs.dataset_inputs
        assert used.dataset.name == "thumb_placements@1.1.0"
        assert used.dataset.digest == manifest.digest[:36]
        assert {t.key: t.value for t in used.tags}["mlflow.data.context"] == "labels"
        assert sorted(_artifacts(client, child.info.run_id)) == [
            "config/config.yaml",
            "notes/grasp_types.yaml",
            "tables/plans.csv",
            "tables/summary.csv",
        ]
        text = mlflow.artifacts.load_text(f"{child.info.artifact_uri}/tables/plans.csv")
        plans = pd.read_csv(io.StringIO(text))
        assert list(plans["planner"]) == ["thumb_refine", "graspit_sa"]
        assert list(plans["object"]) == [child.data.params["comparison.objects"][2:-2]] * 2
        assert list(plans["evaluations"])[1] == 30
    assert store.names() == ["thumb_placements"]  # the jobs published nothing


def test_a_killed_ray_worker_fails_its_job_and_the_sweep_the_others_finish(
    ray_head, tracking_uri, store, tmp_path
):
    pid_file = tmp_path / "held"
    proc = _sweep(
        ray_head, tracking_uri, store, tmp_path,
        "+hydra.callbacks.hold._target_=tests._ray_gate.HoldJob",
        "+hydra.callbacks.hold.job=1", f"+hydra.callbacks.hold.pid_file={pid_file}",
    )  # fmt: skip
    deadline = time.monotonic() + 300
    while not pid_file.exists():
        assert proc.poll() is None, _finish(proc, tmp_path)[1][-4000:]
        assert time.monotonic() < deadline, "job 1 never reached its run"
        time.sleep(0.1)
    pid, held_run = pid_file.read_text().split()
    assert int(pid) in ray_head.owned()  # a worker process of the Ray head, not the launcher
    os.kill(int(pid), signal.SIGKILL)
    code, log = _finish(proc, tmp_path)
    assert code == 1, log[-4000:]
    (parent,), children = _runs(tracking_uri, proc)
    assert not [r for r in children if r.info.status == "RUNNING"]
    status = {c.data.tags["taskgrasp.sweep.job"]: c.info.status for c in children}
    assert status == {"0": "FINISHED", "1": "FAILED", "2": "FINISHED", "3": "FINISHED"}
    assert parent.info.status == "FAILED"
    killed = children[1]
    assert killed.info.run_id == held_run and killed.info.end_time is not None
    assert killed.data.tags["taskgrasp.error"].startswith(
        "its Ray task failed: WorkerCrashedError: "
    )
    assert "sweep job #1 (comparison.objects=[mug] seed=1 " in log
    assert f"run {held_run} set FAILED" in log
