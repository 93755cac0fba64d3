"""Reference trajectories of the simulated demonstrator (task frame = world, z up, surface z=0).

A generator is ``gen(tool, params, draw, dt) -> (T_ref (M, 4, 4), force_ff (M, 3) or (M, 6))``:
reference tool poses per physics step and the demonstrator's feed-forward force (world, N), or
feed-forward wrench ``[f, tau]`` (world, torque about the COM) when the demonstrator presses at a
point away from the COM (the knife tasks). ``draw`` holds
the trial's ``speed``, ``pressure``, ``angle`` and ``path`` (units per generator below).
Segments use the minimum-jerk blend ``s(u) = 10 u^3 - 15 u^4 + 6 u^5``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = ["TRAJECTORIES", "tool_points"]


def _mj(u):
    u = np.clip(u, 0.0, 1.0)
    return u**3 * (10 - 15 * u + 6 * u**2)


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def _poses(R, p):
    T = np.zeros((len(p), 4, 4))
    T[:, :3, :3] = R
    T[:, :3, 3] = p
    T[:, 3, 3] = 1.0
    return T


def tool_points(tool) -> dict:
    """Named tool-frame points: ``tip_x+`` (farthest vertex along +x), ``tip_x-``, ``base_z-``
    (lowest z of the mesh), as (3,) arrays, m."""
    v = np.asarray(tool.mesh.vertices)
    return {
        "tip_x+": v[v[:, 0].argmax()].copy(),
        "tip_x-": v[v[:, 0].argmin()].copy(),
        "base_z-": np.array([0.0, 0.0, v[:, 2].min()]),
    }


def square_slide(tool, params, draw, dt):
    """Slide a tool on its flat base (tool -z down) around a square.

    ``path``: side (m); ``speed``: mean speed per side (m/s); ``pressure``: downward hand force
    (N); ``angle``: yaw of the tool relative to the square (rad).
    """
    side, speed = float(draw["path"]), float(draw["speed"])
    z0 = -tool_points(tool)["base_z-"][2] - float(params.get("sink", 0.0002))
    t_side = side / speed
    n_side = max(2, round(t_side / dt))
    corners = np.array([[0, 0], [side, 0], [side, side], [0, side], [0, 0]], float)
    corners -= side / 2
    hold = round(float(params.get("hold", 0.2)) / dt)
    pts = [np.repeat(corners[:1], hold, 0)]
    for k in range(4):
        s = _mj(np.arange(1, n_side + 1) / n_side)[:, None]
        pts.append(corners[k] + s * (corners[k + 1] - corners[k]))
    pts.append(np.repeat(corners[-1:], hold, 0))
    xy = np.concatenate(pts)
    p = np.column_stack([xy, np.full(len(xy), z0)])
    T = _poses(_rz(float(draw["angle"])), p)
    ff = np.zeros((len(p), 3))
    ff[:, 2] = -float(draw["pressure"])
    return T, ff


def writing(tool, params, draw, dt):
    """Write loops with the tool's ``tip_x+`` on the surface, the tool tilted.

    ``path``: loop radius (m); ``speed``: tip speed along the loops (m/s); ``pressure``: downward
    hand force (N); ``angle``: tilt of the tool axis from the vertical (rad), leaning back
    against the writing direction (+y). ``params``: ``loops`` (count), ``advance`` (m per loop).
    """
    a, speed = float(draw["path"]), float(draw["speed"])
    loops, adv = int(params.get("loops", 4)), float(params.get("advance", 0.012))
    tilt = float(draw["angle"])
    omega = speed / a
    T_total = loops * 2 * np.pi / omega
    ramp = float(params.get("ramp", 0.3))
    t = np.arange(round((T_total + 2 * ramp) / dt)) * dt
    u = np.clip(t - ramp, 0, T_total)
    # ease in/out the angular rate so the loop starts and ends at rest
    phase = omega * T_total * _mj(u / T_total)
    tip = np.column_stack(
        [a * (1 - np.cos(phase)), adv * phase / (2 * np.pi) - a * np.sin(phase), np.zeros_like(t)]
    )
    tip[:, 2] = -float(params.get("sink", 0.0002))
    # tool axis (+x, towards the tip) points down, leaning back along -y at the top
    x_t = np.array([0.0, np.sin(tilt), -np.cos(tilt)])
    y_t = np.array([1.0, 0.0, 0.0])
    R = np.column_stack([x_t, y_t, np.cross(x_t, y_t)])
    r_tip = tool_points(tool)["tip_x+"]
    p = tip - R @ r_tip
    ff = np.zeros((len(t), 3))
    ff[:, 2] = -float(draw["pressure"])
    return _poses(R, p), ff


def insertion(tool, params, draw, dt):
    """Insert the tool's ``tip_x+`` (prongs) down into a slot at the origin, hold, withdraw.

    ``path``: lateral offset of the approach from the slot centre (m); ``speed``: approach speed
    (m/s); ``pressure``: downward force while seated (N); ``angle``: tilt of the prongs from the
    vertical (rad). ``params``: ``start`` (tip height, m), ``seat`` (tip depth at the reference
    end, m), ``hold`` (s).
    """
    speed, off, tilt = float(draw["speed"]), float(draw["path"]), float(draw["angle"])
    start, seat = float(params.get("start", 0.012)), float(params.get("seat", 0.0185))
    hold = float(params.get("hold", 0.5))
    x_t = np.array([0.0, 0.0, -1.0])
    y_t = np.array([0.0, 1.0, 0.0])
    R = _ry(tilt) @ np.column_stack([x_t, y_t, np.cross(x_t, y_t)])
    r_tip = tool_points(tool)["tip_x+"]
    r_tip = np.array([r_tip[0], 0.0, 0.0])  # the prongs' centre line
    n_in = max(2, round((start + seat) / speed / dt))
    n_hold, n_rest = round(hold / dt), round(0.2 / dt)
    s = np.concatenate([np.zeros(n_rest), _mj(np.arange(1, n_in + 1) / n_in), np.ones(n_hold)])
    s = np.concatenate([s, 1 - _mj(np.arange(1, n_in + 1) / n_in), np.zeros(n_rest)])
    tip = np.zeros((len(s), 3))
    tip[:, 0] = off * (1 - s)  # the demonstrator corrects the offset on the way in
    tip[:, 2] = start - (start + seat) * s
    p = tip - R @ r_tip
    ff = np.zeros((len(s), 3))
    ff[:, 2] = -float(draw["pressure"]) * np.clip((s - 0.8) / 0.2, 0, 1)
    return _poses(R, p), ff


def screwing(tool, params, draw, dt):
    """Screw the tool's ``tip_x-`` end down into a socket at the origin about world z.

    ``path``: turns; ``speed``: spin rate (rad/s); ``pressure``: downward hand force (N);
    ``angle``: tilt of the tool axis from the vertical (rad). ``params``: ``pitch`` (m/turn),
    ``depth`` (seating depth, m), ``end`` (``"x-"``, default: the tool's -x end goes into the
    socket, as a bulb's base; ``"x+"``: its +x end, as a screwdriver's blade). Screwing in =
    rotating about -z (right-hand thread).
    """
    turns, rate = float(draw["path"]), float(draw["speed"])
    pitch, depth = float(params.get("pitch", 0.0036)), float(params.get("depth", 0.020))
    tilt = float(draw["angle"])
    total = 2 * np.pi * turns
    T_turn = total / rate  # mean spin rate = rate
    n_rest = round(0.2 / dt)
    n = max(2, round(T_turn / dt))
    theta = total * np.concatenate([np.zeros(n_rest), _mj(np.arange(1, n + 1) / n),
                                    np.ones(n_rest)])  # fmt: skip
    end = params.get("end", "x-")
    if end == "x-":  # tool +x up: the -x end below the COM
        base = -tool_points(tool)["tip_x-"][0]
        R0 = _ry(tilt) @ np.column_stack([[0, 0, 1.0], [1.0, 0, 0], [0, 1.0, 0]])
    elif end == "x+":  # tool +x down
        base = tool_points(tool)["tip_x+"][0]
        R0 = _ry(tilt) @ np.column_stack([[0, 0, -1.0], [1.0, 0, 0], [0, -1.0, 0]])
    else:
        raise ValueError(f"screwing: params.end must be 'x-' or 'x+', found {end!r}")
    d = np.minimum(pitch * theta / (2 * np.pi), depth + 0.001)
    R = np.stack([_rz(-a) @ R0 for a in theta])
    tip = np.column_stack([np.zeros_like(d), np.zeros_like(d), 0.0005 - d])
    axis = R[:, :, 0] * (1.0 if end == "x-" else -1.0)  # from the inserted end to the COM
    p = tip + base * axis
    ff = np.zeros((len(theta), 3))
    ff[:, 2] = -float(draw["pressure"])
    return _poses(R, p), ff


def lift_pour(tool, params, draw, dt):
    """Lift an upright tool (its design frame's z up) off the table, tilt it to pour, tilt it
    back and set it down.

    ``path``: lift height (m); ``speed``: mean lift speed (m/s); ``angle``: pour tilt about
    world x (rad); ``pressure``: downward hand force while resting on the table (N).
    ``params``: ``rest`` (s on the table at each end), ``pour_time`` (s per tilt), ``hold`` (s).
    """
    R_up = np.asarray(tool.T_design_object)[:3, :3]  # object axes in the upright design frame
    v = np.asarray(tool.mesh.vertices) @ R_up.T
    z0 = -v[:, 2].min() - float(params.get("sink", 0.0002))
    h, speed, tilt = float(draw["path"]), float(draw["speed"]), float(draw["angle"])
    rest, t_pour = float(params.get("rest", 0.3)), float(params.get("pour_time", 1.0))
    hold = float(params.get("hold", 0.4))
    n_r, n_l, n_p, n_h = (max(2, round(x / dt)) for x in (rest, h / speed, t_pour, hold))
    up = _mj(np.arange(1, n_l + 1) / n_l)
    tl = _mj(np.arange(1, n_p + 1) / n_p)
    z = np.concatenate([np.zeros(n_r), up, np.ones(2 * n_p + n_h), 1 - up, np.zeros(n_r)])
    a = np.concatenate([np.zeros(n_r + n_l), tl, np.ones(n_h), 1 - tl, np.zeros(n_l + n_r)])
    c, s_ = np.cos(tilt * a), np.sin(tilt * a)
    Rx = np.zeros((len(a), 3, 3))
    Rx[:, 0, 0] = 1.0
    Rx[:, 1, 1], Rx[:, 1, 2], Rx[:, 2, 1], Rx[:, 2, 2] = c, -s_, s_, c
    R = Rx @ R_up
    p = np.column_stack([np.zeros_like(z), np.zeros_like(z), z0 + h * z])
    ff = np.zeros((len(z), 3))
    ff[:, 2] = -float(draw["pressure"]) * (z == 0)
    return _poses(R, p), ff


def strike(tool, params, draw, dt):
    """Strike the surface with the face at the tool's +y end (a hammer head), then lift back.

    The reference moves the face from ``path`` (m) above the surface to ``path`` below it and
    back (min-jerk, mean speed ``speed`` m/s, so the face meets the surface at the peak speed,
    1.875 x the mean); the surface stops it: an impact. ``angle``: tilt about world x (rad);
    ``pressure``: unused (give [0, 0]). ``params``: ``rest`` (s before and after).
    """
    v = np.asarray(tool.mesh.vertices)
    top = v[:, 1] > v[:, 1].max() - 1e-4
    face = np.array([v[top, 0].mean(), v[:, 1].max(), v[top, 2].mean()])
    h, speed = float(draw["path"]), float(draw["speed"])
    x_t, y_t = np.array([1.0, 0, 0]), np.array([0, 0, -1.0])
    R = _rx(float(draw["angle"])) @ np.column_stack([x_t, y_t, np.cross(x_t, y_t)])
    n_r = round(float(params.get("rest", 0.3)) / dt)
    n = max(2, round(2 * h / speed / dt))
    s = _mj(np.arange(1, n + 1) / n)
    z = np.concatenate([np.full(n_r, h), h - 2 * h * s, -h + 2 * h * s, np.full(n_r, h)])
    face_w = np.column_stack([np.zeros_like(z), np.zeros_like(z), z])
    p = face_w - R @ face
    return _poses(np.broadcast_to(R, (len(z), 3, 3)), p), np.zeros((len(z), 3))


def _lowest(tool, R: np.ndarray) -> np.ndarray:
    """The tool-frame mesh vertex lowest in the world when the tool has orientation ``R``."""
    v = np.asarray(tool.mesh.vertices)
    return v[np.argmin(v @ R[2])].copy()


def _axis_rot(axis: np.ndarray, a: float) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_rotvec(a * np.asarray(axis, float) / np.linalg.norm(axis)).as_matrix()


def _seg(n: int) -> np.ndarray:
    """Min-jerk blend over ``n`` steps, ending at 1."""
    return _mj(np.arange(1, n + 1) / n)


def draw_cut(tool, params, draw, dt):
    """Cutting strokes: the knife's edge pressed onto the board and drawn back along the blade.

    The blade stands vertical, its edge (tool ``-y``) down and its tip (tool ``+x``) towards
    world +x, pitched tip-down by ``angle``; per stroke the demonstrator lowers the edge onto
    the board, draws it towards the handle (world -x) over ``path`` while pressing, lifts it and
    returns it in the air (a one-directional cutting motion, dissertation section 4.3).

    ``path``: stroke length (m); ``speed``: mean draw speed (m/s); ``pressure``: downward hand
    force while drawing (N, on top of holding the tool's weight); ``angle``: pitch of the blade
    from the horizontal, tip down (rad). ``params``: ``strokes``, ``lift`` (edge height between
    strokes, m), ``lower`` (s to lower or lift), ``return_speed`` (m/s), ``sink`` (m).
    """
    L, speed, a = float(draw["path"]), float(draw["speed"]), float(draw["angle"])
    strokes, lift = int(params.get("strokes", 3)), float(params.get("lift", 0.02))
    t_low, v_ret = float(params.get("lower", 0.2)), float(params.get("return_speed", 0.3))
    sink = float(params.get("sink", 0.0002))
    x_t = np.array([np.cos(a), 0.0, -np.sin(a)])
    y_t = np.array([np.sin(a), 0.0, np.cos(a)])  # edge normal (-y) points down
    R = np.column_stack([x_t, y_t, np.cross(x_t, y_t)])
    r_c = _lowest(tool, R)
    n_l, n_d, n_b = (max(2, round(x / dt)) for x in (t_low, L / speed, L / v_ret))
    n_r = round(0.2 / dt)
    x0, x1 = L / 2, -L / 2
    xs, zs, press = [np.full(n_r, x0)], [np.full(n_r, lift)], [np.zeros(n_r)]
    for _ in range(strokes):
        s_l, s_d, s_b = _seg(n_l), _seg(n_d), _seg(n_b)
        xs += [np.full(n_l, x0), x0 + (x1 - x0) * s_d, np.full(n_l, x1), x1 + (x0 - x1) * s_b]
        zs += [lift - (lift + sink) * s_l, np.full(n_d, -sink), -sink + (lift + sink) * s_l,
               np.full(n_b, lift)]  # fmt: skip
        press += [s_l, np.ones(n_d), 1 - s_l, np.zeros(n_b)]
    xs.append(np.full(n_r, x0))
    zs.append(np.full(n_r, lift))
    press.append(np.zeros(n_r))
    c = np.column_stack([np.concatenate(xs), np.zeros(sum(map(len, xs))), np.concatenate(zs)])
    f = np.zeros_like(c)
    f[:, 2] = -float(draw["pressure"]) * np.concatenate(press)
    # the index finger presses on the spine above the edge's contact: force at that point
    return _poses(R, c - R @ r_c), np.column_stack([f, np.cross(R @ r_c, f)])


def spreading(tool, params, draw, dt):
    """Butter-spreading strokes: the blade flat on the surface, swept sideways, flipped between
    strokes so that both faces spread (dissertation section 4.3, Fig. 20c-d).

    The blade's long axis (tool +x) points along world +x, pitched tip-down by
    ``params['pitch']`` so the handle clears the surface. Stroke k sweeps the blade edge-first
    across its width (world -y for even k with face tool -z down, +y for odd k with face +z
    down) over ``path`` while pressing; between strokes the demonstrator lifts the knife, turns
    it over about its long axis and lowers it again.

    ``path``: stroke length (m); ``speed``: mean sweep speed (m/s); ``pressure``: downward hand
    force while spreading (N); ``angle``: tilt of the blade about its long axis raising its
    leading side (rad). ``params``: ``strokes``, ``pitch`` (rad), ``lift`` (m), ``lower`` (s),
    ``flip_time`` (s), ``sink`` (m).
    """
    from scipy.spatial.transform import Rotation, Slerp

    L, speed, phi = float(draw["path"]), float(draw["speed"]), float(draw["angle"])
    strokes, beta = int(params.get("strokes", 4)), float(params.get("pitch", 0.15))
    lift, t_low = float(params.get("lift", 0.03)), float(params.get("lower", 0.15))
    t_flip, sink = float(params.get("flip_time", 0.5)), float(params.get("sink", 0.0002))
    x_t = np.array([np.cos(beta), 0.0, -np.sin(beta)])
    up = np.array([np.sin(beta), 0.0, np.cos(beta)])
    Rs, starts, ends = [], [], []
    for k in range(strokes):
        z_t = up if k % 2 == 0 else -up  # face -z down on even strokes, +z on odd
        y_t = np.cross(z_t, x_t)  # the edge (-y) leads: -y_t points along the motion
        R = _axis_rot(x_t, -phi if k % 2 == 0 else phi) @ np.column_stack([x_t, y_t, z_t])
        Rs.append(R)
        sgn = 1.0 if k % 2 == 0 else -1.0  # even strokes run from +L/2 to -L/2 along world y
        starts.append(np.array([0.0, sgn * L / 2, 0.0]))
        ends.append(np.array([0.0, -sgn * L / 2, 0.0]))
    n_l, n_s, n_f = (max(2, round(x / dt)) for x in (t_low, L / speed, t_flip))
    n_r = round(0.2 / dt)
    lz = np.array([0.0, 0.0, lift + sink])
    dz = np.array([0.0, 0.0, -sink])
    rots, pos, press, lever = [], [], [], []

    def add(R, p, pr):
        rots.append(np.broadcast_to(R, (len(p), 3, 3)))
        pos.append(p)
        press.append(pr)
        lever.append(np.broadcast_to(R @ r_c, (len(p), 3)))

    for k, R in enumerate(Rs):
        r_c = _lowest(tool, R)
        top0, top1 = starts[k] + dz + lz - R @ r_c, ends[k] + dz + lz - R @ r_c
        bot0, bot1 = starts[k] + dz - R @ r_c, ends[k] + dz - R @ r_c
        s_l, s_s = _seg(n_l)[:, None], _seg(n_s)[:, None]
        if k == 0:
            add(R, np.repeat(top0[None], n_r, 0), np.zeros(n_r))
        add(R, top0 + (bot0 - top0) * s_l, s_l[:, 0])
        add(R, bot0 + (bot1 - bot0) * s_s, np.ones(n_s))
        add(R, bot1 + (top1 - bot1) * s_l, 1 - s_l[:, 0])
        if k + 1 < len(Rs):  # turn the blade over in the air
            R2 = Rs[k + 1]
            top2 = starts[k + 1] + dz + lz - R2 @ _lowest(tool, R2)
            s_f = _seg(n_f)
            slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([R, R2])))
            rots.append(slerp(s_f).as_matrix())
            pos.append(top1 + (top2 - top1) * s_f[:, None])
            press.append(np.zeros(n_f))
            lever.append(np.zeros((n_f, 3)))
        else:
            add(R, np.repeat(top1[None], n_r, 0), np.zeros(n_r))
    p = np.concatenate(pos)
    T = np.zeros((len(p), 4, 4))
    T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = np.concatenate(rots), p, 1.0
    f = np.zeros((len(p), 3))
    f[:, 2] = -float(draw["pressure"]) * np.concatenate(press)
    # the fingers press on the blade above its contact: force at that point
    return T, np.column_stack([f, np.cross(np.concatenate(lever), f)])


def pick_place(tool, params, draw, dt):
    """Lift an upright tool (design z up, a plate) off the table, carry it over and put it
    down on a shelf whose top is ``params['shelf_height']`` (m) above the table, centred at
    ``params['shelf_x']`` (m) along world x.

    ``path``: clearance of the tool's bottom above the shelf top while carrying (m);
    ``speed``: mean speed of the lift and the carry (m/s); ``angle``: tilt about world x while
    lifted (rad: the demonstrator does not hold it level; levelled again over the shelf);
    ``pressure``: downward hand force while resting on the table or the shelf (N).
    ``params``: ``rest`` (s at each end), ``hold`` (s held still at the top), ``lower`` (s, the
    least time to set down), ``sink`` (m).

    Load transfer: the controller always compensates the tool's weight, so the feed-forward
    force adds ``-m g`` while the tool rests released: the table carries the weight at the
    start and the hand takes it over during the first rest (grasp), and hands it to the shelf
    during the last rest (release), after which the tool rests released for ``rest`` s.
    """
    H, X = float(params["shelf_height"]), float(params["shelf_x"])
    R_up = np.asarray(tool.T_design_object)[:3, :3]
    v = np.asarray(tool.mesh.vertices) @ R_up.T
    z0 = -v[:, 2].min() - float(params.get("sink", 0.0002))
    c, speed, tilt = float(draw["path"]), float(draw["speed"]), float(draw["angle"])
    rest, hold = float(params.get("rest", 0.3)), float(params.get("hold", 0.3))
    n_r, n_h = (max(2, round(x / dt)) for x in (rest, hold))
    n_u, n_c = (max(2, round(x / speed / dt)) for x in (H + c, X))
    n_d = max(round(float(params.get("lower", 0.4)) / dt), round(c / speed / dt))
    up, cr, dn = _seg(n_u), _seg(n_c), _seg(n_d)
    top = z0 + H + c
    x = np.concatenate([np.zeros(n_r + n_u + n_h), X * cr, np.full(n_d + 2 * n_r, X)])
    z = np.concatenate([np.full(n_r, z0), z0 + (top - z0) * up, np.full(n_h + n_c, top),
                        top - c * dn, np.full(2 * n_r, z0 + H)])  # fmt: skip
    a = tilt * np.concatenate([np.zeros(n_r), up, np.ones(n_h), 1 - cr, np.zeros(n_d + 2 * n_r)])
    c_, s_ = np.cos(a), np.sin(a)
    Rx = np.zeros((len(a), 3, 3))
    Rx[:, 0, 0] = 1.0
    Rx[:, 1, 1], Rx[:, 1, 2], Rx[:, 2, 1], Rx[:, 2, 2] = c_, -s_, s_, c_
    p = np.column_stack([x, np.zeros_like(x), z])
    ff = np.zeros((len(z), 3))
    resting = np.concatenate([np.ones(n_r), np.zeros(n_u + n_h + n_c + n_d), np.ones(2 * n_r)])
    g = _seg(n_r)
    released = np.concatenate([1 - g, np.zeros(n_u + n_h + n_c + n_d), g, np.ones(n_r)])
    ff[:, 2] = -float(draw["pressure"]) * resting - float(tool.mass) * 9.81 * released
    return _poses(Rx @ R_up, p), ff


def hold(tool, params, draw, dt):
    """Hold the tool still at ``params['position']`` (m) with rotation vector ``params['rotvec']``
    for ``params['duration']`` s (free-space checks)."""
    from scipy.spatial.transform import Rotation

    n = round(float(params.get("duration", 1.0)) / dt)
    R = Rotation.from_rotvec(params.get("rotvec", [0, 0, 0])).as_matrix()
    p = np.repeat(np.asarray(params.get("position", [0, 0, 0.3]), float)[None], n, 0)
    return _poses(R, p), np.zeros((n, 3))


#: Trajectory generators by name.
TRAJECTORIES: dict[str, Callable] = {
    "square_slide": square_slide,
    "writing": writing,
    "insertion": insertion,
    "screwing": screwing,
    "lift_pour": lift_pour,
    "strike": strike,
    "draw_cut": draw_cut,
    "spreading": spreading,
    "pick_place": pick_place,
    "hold": hold,
}
