"""Task specifications: which tool, which environment, which trajectory and how it varies.

A task is a YAML file ``conf/task/<name>.yaml`` (a Hydra config group, so users add their own);
:func:`load_task` reads one into a validated :class:`TaskSpec` (the library reads YAML with
OmegaConf and never imports Hydra).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

from taskgrasp import paths
from taskgrasp.models.objects import OBJECTS
from taskgrasp.sim.demonstration import ControllerGains
from taskgrasp.sim.environments import ENVIRONMENTS

from .trajectories import TRAJECTORIES

__all__ = ["TaskSpec", "TaskSpecError", "load_task", "task_names"]


class TaskSpecError(ValueError):
    """A task config that names an unknown object, environment, trajectory or key."""


@dataclass(frozen=True)
class TaskSpec:
    """A simulated demonstration task.

    Parameters
    ----------
    name : str
        Task name (the config file's stem), e.g. ``pencil_writing``.
    tool : str
        Key of :data:`taskgrasp.models.objects.OBJECTS`.
    environment : str
        Key of :data:`taskgrasp.sim.environments.ENVIRONMENTS`.
    trajectory : str
        Key of :data:`taskgrasp.tasks.trajectories.TRAJECTORIES`.
    env_params : dict
        Keyword arguments of the environment builder (friction, slot sizes, thread pitch ...).
    params : dict
        Fixed keyword arguments of the trajectory generator.
    variation : dict
        ``name -> [low, high]``: the demonstrator-varied parameters (``speed``, ``pressure``,
        ``angle``, ``path``; units per task, documented in its YAML). Each demonstrator draws a
        style uniformly in the range; each trial jitters the style by ``trial_jitter`` of the
        range (uniform), clipped to the range.
    trial_jitter : float
        Fraction of each range a trial varies around its demonstrator's style.
    demonstrators : int
        Number of simulated demonstrators ("subjects").
    trials : int
        Trials per demonstrator.
    gains : dict
        Keyword arguments of :class:`taskgrasp.sim.demonstration.ControllerGains`.
    description : str
    """

    name: str
    tool: str
    environment: str
    trajectory: str
    env_params: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    variation: dict = field(default_factory=dict)
    trial_jitter: float = 0.1
    demonstrators: int = 3
    trials: int = 5
    gains: dict = field(default_factory=dict)
    description: str = ""

    def __post_init__(self):
        where = f"task {self.name!r}"
        if self.tool not in OBJECTS:
            raise TaskSpecError(
                f"{where}: tool {self.tool!r} is not in the object library; expected one of "
                f"{', '.join(OBJECTS)}. Fix 'tool' in conf/task/{self.name}.yaml."
            )
        if self.environment not in ENVIRONMENTS:
            raise TaskSpecError(
                f"{where}: environment {self.environment!r} is unknown; expected one of "
                f"{', '.join(ENVIRONMENTS)}. Fix 'environment' in conf/task/{self.name}.yaml."
            )
        if self.trajectory not in TRAJECTORIES:
            raise TaskSpecError(
                f"{where}: trajectory {self.trajectory!r} is unknown; expected one of "
                f"{', '.join(TRAJECTORIES)}."
            )
        known = {"speed", "pressure", "angle", "path"}
        for key, rng in self.variation.items():
            if key not in known:
                raise TaskSpecError(
                    f"{where}: variation {key!r} is unknown; expected some of {sorted(known)}"
                )
            if len(rng) != 2 or not float(rng[0]) <= float(rng[1]):
                raise TaskSpecError(
                    f"{where}: variation {key} must be [low, high] with low <= high; found {rng}"
                )
        missing = known - set(self.variation)
        if missing:
            raise TaskSpecError(
                f"{where}: variation lacks {sorted(missing)}; give each of speed, pressure, "
                "angle, path a [low, high] range (low == high to keep it fixed)."
            )
        if self.demonstrators < 1 or self.trials < 1:
            raise TaskSpecError(
                f"{where}: demonstrators and trials must be >= 1; found "
                f"{self.demonstrators} and {self.trials}"
            )
        bad = set(self.gains) - {f.name for f in fields(ControllerGains)}
        if bad:
            raise TaskSpecError(f"{where}: unknown controller gains {sorted(bad)}")

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TaskSpec:
        """Build from a plain dict, naming unknown or missing keys."""
        allowed = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - allowed)
        if unknown:
            raise TaskSpecError(
                f"task {data.get('name', '?')!r} has unknown keys {unknown}; allowed: "
                f"{sorted(allowed)}"
            )
        missing = sorted({"name", "tool", "environment", "trajectory"} - set(data))
        if missing:
            raise TaskSpecError(f"task {data.get('name', '?')!r} lacks keys {missing}")
        return cls(**data)


def _task_dir() -> Path:
    return paths.conf_dir() / "task"


def task_names() -> list[str]:
    """The task configs in ``conf/task/``."""
    return sorted(p.stem for p in _task_dir().glob("*.yaml"))


def load_task(name_or_path: str | Path) -> TaskSpec:
    """Read ``conf/task/<name>.yaml`` (or a YAML path) into a :class:`TaskSpec`."""
    from omegaconf import OmegaConf

    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = _task_dir() / f"{name_or_path}.yaml"
    if not path.is_file():
        raise TaskSpecError(
            f"task config {path} does not exist; tasks in {_task_dir()}: {', '.join(task_names())}"
        )
    data = OmegaConf.to_container(OmegaConf.load(path), resolve=True)
    data.setdefault("name", path.stem)
    return TaskSpec.from_dict(data)
