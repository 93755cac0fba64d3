"""Built-in task motion sequences (SYNTHETIC): light-bulb screwing, hammer strikes, cup pour.

These are documented, hand-written tool trajectories for the motion-effort experiment until the
task-model datasets provide simulated TMS recordings. They are not the dissertation's
demonstrations. Each generator returns a :class:`TaskMotion`: tool (object) poses in the task
frame over time, the contact wrench the environment applies to the tool (object frame, torque
about the object origin = its centre of mass; gravity is *not* in it, the tool's weight enters
the dynamics as payload), and the tool's mass.

Profiles use the minimum-jerk blend ``s(u) = 10 u^3 - 15 u^4 + 6 u^5`` (zero velocity and
acceleration at both ends of each segment). Object frames:

- ``light_bulb``: origin at the bulb's centre of mass, z along the screw axis (towards the glass
  dome), the socket below. Screwing in = rotating about -z (right-hand thread, seen from above:
  clockwise) while advancing down by the E27 thread pitch (3.6 mm per turn).
- ``hammer``: origin at the centre of mass, x along the handle towards the head, z along the
  striking direction of the head face reversed (the face points along -z). The hammer swings
  about a pivot on the handle axis 0.30 m behind the centre of mass (a forearm-and-wrist swing).
- ``cup``: origin at the centre of mass, z along the cup axis (opening up); lift, then tilt about
  a horizontal axis through the rim to pour, then back.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = ["BUILTIN_MOTIONS", "TaskMotion", "cup_pour", "hammer_strike", "light_bulb_screw"]


@dataclass
class TaskMotion:
    """A task motion sequence (TMS) with its contact wrench.

    Attributes
    ----------
    name : str
    times : (N,) array, s
    T_task_object : (N, 4, 4) array
        Tool poses in the task frame, m.
    wrench : (N, 6) array
        Contact wrench on the tool ``[f, tau]`` in the object frame, torque about the object
        origin, N and N m (gravity excluded).
    tool_mass : float
        kg (a point mass at the object origin for the dynamics).
    source : str
        ``"synthetic"`` for the built-ins.
    description : str
    params : dict
    """

    name: str
    times: np.ndarray
    T_task_object: np.ndarray
    wrench: np.ndarray
    tool_mass: float
    source: str = "synthetic"
    description: str = ""
    params: dict = field(default_factory=dict)


def _min_jerk(u: np.ndarray) -> np.ndarray:
    u = np.clip(u, 0.0, 1.0)
    return u**3 * (10 - 15 * u + 6 * u**2)


def _piecewise(t: np.ndarray, knots, values) -> np.ndarray:
    """Minimum-jerk blends between ``values[k]`` at ``knots[k]`` (held outside the knots)."""
    out = np.full(t.shape, float(values[0]))
    for k in range(len(knots) - 1):
        t0, t1 = knots[k], knots[k + 1]
        inside = (t >= t0) & (t <= t1)
        s = _min_jerk((t[inside] - t0) / (t1 - t0))
        out[inside] = values[k] + (values[k + 1] - values[k]) * s
    out[t > knots[-1]] = values[-1]
    return out


def _poses(rotations: np.ndarray, positions: np.ndarray) -> np.ndarray:
    T = np.zeros((len(positions), 4, 4))
    T[:, :3, :3] = rotations
    T[:, :3, 3] = positions
    T[:, 3, 3] = 1.0
    return T


def light_bulb_screw(
    *,
    n: int = 300,
    duration: float = 3.0,
    turn_deg: float = 270.0,
    pitch: float = 0.0036,
    screw_torque: float = 0.15,
    push_force: float = 3.0,
    mass: float = 0.05,
) -> TaskMotion:
    """Screw a bulb into a socket below it: ``turn_deg`` about the axis in one stroke.

    The contact wrench is a resisting torque ``screw_torque`` (N m) about +z (against the
    screwing rotation) ramping in with the thread engagement, plus the socket's reaction
    ``push_force`` (N) along +z. ``mass``: a household bulb, about 0.05 kg (project's value).
    """
    t = np.linspace(0.0, duration, n)
    s = _min_jerk(t / duration)
    angle = -np.deg2rad(turn_deg) * s
    rot = Rotation.from_rotvec(np.outer(angle, [0.0, 0.0, 1.0])).as_matrix()
    pos = np.zeros((n, 3))
    pos[:, 2] = -pitch * (np.deg2rad(turn_deg) / (2 * np.pi)) * s
    wrench = np.zeros((n, 6))
    wrench[:, 2] = push_force * s
    wrench[:, 5] = screw_torque * s
    return TaskMotion(
        "light_bulb",
        t,
        _poses(rot, pos),
        wrench,
        mass,
        description=f"screw a bulb in: {turn_deg:g} deg about its axis in {duration:g} s "
        "(synthetic)",
        params={"turn_deg": turn_deg, "pitch": pitch, "duration": duration},
    )


def hammer_strike(
    *,
    n: int = 300,
    strikes: int = 2,
    raise_s: float = 0.6,
    strike_s: float = 0.2,
    rest_s: float = 0.2,
    raise_deg: float = 45.0,
    pivot_distance: float = 0.30,
    impact_force: float = 60.0,
    impact_s: float = 0.01,
    mass: float = 0.665,
) -> TaskMotion:
    """Raise the hammer by ``raise_deg`` about the pivot, strike down, rest; ``strikes`` times.

    The impact is a contact force ``impact_force`` (N, along +z of the head face, i.e. the nail
    pushing back) for ``impact_s`` seconds at the end of each strike, applied at the head
    (0.10 m along x from the centre of mass). ``mass``: the YCB hammer, 0.665 kg.
    """
    cycle = raise_s + strike_s + rest_s
    duration = strikes * cycle
    t = np.linspace(0.0, duration, n)
    knots, values = [0.0], [0.0]
    for k in range(strikes):
        start = k * cycle
        knots += [start + raise_s, start + raise_s + strike_s, start + cycle]
        values += [np.deg2rad(raise_deg), 0.0, 0.0]
    phi = _piecewise(t, knots, values)
    # rotation about the object's y axis through the pivot at (-pivot_distance, 0, 0): raising
    # the head (positive phi) lifts it along +z
    rot = Rotation.from_rotvec(np.outer(-phi, [0.0, 1.0, 0.0])).as_matrix()
    pivot = np.array([-pivot_distance, 0.0, 0.0])
    pos = pivot - np.einsum("nij,j->ni", rot, pivot)
    wrench = np.zeros((n, 6))
    head = np.array([0.10, 0.0, 0.0])
    for k in range(strikes):
        hit = k * cycle + raise_s + strike_s
        on = (t >= hit - impact_s) & (t <= hit + impact_s)
        force = np.array([0.0, 0.0, impact_force])
        wrench[on, :3] = force
        wrench[on, 3:] = np.cross(head, force)
    return TaskMotion(
        "hammer",
        t,
        _poses(rot, pos),
        wrench,
        mass,
        description=f"{strikes} strikes, raise {raise_deg:g} deg in {raise_s:g} s, strike in "
        f"{strike_s:g} s (synthetic)",
        params={"strikes": strikes, "raise_deg": raise_deg, "strike_s": strike_s},
    )


def cup_pour(
    *,
    n: int = 300,
    lift: float = 0.15,
    tilt_deg: float = 100.0,
    radius: float = 0.04,
    height: float = 0.10,
    mass: float = 0.318,
) -> TaskMotion:
    """Lift a cup by ``lift`` (1.0 s), tilt ``tilt_deg`` about the rim to pour (1.2 s), hold
    (0.6 s), tilt back (1.2 s). ``mass``: YCB mug 0.118 kg + 0.2 kg of water (kept constant: the
    poured water is not modelled). No contact wrench."""
    knots = [0.0, 1.0, 2.2, 2.8, 4.0]
    t = np.linspace(0.0, knots[-1], n)
    z = _piecewise(t, knots[:2], [0.0, lift])
    tilt = _piecewise(t, knots, [0.0, 0.0, np.deg2rad(tilt_deg), np.deg2rad(tilt_deg), 0.0])
    rot = Rotation.from_rotvec(np.outer(-tilt, [1.0, 0.0, 0.0])).as_matrix()  # lip (+y) down
    rim = np.array([0.0, radius, 0.5 * height])  # the pouring lip, relative to the COM
    pos = rim - np.einsum("nij,j->ni", rot, rim)
    pos[:, 2] += z
    return TaskMotion(
        "cup",
        t,
        _poses(rot, pos),
        np.zeros((n, 6)),
        mass,
        description=f"lift {lift:g} m, pour by tilting {tilt_deg:g} deg about the rim (synthetic)",
        params={"lift": lift, "tilt_deg": tilt_deg},
    )


#: Registry of built-in task motions: name -> generator(**params) -> TaskMotion.
BUILTIN_MOTIONS = {"light_bulb": light_bulb_screw, "hammer": hammer_strike, "cup": cup_pour}
