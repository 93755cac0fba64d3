"""SIMULATED pick-and-place demonstrations for force + motion learning (dissertation 3.1.3).

Motion: the compliant demonstrator of :func:`taskgrasp.sim.demonstration.demonstrate` carries
a library object (default the mug) in pybullet: it rests on the table, is lifted by ``height``,
carried by ``distance`` along world x, lowered onto the table and left there. The tool pose and
the hand's force come from the physics (100 Hz records).

Force: the dissertation measures the **grip (normal) force** of the index finger (Fig. 8);
pybullet's demonstrator holds the object by a wrench at its COM, not with fingers, so the
grip force is a documented model on top of the physics: a two-finger pinch with pad normals
along world y carries the hand's load force ``F`` (world) through friction, and a person grips
with a safety margin over the slip limit (Westling and Johansson 1984)::

    f_grip(t) = g(t) * (f_pre + (1 + margin) * |(F_x, F_z)| / (2 mu))

``g(t)`` ramps linearly 0 -> 1 over the grasp phase (on the table, before the lift) and
1 -> 0 over the release phase (after the object is set down): the demonstrator's grasp and
release. The simulated
demonstrator compensates most of the object's weight from the start (the table carries the
rest while it rests), so the load rises at lift-off by far less than a human's does; the grasp
ramp stands for that rise.

Phases (ground truth per record): ``grasp`` (on the table, grip building), ``lift`` (moving
up), ``place`` (carried and lowered), ``release`` (on the table, grip released).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from taskgrasp.models.objects import get_object
from taskgrasp.sim.demonstration import ControllerGains, demonstrate

__all__ = ["PHASES", "PickPlaceDemo", "pick_place_demos", "pick_place_reference"]

PHASES = ("grasp", "lift", "place", "release")


def _mj(u):
    u = np.clip(u, 0.0, 1.0)
    return u**3 * (10 - 15 * u + 6 * u**2)


@dataclass
class PickPlaceDemo:
    """One simulated pick and place.

    Attributes
    ----------
    time : (n,) s since the first record
    position : (n, 3) COM position, task (= world) frame, m (z up, table top at z = 0)
    load_force : (n, 3) the hand's force on the object, world frame, N (from the physics)
    grip_force : (n,) modelled grip normal force of one finger, N (module docstring)
    phase : (n,) int index into :data:`PHASES` (from the reference timing)
    draw : dict, the trial's parameters
    """

    time: np.ndarray
    position: np.ndarray
    load_force: np.ndarray
    grip_force: np.ndarray
    phase: np.ndarray
    draw: dict


def pick_place_reference(tool, draw: dict, dt: float):
    """Reference poses ``(M, 4, 4)`` per physics step and the phase boundaries (s).

    ``draw``: ``height`` (m), ``distance`` (m, along +x), ``speed`` (m/s, mean over each
    segment), ``grasp_time`` and ``release_time`` (s on the table before and after).
    """
    R_up = np.asarray(tool.T_design_object)[:3, :3]  # upright design orientation
    v = np.asarray(tool.mesh.vertices) @ R_up.T
    z0 = -v[:, 2].min() - 0.0002  # resting on the table (0.2 mm into it: a firm contact)
    h, d, speed = float(draw["height"]), float(draw["distance"]), float(draw["speed"])
    n_g, n_r = round(draw["grasp_time"] / dt), round(draw["release_time"] / dt)
    n_up, n_tr = max(2, round(h / speed / dt)), max(2, round(d / speed / dt))
    up = _mj(np.arange(1, n_up + 1) / n_up)
    tr = _mj(np.arange(1, n_tr + 1) / n_tr)
    z = np.concatenate([np.zeros(n_g), up, np.ones(n_tr), 1 - up, np.zeros(n_r)])
    x = np.concatenate([np.zeros(n_g + n_up), tr, np.ones(n_up + n_r)]) * d
    T = np.tile(np.eye(4), (len(z), 1, 1))
    T[:, :3, :3] = R_up
    T[:, 0, 3], T[:, 2, 3] = x, z0 + h * z
    bounds = np.cumsum([n_g, n_up, n_tr + n_up, n_r]) * dt  # end of each phase, s
    return T, bounds


def pick_place_demos(
    n: int,
    rng: np.random.Generator,
    *,
    tool_name: str = "mug",
    dt: float = 1e-3,
    mu: float = 0.6,
    margin: float = 0.4,
    preload: float = 0.5,
) -> list[PickPlaceDemo]:
    """``n`` SIMULATED pick-and-place demonstrations of ``tool_name``.

    Each draws ``height`` 0.10-0.12 m, ``distance`` 0.12-0.16 m, ``speed`` 0.18-0.22 m/s,
    ``grasp_time``/``release_time`` 0.55-0.65 s from ``rng`` (a person repeating one
    pick and place). Grip model (module docstring): friction ``mu``, safety ``margin``,
    ``preload`` (N).
    """
    tool = get_object(tool_name)
    demos = []
    for _ in range(n):
        draw = dict(height=rng.uniform(0.10, 0.12), distance=rng.uniform(0.12, 0.16),
                    speed=rng.uniform(0.18, 0.22), grasp_time=rng.uniform(0.55, 0.65),
                    release_time=rng.uniform(0.55, 0.65))  # fmt: skip
        T_ref, bounds = pick_place_reference(tool, draw, dt)
        demo = demonstrate(tool, T_ref, environment="table", env_params={"friction": 0.5},
                           dt=dt, gains=ControllerGains(stiffness=300.0, rot_stiffness=2.0),
                           settle=0.2)  # fmt: skip
        t = demo.times - demo.times[0]  # the first record at t = 0
        R = demo.T_world_tool[:, :3, :3]
        load = np.einsum("nij,nj->ni", R, demo.hand_wrench[:, :3])  # tool -> world frame
        tr = demo.times  # window end times, on the reference's clock like ``bounds``
        g = np.clip(tr / bounds[0], 0, 1) * np.clip((tr[-1] - tr) / (tr[-1] - bounds[2]), 0, 1)
        grip = g * (preload + (1 + margin) * np.hypot(load[:, 0], load[:, 2]) / (2 * mu))
        phase = np.searchsorted(bounds[:-1], demo.times, side="right")  # window end times
        demos.append(PickPlaceDemo(t, demo.T_world_tool[:, :3, 3].copy(), load, grip, phase,
                                   draw))  # fmt: skip
    return demos
