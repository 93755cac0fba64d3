"""The launcher class of ``conf/hydra/launcher/ray.yaml`` (imported by every Hydra start-up:
no Ray or MLflow import here)."""

from __future__ import annotations

from collections.abc import Sequence

from hydra.core.utils import JobReturn
from hydra_plugins.hydra_ray_launcher.ray_launcher import RayLauncher


class TrackedRayLauncher(RayLauncher):
    """hydra-ray-launcher's launcher that waits for every job and fails the runs of dead workers.

    Configured as the plugin's (``ray.init``: arguments of ``ray.init``; ``ray.remote``: options
    of ``ray.remote`` for each job); :func:`experiments._ray_launcher.launch` does the work.
    """

    def launch(
        self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int
    ) -> Sequence[JobReturn]:
        from experiments._ray_launcher import launch

        return launch(self, job_overrides, initial_job_idx)
