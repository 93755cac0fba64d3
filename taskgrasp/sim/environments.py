"""Task environments for simulated tool-use demonstrations (pybullet, static bodies).

Every environment is built in a pybullet client with its **task frame at the world origin**
(z up, the working surface at z = 0), so world coordinates are task-frame coordinates.

- ``table``: a static box 1.0 x 1.0 x 0.04 m whose top face is the plane z = 0.
- ``power_strip``: a table plus a strip body on it: a plate 0.02 m thick with one rectangular
  slot (clearance ``slot_clearance`` around the adapter's two prongs) ending on a floor
  ``slot_depth`` below the strip's top face; the slot's mouth centre is the task origin.
- ``cutting_board``: a wooden board ``size`` (x, y, thickness) lying on a table; the board's top
  face is the plane z = 0, centred on the origin. Cutting is modelled as the knife's edge pressed
  onto the board and drawn along it: pybullet's contact gives the normal force (the demonstrator's
  pressure) and a Coulomb friction force opposing the draw, ``|f_t| <= friction f_n``; the food's
  resistance to being sliced is **lumped into that effective coefficient** (``friction``: blade
  on board through the food, larger than steel on bare wood). Why: the task wrench needs the
  direction and size of the force on the blade, and in a drawing (slicing) cut the tangential
  resistance grows with the edge load; a fracture model of the food would change only the ratio
  ``f_t / f_n``, which the coefficient sets. For butter spreading the same board with a low
  coefficient stands for a buttered slice (butter acts as a lubricating film).
- ``shelf``: a table plus a shelf board (``board`` = x, y, thickness) whose top face is at
  ``height`` above the table, its centre at ``x`` along world x (free-standing: the shelf's
  supports are out of the tool's way and not modelled).
- ``socket``: a lamp socket as a **virtual thread**: no collision geometry; while the bulb's
  screw base is inside the socket (axial depth > 0) the socket applies a helical constraint
  force (a stiff spring-damper on the helix error ``z + pitch * theta / (2 pi)``, with the
  virtual-work-consistent torque about the axis), Coulomb-like thread friction torque
  ``mu * r * |F_axial|`` opposing the spin, a radial centring spring, and a stiff floor when
  the base is seated. It is an approximation of an E27 thread, stated as such in the dataset
  card. The socket mouth centre is the task origin, the axis is world z.

pybullet is imported only inside :mod:`taskgrasp.sim` (DESIGN.md).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

__all__ = ["ENVIRONMENTS", "Environment", "UnknownEnvironmentError", "build_environment"]


class UnknownEnvironmentError(KeyError):
    """An environment name that is not in :data:`ENVIRONMENTS`."""

    def __str__(self) -> str:  # KeyError quotes its message; show it plainly
        return str(self.args[0])


@dataclass
class Environment:
    """A built environment.

    Attributes
    ----------
    name : str
    bodies : list of int
        Static pybullet bodies the tool may touch.
    friction : float
        Coulomb coefficient of the environment's surfaces (the tool's own is 1.0, and pybullet
        multiplies the two, so this is the effective coefficient).
    virtual : callable or None
        ``virtual(p, R, v, w) -> (f_world (3,), tau_world (3,) about the COM, engaged bool)``: a
        force law the environment applies in addition to its contacts (the socket's thread).
    params : dict
    """

    name: str
    bodies: list = field(default_factory=list)
    friction: float = 0.5
    virtual: Callable | None = None
    params: dict = field(default_factory=dict)


def _box(pb, cid, half, pos, friction):
    shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=list(half), physicsClientId=cid)
    body = pb.createMultiBody(0.0, shape, basePosition=list(pos), physicsClientId=cid)
    pb.changeDynamics(body, -1, lateralFriction=friction, physicsClientId=cid)
    return body


def _table(pb, cid, friction=0.5, **_) -> Environment:
    body = _box(pb, cid, (0.5, 0.5, 0.02), (0, 0, -0.02), friction)
    return Environment("table", [body], friction, None, {"friction": friction})


def _power_strip(
    pb, cid, friction=0.4, slot_width=0.0165, slot_height=0.0085, slot_depth=0.019, **_
) -> Environment:
    """Slot along world z: width along y (the prongs' spread), height along x."""
    t = 0.025  # strip top plate height above the table
    bodies = [_box(pb, cid, (0.5, 0.5, 0.02), (0, 0, -0.02 - t), friction)]
    w, h, half_len = slot_width / 2, slot_height / 2, 0.04
    zc = -t / 2  # plates fill -t..0
    # four blocks around the slot (the strip's top face is z = 0)
    bodies.append(_box(pb, cid, (half_len, (half_len - w) / 2, t / 2),
                       (0, w + (half_len - w) / 2, zc), friction))  # fmt: skip
    bodies.append(_box(pb, cid, (half_len, (half_len - w) / 2, t / 2),
                       (0, -w - (half_len - w) / 2, zc), friction))  # fmt: skip
    bodies.append(_box(pb, cid, ((half_len - h) / 2, w, t / 2), (h + (half_len - h) / 2, 0, zc),
                       friction))  # fmt: skip
    bodies.append(_box(pb, cid, ((half_len - h) / 2, w, t / 2), (-h - (half_len - h) / 2, 0, zc),
                       friction))  # fmt: skip
    # slot floor
    bodies.append(_box(pb, cid, (h, w, (t - slot_depth) / 2), (0, 0, -t + (t - slot_depth) / 2),
                       friction))  # fmt: skip
    return Environment(
        "power_strip",
        bodies,
        friction,
        None,
        dict(friction=friction, slot_width=slot_width, slot_height=slot_height,
             slot_depth=slot_depth),
    )  # fmt: skip


def _cutting_board(pb, cid, friction=0.6, size=(0.30, 0.20, 0.015), **_) -> Environment:
    sx, sy, t = (float(v) for v in size)
    table = _box(pb, cid, (0.5, 0.5, 0.02), (0, 0, -t - 0.02), 0.5)
    board = _box(pb, cid, (sx / 2, sy / 2, t / 2), (0, 0, -t / 2), friction)
    return Environment(
        "cutting_board", [table, board], friction, None, {"friction": friction, "size": [sx, sy, t]}
    )


def _shelf(
    pb, cid, friction=0.5, height=0.30, x=0.45, board=(0.30, 0.60, 0.018), **_
) -> Environment:
    bx, by, t = (float(v) for v in board)
    height, x = float(height), float(x)
    if x - bx / 2 < 0.0 or height < 0.05:
        raise ValueError(
            f"shelf: expected the board in front of the origin (x - board[0] / 2 >= 0) and "
            f"height >= 0.05 m; found x={x}, board={list(board)}, height={height}"
        )
    table = _box(pb, cid, (0.5, 0.5, 0.02), (0, 0, -0.02), friction)
    shelf = _box(pb, cid, (bx / 2, by / 2, t / 2), (x, 0, height - t / 2), friction)
    return Environment(
        "shelf",
        [table, shelf],
        friction,
        None,
        {"friction": friction, "height": height, "x": x, "board": [bx, by, t]},
    )


def _socket(
    pb,
    cid,
    friction=0.3,
    pitch=0.0036,
    thread_radius=0.013,
    depth=0.020,
    stiffness=4000.0,
    damping=8.0,
    base_offset=0.0,
    axis_sign=1.0,
    **_,
) -> Environment:
    """Virtual threaded socket on world z; ``base_offset``: COM-to-inserted-tip distance (m);
    ``axis_sign``: +1 if the tool's +x points from the inserted tip to the COM, -1 if its -x
    does (a screwdriver: blade at +x)."""
    state = {"theta": 0.0, "R_prev": None, "z_engage": None}

    def virtual(p, R, v, w):
        axis = axis_sign * R[:, 0]  # the screw axis, from the inserted tip to the COM
        tip = p - base_offset * axis  # the base tip in the world
        d = -tip[2]  # insertion depth below the socket mouth
        if d <= 0.0:
            state["theta"], state["R_prev"] = 0.0, R.copy()
            return np.zeros(3), np.zeros(3), False
        # accumulated spin about world z (screwing in = rotating about -z: right-hand thread)
        if state["R_prev"] is not None:
            dR = R @ state["R_prev"].T
            state["theta"] += np.arctan2(dR[1, 0] - dR[0, 1], dR[0, 0] + dR[1, 1])
        state["R_prev"] = R.copy()
        k_h = pitch / (2 * np.pi)
        # helix: depth d = -k_h * theta (theta negative when screwing in)
        err = d + k_h * state["theta"]
        err_dot = -v[2] + k_h * w[2]
        fz_h = stiffness * err + damping * err_dot  # pushes the bulb up when too deep
        f = np.zeros(3)
        tau = np.zeros(3)
        f[2] = fz_h
        tau[2] = stiffness * err * k_h + damping * err_dot * k_h  # virtual work: tau = k_h * F
        # thread friction opposing the spin, proportional to the thread load
        tau[2] += -np.tanh(w[2] / 0.05) * friction * thread_radius * abs(fz_h)
        # radial centring (the socket's wall) on the base tip, about the COM
        f_rad = -stiffness * np.array([tip[0], tip[1], 0.0]) - damping * np.array([v[0], v[1], 0])
        f += f_rad
        r = (tip - p).tolist()  # r x f_rad (np.cross's overhead dominates per step)
        tau += np.array([r[1] * f_rad[2] - r[2] * f_rad[1], r[2] * f_rad[0] - r[0] * f_rad[2],
                         r[0] * f_rad[1] - r[1] * f_rad[0]])  # fmt: skip
        # floor: the base seats at ``depth``
        if d > depth:
            f_floor = 20 * stiffness * (d - depth) - 2 * damping * v[2]
            f[2] += f_floor
            tau[2] += -np.tanh(w[2] / 0.05) * 2 * friction * thread_radius * abs(f_floor)
        return f, tau, True

    return Environment(
        "socket",
        [],
        friction,
        virtual,
        dict(friction=friction, pitch=pitch, thread_radius=thread_radius, depth=depth,
             stiffness=stiffness, damping=damping, axis_sign=axis_sign),
    )  # fmt: skip


def _free_space(pb, cid, **_) -> Environment:
    return Environment("free_space", [], 0.0, None, {})


#: Environment builders by name: ``ENVIRONMENTS[name](pybullet, client_id, **params)``.
ENVIRONMENTS: dict[str, Callable[..., Environment]] = {
    "table": _table,
    "power_strip": _power_strip,
    "socket": _socket,
    "cutting_board": _cutting_board,
    "shelf": _shelf,
    "free_space": _free_space,
}


def build_environment(name: str, pb, cid: int, **params) -> Environment:
    """Build environment ``name`` in client ``cid``; unknown names raise a clear error."""
    if name not in ENVIRONMENTS:
        raise UnknownEnvironmentError(
            f"environment {name!r} is unknown; expected one of {', '.join(ENVIRONMENTS)}. "
            "Add a builder to taskgrasp.sim.environments.ENVIRONMENTS or fix the task config."
        )
    return ENVIRONMENTS[name](pb, cid, **params)
