"""Builders of the ``twc`` and ``tms`` datasets (recipes ``conf/dataset/twc.yaml``, ``tms.yaml``).

Both builders run the same simulated demonstrations for the same seed: each task gets
``numpy.random.default_rng([base, crc32(task name)])`` with ``base`` drawn from the recipe's
generator, so the ``twc`` and ``tms`` versions of one seed describe the same trials, and a
task's trials do not depend on which other tasks the recipe lists. The process keeps the last
simulation, so building ``twc`` and then ``tms`` from the same seed and parameters in one process
(``taskgrasp datasets build twc tms``) simulates once and gives the same rows as two builds.
"""

from __future__ import annotations

import json
import logging
import sys
import time
import zlib
from typing import Any

import numpy as np

from .demos import run_task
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


def simulate_tasks(params: dict[str, Any], rng: np.random.Generator):
    """``(records, tools, seconds)``: every trial of every task in ``params['tasks']`` (None =
    every config in conf/task/), optional ``demonstrators``/``trials`` overrides, physics step
    ``dt`` (s). The same parameters and seed as the previous call return its result (the
    records are shared: treat them as read-only)."""
    # one base seed from the recipe's generator; each task's generator is seeded by (base,
    # crc32 of its name), so adding or removing a task leaves the others' trials unchanged
    base = int(rng.integers(0, 2**63 - 1))
    key = (json.dumps(params, sort_keys=True, default=str), base)
    if not (_LAST and _LAST[0][0] == key):
        _LAST[:] = [(key, _simulate(_specs(params), base, float(params.get("dt", 1e-3))))]
    return _LAST[0][1]


def _simulate(specs: list[TaskSpec], base: int, dt: float):
    seeds = [[base, zlib.crc32(s.name.encode())] for s in specs]
    t0 = time.perf_counter()
    records = []
    for spec, seed in zip(specs, seeds, strict=True):
        t1 = time.perf_counter()
        recs = run_task(spec, np.random.default_rng(seed), dt=dt)
        records += recs
        _say(
            f"taskgrasp.tasks: {spec.name}: {len(recs)} trials, "
            f"{sum(len(r.demo.times) for r in recs)} records in {time.perf_counter() - t1:.1f} s"
        )
    seconds = time.perf_counter() - t0
    _say(f"taskgrasp.tasks: simulated {len(specs)} tasks in {seconds:.1f} s")
    return records, {s.name: s.tool for s in specs}, seconds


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
