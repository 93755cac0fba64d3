"""Builders of the ``twc`` and ``tms`` datasets (recipes ``conf/dataset/twc.yaml``, ``tms.yaml``).

Both builders run the same simulated demonstrations for the same seed: each task gets
``numpy.random.default_rng([base, crc32(task name)])`` with ``base`` drawn from the recipe's
generator, so the ``twc`` and ``tms`` versions of one seed describe the same trials, and a
task's trials do not depend on which other tasks the recipe lists. The process keeps the last
simulation, so building ``twc`` and then ``tms`` from the same seed and parameters in one process
(``taskgrasp datasets build twc tms``) simulates once and gives the same rows as two builds.
Every trial gets its own physics client, so the trials run in worker processes (one per core)
and give the same rows as a serial run.
"""

from __future__ import annotations

import functools
import json
import logging
import multiprocessing
import os
import sys
import time
import zlib
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np
from tqdm.auto import tqdm

from .demos import DemoRecord, draw_variations, run_trial
from .spec import TaskSpec, load_task, task_names
from .tms import tms_table
from .twc import twc_table

__all__ = ["simulate_tasks", "tms_dataset", "twc_dataset"]

log = logging.getLogger(__name__)

#: The last simulation of this process: ``(key, (records, tools, seconds))``.
_LAST: list = []


def _specs(params: dict[str, Any]) -> list[TaskSpec]:
    names = params.get("tasks") or task_names()
    specs = [load_task(n) for n in names]
    over = {k: params[k] for k in ("demonstrators", "trials") if params.get(k) is not None}
    if over:
        import dataclasses

        specs = [dataclasses.replace(s, **over) for s in specs]
    return specs


def simulate_tasks(params: dict[str, Any], rng: np.random.Generator, *, workers: int | None = None):
    """``(records, tools, seconds)``: every trial of every task in ``params['tasks']`` (None =
    every config in conf/task/), optional ``demonstrators``/``trials`` overrides, physics step
    ``dt`` (s). ``workers``: processes running the trials (None = one per core; 1 = in this
    process); the rows do not depend on it. The same parameters and seed as the previous call
    return its result (the records are shared: treat them as read-only)."""
    # one base seed from the recipe's generator; each task's generator is seeded by (base,
    # crc32 of its name), so adding or removing a task leaves the others' trials unchanged
    base = int(rng.integers(0, 2**63 - 1))
    key = (json.dumps(params, sort_keys=True, default=str), base)
    if not (_LAST and _LAST[0][0] == key):
        dt = float(params.get("dt", 1e-3))
        _LAST[:] = [(key, _simulate(_specs(params), base, dt, workers))]
    return _LAST[0][1]


def _simulate(specs: list[TaskSpec], base: int, dt: float, workers: int | None):
    # the draws are made here, in order, from each task's own generator; only the physics
    # (one fresh pybullet client per trial) runs in the workers
    jobs = [
        (spec, dem, trial, draw)
        for spec in specs
        for dem, trial, draw in draw_variations(
            spec, np.random.default_rng([base, zlib.crc32(spec.name.encode())])
        )
    ]
    workers = min(len(jobs), workers or os.cpu_count() or 1)
    t0 = time.perf_counter()
    demos = _run_trials(jobs, dt, workers)
    records = [
        DemoRecord(s.name, dem, trial, draw, demo)
        for (s, dem, trial, draw), demo in zip(jobs, demos, strict=True)
    ]
    for spec in specs:
        recs = [r for r in records if r.task == spec.name]
        _say(
            f"taskgrasp.tasks: {spec.name}: {len(recs)} trials, "
            f"{sum(len(r.demo.times) for r in recs)} records"
        )
    seconds = time.perf_counter() - t0
    _say(f"taskgrasp.tasks: simulated {len(specs)} tasks in {seconds:.1f} s ({workers} processes)")
    return records, {s.name: s.tool for s in specs}, seconds


def _run_trials(jobs: list, dt: float, workers: int) -> list:
    """The demonstrations of ``jobs`` in order, with a progress bar."""
    args = ([j[0] for j in jobs], [j[3] for j in jobs])
    simulate = functools.partial(run_trial, dt=dt)
    bar = {"total": len(jobs), "desc": "demonstrations", "unit": "trial", "disable": None}
    if workers <= 1:
        return list(tqdm(map(simulate, *args), **bar))
    # spawn: the workers inherit no pybullet or thread state from this process
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        return list(tqdm(pool.map(simulate, *args), **bar))


def _say(msg: str) -> None:
    log.info(msg)
    print(msg, file=sys.stderr)


def twc_dataset(params: dict[str, Any], rng: np.random.Generator):
    """The ``twc`` table (schema :data:`taskgrasp.data.schemas.TWC`)."""
    records, tools, _ = simulate_tasks(params, rng)
    return twc_table(records, tools)


def tms_dataset(params: dict[str, Any], rng: np.random.Generator):
    """The ``tms`` table (schema :data:`taskgrasp.data.schemas.TMS`)."""
    records, tools, _ = simulate_tasks(params, rng)
    return tms_table(records, tools)
