"""The demonstrations behind twc/tms give the same rows in worker processes as serially."""

from __future__ import annotations

import numpy as np

from taskgrasp.tasks import datasets as task_datasets
from taskgrasp.tasks.tms import tms_table
from taskgrasp.tasks.twc import twc_table


def test_demonstrations_in_worker_processes_equal_a_serial_run(monkeypatch):
    # every trial has its own physics client, so where it runs cannot change its rows
    params = {"tasks": ["mouse_sliding", "hammer_strike"], "demonstrators": 1, "trials": 2}
    tables = []
    for workers in (1, 2):
        monkeypatch.setattr(task_datasets, "_LAST", [])
        records, tools, _ = task_datasets.simulate_tasks(
            params, np.random.default_rng(5), workers=workers
        )
        assert [(r.task, r.trial) for r in records] == [
            ("mouse_sliding", 0), ("mouse_sliding", 1), ("hammer_strike", 0), ("hammer_strike", 1)
        ]  # fmt: skip
        tables.append((twc_table(records, tools), tms_table(records, tools)))
    assert tables[0][0].num_rows > 0 and tables[0][1].num_rows > 0
    assert tables[0][0].equals(tables[1][0]) and tables[0][1].equals(tables[1][1])
