"""GraspIt!-style autograsp: place the wrist, reject initial collision, close the fingers.

The closing loop is kinematic (as GraspIt!'s ``autoGrasp``): links are placed with
``resetJointStatesMultiDof`` (a chain's free joints in one call) and the gap to the object is
measured with ``getClosestPoints``; there is no dynamics simulation and the object does not
move (dissertation 6.4.2 notes this static-object assumption of simulators).

Closing ("in the hand's own way", :data:`CLOSERS`)
-------------------------------------------------
Each hand is split into *chains* (fingers), each closed along a path ``q_chain(s)``,
``s`` in ``[s0, 1]``:

- Barrett BH8-280: one chain per finger driven by its flexion motor from the start posture to
  ``3 x 48 deg``; the proximal and distal joints follow
  :func:`~taskgrasp.models.hands.barrett_clutch` (``theta_d = motor / 3``). When the proximal
  link touches, its joint stops and the distal link keeps closing (TorqueSwitch breakaway);
  when the distal link touches the finger stops. The spread stays where the start posture put
  it (the planner searches it, dissertation 6.3).
- parallel jaw: each pad closes from its start opening to 0 and stops at contact (the object
  is static, so each pad stops on its own side).
- Shadow hand: one chain per finger (ff, mf, rf, lf, th) along eigengrasp 1 (flexion)
  restricted to that finger's joints from the start posture, clipped at the joint limits; when
  a link touches, the joints proximal to it stop and the joints distal to it keep closing (per
  joint closing, as GraspIt! does for its human-hand models). The wrist joints do not move.

Each step is *conservative advancement*: every moving point of a link moves at most
``sum_k |dq_k/ds| R_k`` per unit ``s`` (``R_k`` bounds the distance of the link's shapes from
joint ``k``'s axis), so advancing by ``gap / speed`` cannot pass through the object. The same
bound makes most gap queries unnecessary: a link whose last gap, less its motion since, cannot
touch and cannot set the step is not queried (:data:`LAZY_GAPS`; the steps and contacts are
those of querying every link, bit for bit against the frozen reference). A link is
in contact when its gap is below ``contact_tol``. Collisions between the hand's own links are
checked only with ``self_collision=True``.

Failures are labelled, never scored (:data:`FAILURES`): ``initial_collision`` (the hand
overlaps the object at the start pose, e.g. a wrist pose inside the object) and
``no_contact`` (nothing touches after closing).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from taskgrasp.models.hands import HandInputError

from .client import LoadedHand, SimClient, get_client
from .contacts import Contacts, GraspQuality, contacts_from_closest_points, grasp_quality

__all__ = [
    "CLOSERS",
    "FAILURES",
    "Chain",
    "GraspFailure",
    "GraspResult",
    "approach",
    "autograsp",
    "evaluate_candidate",
    "hand_chains",
    "palm_direction",
    "sample_palm_poses",
    "wrist_from_palm",
]

#: Labels of failed grasps.
FAILURES = ("initial_collision", "no_contact")

#: Default contact tolerance: a link closer than this to the object touches it (m).
CONTACT_TOL = 5e-4
#: Largest gap measured (m); farther links advance by this much per step.
QUERY_DIST = 0.05
#: Slack (m) on the gap bounds of :meth:`_Closing.lazy_object_gaps`: a link's gap is
#: re-measured unless its bound clears the decision by this much (far above pybullet's
#: distance error, far below a step).
GAP_MARGIN = 1e-4
#: Leave out the gap queries that cannot change a step (:meth:`_Closing.lazy_object_gaps`;
#: without self-collision checks). False: every moving link queried every step (the path
#: before issue #18; the same results, tested).
LAZY_GAPS = True
#: With self-collision checks, a link may always move this far per step (m; thinner than any
#: link, so it cannot pass through one); an overlap is then undone by bisection.
SELF_STEP = 0.004


class GraspFailure(RuntimeError):
    """A grasp failed (raised by :meth:`GraspResult.raise_for_failure`); ``.label`` in FAILURES."""

    def __init__(self, message: str, label: str):
        super().__init__(message)
        self.label = label


@dataclass(frozen=True, eq=False)
class Chain:
    """A closing chain (finger) of a hand.

    Attributes
    ----------
    name : str
    joints : tuple of int
        Indices into ``q`` of the chain's closing joints, base to tip.
    links : tuple of str
        Links moved by the chain, base to tip.
    link_joint : tuple of int
        For each link, the position in ``joints`` of the last closing joint above it.
    path : callable
        ``path(s, q_start) -> (len(joints),)`` joint values at ``s`` in ``[0, 1]``.
    rates : (len(joints),) list
        Upper bounds of ``|dq/ds|`` (rad or m per unit s).
    s_start : callable
        ``s_start(q_start) -> s0``.
    radius : (len(links), len(joints)) nested list
        Bound of the distance of each link's shapes from each joint's axis (m; 1 for a
        prismatic joint, 0 where the joint does not move the link).
    """

    name: str
    joints: tuple
    links: tuple
    link_joint: tuple
    path: Callable
    rates: np.ndarray
    s_start: Callable
    radius: np.ndarray


# ---------------------------------------------------------------------------- geometry bounds
def shape_bound(shape) -> float:
    """Distance from a collision shape's centre that bounds all of its points (m)."""
    if shape.kind == "capsule":
        return shape.size[0] + shape.size[1] / 2
    if shape.kind == "cylinder":
        return float(np.hypot(shape.size[0], shape.size[1] / 2))
    if shape.kind == "box":
        return float(np.linalg.norm(shape.size)) / 2
    return float(shape.size[0])


def _shape_reach(shape) -> float:
    return float(np.linalg.norm(np.asarray(shape.T_link_shape)[:3, 3])) + shape_bound(shape)


def _chain_geometry(model, joint_names: list, tip_link: str):
    """Links below the first chain joint down to ``tip_link`` and their reach bounds."""
    by_child = {j.child: j for j in model.joints}
    path = [tip_link]  # links from the tip up to the first chain joint's child
    while True:
        j = by_child[path[-1]]
        if j.name == joint_names[0]:
            break
        path.append(j.parent)
    path = path[::-1]  # base -> tip
    reach = {link: 0.0 for link in path}
    for s in model.shapes:
        if s.link in reach:
            reach[s.link] = max(reach[s.link], _shape_reach(s))
    jpos = {n: k for k, n in enumerate(joint_names)}
    links, link_joint, radius = [], [], []
    for i, link in enumerate(path):
        above = [by_child[p].name for p in path[: i + 1] if by_child[p].name in jpos]
        if not above or reach[link] == 0.0:
            continue
        row = np.zeros(len(joint_names))
        for jn in above:
            j = next(jj for jj in model.joints if jj.name == jn)
            if j.kind == "prismatic":
                row[jpos[jn]] = 1.0
                continue
            start = path.index(j.child)
            lever = sum(
                float(np.linalg.norm(np.asarray(by_child[p].origin)[:3, 3]))
                for p in path[start + 1 : i + 1]
            )
            row[jpos[jn]] = lever + reach[link]
        links.append(link)
        link_joint.append(jpos[above[-1]])
        radius.append(row)
    return tuple(links), tuple(link_joint), np.array(radius).tolist()


# ---------------------------------------------------------------------------- hand closers
def _barrett_chains(model) -> list:
    m_max = float(model.extra["flex_motor_max"])
    coupling = float(model.extra["coupling"])
    chains = []
    for k in (1, 2, 3):
        names = [f"f{k}_proximal", f"f{k}_distal"]
        idx = tuple(model.joint_index(n) for n in names)
        pmax, dmax = float(model.upper[idx[0]]), float(model.upper[idx[1]])

        def path(s, q0, _m=m_max, _pmax=pmax, _dmax=dmax, _c=coupling):
            # barrett_clutch(motor) with proximal_stop=inf, inlined for speed (tested equal);
            # the contact stop is applied by the closing loop freezing the proximal joint.
            m = min(max(s, 0.0), 1.0) * _m
            return (min(m, _pmax), min(m * _c, _dmax))

        def s_start(q0, _i=idx[0], _m=m_max):
            return float(np.clip(q0[_i] / _m, 0.0, 1.0))

        links, lj, radius = _chain_geometry(model, names, f"f{k}_distal_link")
        chains.append(
            Chain(
                f"f{k}",
                idx,
                links,
                lj,
                path,
                [m_max, m_max * coupling],
                s_start,
                radius,
            )
        )
    return chains


def _jaw_chains(model) -> list:
    chains = []
    for side in ("left_finger", "right_finger"):
        i = model.joint_index(side)
        upper = float(model.upper[i])

        def path(s, q0, _i=i):
            return (float(q0[_i]) * (1.0 - min(max(s, 0.0), 1.0)),)

        links, lj, radius = _chain_geometry(model, [side], side)
        chains.append(Chain(side, (i,), links, lj, path, [upper], lambda q0: 0.0, radius))
    return chains


def _shadow_chains(model) -> list:
    E1 = np.asarray(model.eigengrasps)[0]
    span = model.upper - model.lower
    nz = np.abs(E1) > 1e-12
    amp = float(np.max(span[nz] / np.abs(E1[nz])))  # amplitude that saturates every joint
    by_child = {j.child: j for j in model.joints}
    chains = []
    for tip in model.fingertip_frames:
        link = model.frame_map[tip].link
        names = []
        cur = link
        while cur != model.base_link:
            j = by_child[cur]
            if j.kind != "fixed" and not j.name.startswith("WR"):
                names.append(j.name)
            cur = j.parent
        names = [n for n in names[::-1] if abs(E1[model.joint_index(n)]) > 1e-12]
        idx = np.array([model.joint_index(n) for n in names])
        lo, hi, e = model.lower[idx], model.upper[idx], E1[idx]
        rows = list(zip(idx.tolist(), e.tolist(), lo.tolist(), hi.tolist(), strict=True))

        def path(s, q0, _rows=rows, _a=amp):
            # np.clip(q0[idx] + s * amp * e, lo, hi) in Python floats (the same IEEE operations
            # in the same order, so the same values; tested): ~5 joints, numpy costs more
            t = min(max(s, 0.0), 1.0) * _a
            return [min(max(float(q0[i]) + t * ei, lo_i), hi_i) for i, ei, lo_i, hi_i in _rows]

        links, lj, radius = _chain_geometry(model, names, link)
        chains.append(
            Chain(
                tip.split("_")[0],
                tuple(int(i) for i in idx),
                links,
                lj,
                path,
                (amp * np.abs(e)).tolist(),
                lambda q0: 0.0,
                radius,
            )
        )
    return chains


#: Closing chains per hand-model name (``model.name``).
CLOSERS = {
    "barrett_bh8_280": _barrett_chains,
    "parallel_jaw": _jaw_chains,
    "shadow_hand": _shadow_chains,
}

_CHAIN_CACHE: dict = {}


def hand_chains(model) -> list:
    """The closing :class:`Chain` list of ``model`` (cached per model object)."""
    key = id(model)
    hit = _CHAIN_CACHE.get(key)
    if hit is not None and hit[0] is model:
        return hit[1]
    try:
        build = CLOSERS[model.name]
    except KeyError:
        raise KeyError(
            f"autograsp: no closing rule for hand {model.name!r}; known: {tuple(CLOSERS)}. "
            "Register one in taskgrasp.sim.autograsp.CLOSERS."
        ) from None
    chains = build(model)
    _CHAIN_CACHE[key] = (model, chains)
    return chains


# ---------------------------------------------------------------------------- result
@dataclass(frozen=True, eq=False)
class GraspResult:
    """The outcome of one autograsp.

    Attributes
    ----------
    hand, object : str
        Model names.
    T_object_wrist : (4, 4) array
        Wrist (hand base) pose in the object frame.
    q_start, q : (n_joints,) arrays
        Joint vector before and after closing.
    contacts : Contacts
        Object-frame contacts after closing (empty for a failure).
    failure : str or None
        ``None`` for a closed grasp with contacts, else a label in :data:`FAILURES`.
    message : str
        Why it failed ('' on success).
    stopped : dict
        Chain name -> ``"contact"`` (stopped by the object), ``"self_collision"`` (by another
        link of the hand), ``"limit"`` or ``"max_steps"``.
    breakaway : dict
        Chain name -> the link whose contact stopped the joints above it while the chain kept
        closing (the Barrett TorqueSwitch; Shadow per-joint closing); chains without one absent.
    steps : int
        Closing iterations in all.
    """

    hand: str
    object: str
    T_object_wrist: np.ndarray
    q_start: np.ndarray
    q: np.ndarray
    contacts: Contacts
    failure: str | None = None
    message: str = ""
    stopped: dict = field(default_factory=dict)
    breakaway: dict = field(default_factory=dict)
    steps: int = 0

    @property
    def success(self) -> bool:
        """Whether the closing ended with contacts (not whether the grasp is force closure)."""
        return self.failure is None

    def raise_for_failure(self) -> GraspResult:
        """Return self, or raise :class:`GraspFailure` for a failed grasp."""
        if self.failure is not None:
            raise GraspFailure(self.message, self.failure)
        return self


# ---------------------------------------------------------------------------- core
@dataclass(eq=False)
class _Closing:
    """One chain while it closes: its joints' place on the path, which links still move, and
    the gap queries to the object and to the rest of the hand.

    ``q`` is the hand's joint vector (rad), updated in place as the chain moves; ``others``
    (with ``self_collision``) holds, per chain link, the pybullet links it may collide with.
    """

    pb: object
    lh: LoadedHand
    ob: int
    ch: Chain
    q0: np.ndarray
    q: np.ndarray
    tol: float
    query: float
    others: list | None = None
    lazy: bool = True

    def __post_init__(self):
        self.joints = list(self.ch.joints)
        self.pb_joints = [int(self.lh._q_index[j]) for j in self.joints]
        self.link_ids = [self.lh.link_index[n] for n in self.ch.links]
        self.free = [True] * len(self.joints)
        self.moving = list(range(len(self.ch.links)))
        self._speeds: dict = {}  # link -> speed bound at the current free joints
        self._free_joints: list | None = None  # place()'s free joints (reset when one stops)

    def speed(self, i: int) -> float:
        """Bound of the speed of chain link ``i``'s points per unit ``s`` (m): the sum of
        ``radius * rate`` over the free joints (cached until a joint stops)."""
        v = self._speeds.get(i)
        if v is None:
            ch = self.ch
            v = sum(ch.radius[i][k] * ch.rates[k] for k in range(len(self.joints)) if self.free[k])
            self._speeds[i] = v
        return v

    def place(self, s: float) -> None:
        """Move the chain's free joints to its path at ``s`` (one pybullet call for all)."""
        target = self.ch.path(s, self.q0)
        free = self._free_joints
        if free is None:  # (chain position, q index, pybullet joint) of the free joints
            free = [(k, j, self.pb_joints[k]) for k, j in enumerate(self.joints) if self.free[k]]
            self._free_joints = free
        if not free:
            return
        q = self.q
        values = []
        for k, j, _ in free:
            q[j] = target[k]
            values.append([float(target[k])])
        self.pb.resetJointStatesMultiDof(
            self.lh.body, [b for _, _, b in free], values, physicsClientId=self.lh.cid
        )

    def object_gaps(self) -> list:
        """Gap (m) of each moving link to the object (``query`` when farther)."""
        gcp, body, cid = self.pb.getClosestPoints, self.lh.body, self.lh.cid
        out = []
        for i in self.moving:
            rows = gcp(body, self.ob, self.query, linkIndexA=self.link_ids[i], physicsClientId=cid)
            out.append(min((r[8] for r in rows), default=self.query))
        return out

    def lazy_object_gaps(self, bound: dict) -> list:
        """:meth:`object_gaps` with the queries that cannot change the step left out.

        ``bound`` maps chain links to a lower bound of the gap :meth:`object_gaps` would
        report now (the last measured gap minus the link's speed bound times the ``s`` moved
        since, kept by :meth:`close`). A link is queried when it has no bound, when its bound
        minus :data:`GAP_MARGIN` is within ``tol`` (it may touch), or when its bound's step
        ``(bound - GAP_MARGIN - tol / 2) / speed`` is below the smallest step of the links
        queried so far (ascending by bound). The others get ``bound - GAP_MARGIN``: they do not
        touch, and their step is no smaller than the queried minimum, so the conservative step
        (their minimum) and the touching links are those of :meth:`object_gaps`, bit for bit.
        Measured gaps are stored in ``bound``.
        """
        gcp, body, ob, cid = self.pb.getClosestPoints, self.lh.body, self.ob, self.lh.cid
        ids, tol, half, query = self.link_ids, self.tol, 0.5 * self.tol, self.query
        out: list = []
        step = np.inf
        pending = []
        for n, i in enumerate(self.moving):
            b = bound.get(i)
            if b is None or b - GAP_MARGIN <= tol:
                rows = gcp(body, ob, query, linkIndexA=ids[i], physicsClientId=cid)
                g = min((r[8] for r in rows), default=query)
                bound[i] = g
                out.append(g)
                step = min(step, (g - half) / max(self.speed(i), 1e-12))
            else:
                out.append(b - GAP_MARGIN)
                pending.append((((b - GAP_MARGIN) - half) / max(self.speed(i), 1e-12), n, i))
        if len(pending) > 1:
            pending.sort()
        for b_step, n, i in pending:
            if b_step >= step:
                break
            rows = gcp(body, ob, query, linkIndexA=ids[i], physicsClientId=cid)
            g = min((r[8] for r in rows), default=query)
            bound[i] = g
            out[n] = g
            step = min(step, (g - half) / max(self.speed(i), 1e-12))
        return out

    def self_gaps(self) -> list:
        """Gap (m) of each moving link to the hand links it may collide with."""
        gcp, body, cid = self.pb.getClosestPoints, self.lh.body, self.lh.cid
        out = []
        for i in self.moving:
            rows = gcp(body, body, self.query, linkIndexA=self.link_ids[i], physicsClientId=cid)
            allowed = self.others[i]
            out.append(min((r[8] for r in rows if r[4] in allowed), default=self.query))
        return out

    def bisect_self(self, lo: float, hi: float) -> tuple[float, list, list]:
        """Largest ``s`` in ``[lo, hi]`` (bisection) where no moving link overlaps the hand;
        returns it with the self gaps and object gaps there."""
        tol = self.tol
        for _ in range(12):
            mid = 0.5 * (lo + hi)
            self.place(mid)
            g = min(self.self_gaps())
            if g < -tol:
                hi = mid
            else:
                lo = mid
                if g <= tol:
                    break
        self.place(lo)
        self_gaps = self.self_gaps()
        gaps = self.object_gaps()
        # the link that was overlapping now counts as touching
        self_gaps = [min(x, tol) if x <= 2 * tol + 1e-3 else x for x in self_gaps]
        return lo, self_gaps, gaps

    def close(self, s: float, max_steps: int) -> tuple[str, int, str | None]:
        """Close the chain from ``s`` by conservative advancement.

        Returns
        -------
        reason : str
            Why it stopped: ``contact``, ``self_collision``, ``limit`` or ``max_steps``.
        steps : int
            Iterations spent (a bisection counts one more).
        breakaway : str or None
            The first link that touched while links distal to it kept closing.
        """
        ch, tol, half_tol = self.ch, self.tol, 0.5 * self.tol
        steps, breakaway, s_prev = 0, None, s
        lazy = self.others is None and self.lazy
        bound: dict = {}  # link -> lower bound of its gap now (lazy queries)
        for _ in range(max_steps):
            steps += 1
            self.place(s)
            lazy = lazy and len(self.moving) > 1  # one link is always queried: no saving
            gaps = self.lazy_object_gaps(bound) if lazy else self.object_gaps()
            self_gaps = []
            if self.others is not None:
                self_gaps = self.self_gaps()
                if min(self_gaps) < -tol:  # went into another link: bisect back
                    s, self_gaps, gaps = self.bisect_self(s_prev, s)
                    steps += 1
            moving = self.moving
            blocked = [g <= tol for g in self_gaps] or [False] * len(moving)
            touching = [i for i, g, b in zip(moving, gaps, blocked, strict=True) if g <= tol or b]
            if touching:
                last = max(touching)  # the most distal touching link
                for k in range(ch.link_joint[last] + 1):
                    self.free[k] = False
                self._speeds.clear()
                self._free_joints = None
                hit_self = blocked[moving.index(last)] and gaps[moving.index(last)] > tol
                self.moving = [i for i in moving if i > last and self.free[ch.link_joint[i]]]
                if not self.moving:
                    return ("self_collision" if hit_self else "contact"), steps, breakaway
                breakaway = breakaway or ch.links[last]
                continue
            if s >= 1.0:
                return "limit", steps, breakaway
            ds = np.inf
            for n, (i, g) in enumerate(zip(moving, gaps, strict=True)):
                room = g - half_tol
                if self_gaps:  # conservative on the hand too, but at least SELF_STEP of motion
                    room = min(room, max(self_gaps[n] - half_tol, SELF_STEP))
                ds = min(ds, room / max(self.speed(i), 1e-12))
            s_prev = s
            s = min(1.0, s + max(ds, 1e-6))
            if lazy:
                for i in moving:
                    bound[i] -= self.speed(i) * (s - s_prev)
        return "max_steps", steps, breakaway


def _self_pairs(pb, lh: LoadedHand, ch: Chain, tol: float, query: float) -> list:
    """Per chain link, the pybullet link indices it may collide with (see ``self_collision``)."""
    by_child = {j.child: j.parent for j in lh.model.joints}
    shaped = {lh.link_index[s.link] for s in lh.model.shapes}
    own = {lh.link_index[n] for n in ch.links} | {
        lh.link_index[by_child[n]] for n in ch.links if n in by_child
    }
    out = []
    for name in ch.links:
        i = lh.link_index[name]
        rows = pb.getClosestPoints(lh.body, lh.body, query, linkIndexA=i, physicsClientId=lh.cid)
        near = {r[4] for r in rows if r[8] <= tol}
        out.append(frozenset(shaped - own - near - {i}))
    return out


def _start_q(model, q_start):
    if q_start is None:
        return model.zero()
    return model.check_q(q_start).copy()


def _check_pose(T) -> np.ndarray:
    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4) or not np.isfinite(T).all():
        raise HandInputError(
            f"autograsp: T_object_wrist must be a finite (4, 4) pose; found shape {T.shape}."
        )
    R = T[:3, :3]
    if not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
        raise HandInputError(
            "autograsp: T_object_wrist rotation is not a proper rotation matrix; "
            "orthonormalise it (e.g. scipy Rotation.from_matrix(R).as_matrix())."
        )
    return T


def autograsp(
    hand,
    obj,
    T_object_wrist,
    q_start=None,
    *,
    contact_tol: float = CONTACT_TOL,
    query_dist: float = QUERY_DIST,
    max_steps: int = 200,
    self_collision: bool = False,
    client: SimClient | None = None,
) -> GraspResult:
    """Close ``hand`` on ``obj`` from wrist pose ``T_object_wrist`` and report the contacts.

    Parameters
    ----------
    hand : HandModel
        A hand with a rule in :data:`CLOSERS` (Barrett, Shadow, parallel jaw).
    obj : ObjectModel
        The object (its convex parts are the collision geometry), static at the origin.
    T_object_wrist : (4, 4) array
        Pose of the hand's base frame in the object frame (m).
    q_start : (n_joints,) array, optional
        Pre-grasp posture (default: the open hand ``hand.zero()``). Sets the Barrett spread,
        the jaw opening, the Shadow abduction (eigengrasp 2) and wrist joints.
    contact_tol : float
        Gap below which a link touches (m).
    query_dist : float
        Largest gap measured per query (m).
    max_steps : int
        Iteration cap per chain.
    self_collision : bool
        Also stop a link that touches another link of the hand (a finger closing onto the
        palm or onto another finger). Pairs already within ``contact_tol`` at the start
        posture, and a link with its own chain and parent, are not checked. Chains close one
        after another, so a chain meets the others where they stopped. Off by default: it
        roughly triples the cost. The Shadow hand needs it (closed far from an object its
        fingers pass through the thumb); the Barrett (spread 0) and jaw models closed fully
        showed no self-overlap in our checks.
    client : SimClient, optional
        Default: the process's client (:func:`get_client`).

    Returns
    -------
    GraspResult
        ``failure`` is ``"initial_collision"`` when any link overlaps the object by more than
        ``contact_tol`` at the start, ``"no_contact"`` when nothing touches after closing.
    """
    import pybullet as pb

    T = _check_pose(T_object_wrist)
    q0 = _start_q(hand, q_start)
    client = client or get_client()
    lh = client.hand(hand)
    ob = client.object(obj)
    chains = hand_chains(hand)
    q = q0.copy()
    for ch in chains:  # the chain's own path fixes coupled joints at the start
        q[list(ch.joints)] = ch.path(ch.s_start(q0), q0)
    lh.set_wrist(T)
    lh.set_q(q)
    start_rows = pb.getClosestPoints(lh.body, ob, contact_tol, physicsClientId=lh.cid)
    worst = min(start_rows, key=lambda r: r[8], default=None)
    if worst is not None and worst[8] < -contact_tol:
        link = lh.link_names[int(worst[3])]
        return GraspResult(
            hand.name,
            obj.name,
            T,
            q0,
            q,
            Contacts.empty(),
            failure="initial_collision",
            message=(
                f"autograsp {hand.name} on {obj.name}: link {link!r} overlaps the object by "
                f"{-worst[8] * 1e3:.1f} mm at the start pose; expected a collision-free "
                "pre-grasp. Move the wrist out of the object (e.g. back along its approach "
                "axis) or open the hand."
            ),
        )
    stopped, breakaway, steps = {}, {}, 0
    for ch in chains:
        others = _self_pairs(pb, lh, ch, contact_tol, query_dist) if self_collision else None
        closing = _Closing(pb, lh, ob, ch, q0, q, contact_tol, query_dist, others, LAZY_GAPS)
        stopped[ch.name], n, broke = closing.close(ch.s_start(q0), max_steps)
        steps += n
        if broke is not None:
            breakaway[ch.name] = broke
    rows = pb.getClosestPoints(lh.body, ob, contact_tol, physicsClientId=lh.cid)
    tips = {hand.frame_map[f].link for f in hand.fingertip_frames}
    contacts = contacts_from_closest_points(rows, lh.link_names, hand.palm_links, tips)
    if len(contacts) == 0:
        return GraspResult(
            hand.name,
            obj.name,
            T,
            q0,
            q,
            contacts,
            failure="no_contact",
            message=(
                f"autograsp {hand.name} on {obj.name}: no link touches the object after "
                "closing every finger to its limit; the wrist is too far from the object. "
                "Move it closer (e.g. taskgrasp.sim.approach) or change the pre-grasp."
            ),
            stopped=stopped,
            breakaway=breakaway,
            steps=steps,
        )
    return GraspResult(hand.name, obj.name, T, q0, q, contacts, None, "", stopped, breakaway, steps)


def palm_direction(hand, q=None) -> np.ndarray:
    """(3,) unit approach direction in the wrist frame: the ``palm_center`` frame's z axis."""
    q = hand.zero() if q is None else q
    return hand.frame_pose(q, "palm_center")[:3, 2].copy()


def wrist_from_palm(hand, T_object_palm, q=None) -> np.ndarray:
    """The wrist pose ``T_object_wrist`` (4, 4) that puts the ``palm_center`` frame at
    ``T_object_palm`` (palm z = out of the palm, toward the object) at posture ``q``."""
    q = hand.zero() if q is None else q
    return np.asarray(T_object_palm, float) @ np.linalg.inv(hand.frame_pose(q, "palm_center"))


def sample_palm_poses(obj, rng: np.random.Generator, n: int, *, standoff: float = 0.05):
    """``n`` palm poses ``T_object_palm`` (n, 4, 4) facing the object's COM from random
    directions (uniform on the sphere) with random roll, the palm ``standoff`` (m) outside the
    object's bounding sphere (radius = characteristic length). Draws from ``rng`` only."""
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    roll = rng.uniform(0.0, 2 * np.pi, size=n)
    out = np.tile(np.eye(4), (n, 1, 1))
    for k in range(n):
        z = -d[k]
        a = np.array([1.0, 0, 0]) if abs(z[0]) < 0.9 else np.array([0, 1.0, 0])
        x = np.cross(a, z)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        c, s_ = np.cos(roll[k]), np.sin(roll[k])
        x, y = c * x + s_ * y, -s_ * x + c * y
        out[k, :3, :3] = np.column_stack([x, y, z])
        out[k, :3, 3] = d[k] * (obj.characteristic_length + standoff)
    return out


def approach(
    hand,
    obj,
    T_object_wrist,
    q_start=None,
    *,
    direction=None,
    max_distance: float = 0.5,
    contact_tol: float = CONTACT_TOL,
    client: SimClient | None = None,
) -> np.ndarray | None:
    """Move the open hand along ``direction`` (wrist frame) until a link touches the object.

    GraspIt!'s "approach to contact". ``direction`` defaults to :func:`palm_direction`.
    Returns the new ``T_object_wrist`` (4, 4), or ``None`` when nothing is touched within
    ``max_distance`` (m) or the start pose already overlaps.
    """
    import pybullet as pb

    T = _check_pose(T_object_wrist).copy()
    if direction is None:
        direction = palm_direction(hand)
    d = np.asarray(direction, dtype=float)
    d = T[:3, :3] @ (d / np.linalg.norm(d))
    client = client or get_client()
    lh = client.hand(hand)
    ob = client.object(obj)
    q = _start_q(hand, q_start)
    for ch in hand_chains(hand):
        q[list(ch.joints)] = ch.path(ch.s_start(q), q)
    lh.set_q(q)
    travelled = 0.0
    for _ in range(200):
        lh.set_wrist(T)
        rows = pb.getClosestPoints(lh.body, ob, QUERY_DIST, physicsClientId=lh.cid)
        gap = min((r[8] for r in rows), default=QUERY_DIST)
        if gap < -contact_tol:
            return None
        if gap <= contact_tol:
            return T
        step = gap - 0.5 * contact_tol
        if travelled + step > max_distance:
            return None
        T[:3, 3] += step * d
        travelled += step
    return None


def evaluate_candidate(
    hand,
    obj,
    T_object_wrist,
    q_start=None,
    *,
    mu: float = 0.9,
    m: int = 8,
    torsional_friction: float | None = None,
    closure_pretest: bool = True,
    **kwargs,
) -> tuple[GraspResult, GraspQuality]:
    """wrist pose -> autograsp -> contacts -> epsilon (one planner candidate).

    ``mu`` and ``m`` (friction, pyramid edges; dissertation 6.4.2: 0.9 and 8) and
    ``torsional_friction`` (m; soft-finger contacts, e.g. rubber jaw pads, whose two point
    contacts cannot be force closure as hard fingers) go to :func:`grasp_quality`; ``kwargs``
    go to :func:`autograsp`. A failed grasp gets ``GraspQuality(nan, reason=label)``.
    ``closure_pretest`` is :func:`grasp_quality`'s ``pretest`` (False: the hull for every
    grasp, the reference path).
    """
    result = autograsp(hand, obj, T_object_wrist, q_start, **kwargs)
    if result.failure is not None:
        return result, GraspQuality(float("nan"), False, 0, result.failure)
    quality = grasp_quality(
        result.contacts,
        obj.characteristic_length,
        mu=mu,
        m=m,
        torsional_friction=torsional_friction,
        pretest=closure_pretest,
    )
    return result, quality
