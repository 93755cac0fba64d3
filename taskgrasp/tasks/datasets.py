"""Builders of the ``twc`` and ``tms`` datasets (recipes ``conf/dataset/twc.yaml``, ``tms.yaml``).

Both builders run the same simulated demonstrations for the same seed: each task gets
``numpy.random.default_rng([base, crc32(task name)])`` with ``base`` drawn from the recipe's
generator, so the ``twc`` and ``tms`` versions of one seed describe the same trials, and a
task's trials do not depend on which other tasks the recipe lists.
"""

from __future__ import annotations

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
    ``dt`` (s)."""
    specs = _specs(params)
    # one base seed from the recipe's generator; each task's generator is seeded by (base,
    # crc32 of its name), so adding or removing a task leaves the others' trials unchanged
    base = int(rng.integers(0, 2**63 - 1))
    seeds = [[base, zlib.crc32(s.name.encode())] for s in specs]
    dt = float(params.get("dt", 1e-3))
    t0 = time.perf_counter()
    records = []
    for spec, seed in zip(specs, seeds, strict=True):
        t1 = time.perf_counter()
        recs = run_task(spec, np.random.default_rng(seed), dt=dt)
        records += recs
        msg = (
            f"taskgrasp.tasks: {spec.name}: {len(recs)} trials, "
            f"{sum(len(r.demo.times) for r in recs)} records in {time.perf_counter() - t1:.1f} s"
        )
        log.info(msg)
        print(msg, file=sys.stderr)
    seconds = time.perf_counter() - t0
    msg = f"taskgrasp.tasks: simulated {len(specs)} tasks in {seconds:.1f} s"
    log.info(msg)
    print(msg, file=sys.stderr)
    return records, {s.name: s.tool for s in specs}, seconds


def twc_dataset(params: dict[str, Any], rng: np.random.Generator):
    """The ``twc`` table (schema :data:`taskgrasp.data.schemas.TWC`)."""
    records, tools, _ = simulate_tasks(params, rng)
    return twc_table(records, tools)


def tms_dataset(params: dict[str, Any], rng: np.random.Generator):
    """The ``tms`` table (schema :data:`taskgrasp.data.schemas.TMS`)."""
    records, tools, _ = simulate_tasks(params, rng)
    return tms_table(records, tools)
