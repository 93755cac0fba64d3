"""Run a task's simulated demonstrations: demonstrators x trials with seeded variations."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from taskgrasp.models.objects import get_object
from taskgrasp.sim.demonstration import ControllerGains, demonstrate

from .spec import TaskSpec
from .trajectories import TRAJECTORIES, tool_points

__all__ = ["DemoRecord", "draw_variations", "run_task", "run_trial"]

VARIED = ("speed", "pressure", "angle", "path")


@dataclass
class DemoRecord:
    """One trial: its task, demonstrator, trial index, drawn parameters and demonstration."""

    task: str
    demonstrator: str
    trial: int
    draw: dict
    demo: object  # taskgrasp.sim.demonstration.Demonstration


def draw_variations(spec: TaskSpec, rng: np.random.Generator) -> list[tuple[str, int, dict]]:
    """``(demonstrator, trial, draw)`` for every trial of ``spec``.

    Each demonstrator's style is uniform in each ``variation`` range; each trial adds a uniform
    jitter of ``+- trial_jitter x range`` and is clipped to the range. Draw order: per
    demonstrator, the style (speed, pressure, angle, path), then its trials' jitters.
    """
    out = []
    for d in range(spec.demonstrators):
        lo = np.array([float(spec.variation[k][0]) for k in VARIED])
        hi = np.array([float(spec.variation[k][1]) for k in VARIED])
        style = rng.uniform(lo, hi)
        for t in range(spec.trials):
            x = style + spec.trial_jitter * (hi - lo) * rng.uniform(-1, 1, size=len(VARIED))
            x = np.clip(x, lo, hi)
            out.append((f"d{d:02d}", t, dict(zip(VARIED, map(float, x), strict=True))))
    return out


def run_trial(spec: TaskSpec, draw: dict, *, dt: float = 1e-3, require_contact: bool = True):
    """Simulate one trial of ``spec`` with parameters ``draw``; returns a Demonstration."""
    tool = get_object(spec.tool)
    T_ref, ff = TRAJECTORIES[spec.trajectory](tool, dict(spec.params), draw, dt)
    env_params = dict(spec.env_params)
    if spec.environment == "socket":
        end = spec.params.get("end", "x-")
        tip = tool_points(tool)["tip_x-" if end == "x-" else "tip_x+"]
        env_params.setdefault("base_offset", float(abs(tip[0])))
        env_params.setdefault("axis_sign", 1.0 if end == "x-" else -1.0)
        env_params.setdefault("pitch", float(spec.params.get("pitch", 0.0036)))
        env_params.setdefault("depth", float(spec.params.get("depth", 0.020)))
    return demonstrate(
        tool,
        T_ref,
        environment=spec.environment,
        env_params=env_params,
        force_ff=ff,
        dt=dt,
        gains=ControllerGains(**spec.gains),
        require_contact=require_contact,
        settle=float(spec.params.get("settle", 0.2)),
    )


def run_task(spec: TaskSpec, rng: np.random.Generator, *, dt: float = 1e-3) -> list[DemoRecord]:
    """Every trial of ``spec`` (demonstrators x trials), variations drawn from ``rng``."""
    return [
        DemoRecord(spec.name, dem, trial, draw, run_trial(spec, draw, dt=dt))
        for dem, trial, draw in draw_variations(spec, rng)
    ]
