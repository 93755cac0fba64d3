"""A Hydra callback that holds one job of a sweep inside its MLflow run (for kill tests).

Added to a sweep with ``+hydra.callbacks.hold._target_=tests._ray_gate.HoldJob
+hydra.callbacks.hold.job=N +hydra.callbacks.hold.pid_file=PATH``: in job ``N`` only, once
:func:`experiments._tracking.tracked_run` has created the run (params and config logged), the
job writes ``"<pid> <run id>"`` of its process to ``pid_file`` and waits there, at most
``seconds``, for the test to kill the process. Other jobs run as usual.
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback


class HoldJob(Callback):
    """Hold job ``job`` of a sweep in its run; its PID and run id go to ``pid_file``."""

    def __init__(self, job: int, pid_file: str, seconds: float = 300.0) -> None:
        self.job, self.pid_file, self.seconds = int(job), Path(pid_file), float(seconds)

    def on_job_start(self, config: Any, **kwargs: Any) -> None:
        if int(config.hydra.job.num) != self.job:
            return
        from experiments import _tracking

        start = _tracking.TrackedRun.__init__
        pid_file, seconds = self.pid_file, self.seconds

        def hold(tracked, run) -> None:
            start(tracked, run)
            partial = pid_file.with_name(pid_file.name + ".partial")
            partial.write_text(f"{os.getpid()} {run.info.run_id}")
            partial.rename(pid_file)
            deadline = time.monotonic() + seconds
            while time.monotonic() < deadline:
                time.sleep(0.1)
            raise TimeoutError(f"job {config.hydra.job.num} was held {seconds:.0f} s, not killed")

        _tracking.TrackedRun.__init__ = hold
