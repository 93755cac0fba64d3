"""The thumb-constrained search space (dissertation 6.3, eqs. 6.7-6.16).

A thumb placement (a labelled surface point ``p``, its outward normal ``n`` and an allowed
thumb direction ``d`` along an object axis) fixes where the thumb tip touches the object. What
it does not fix is the thumb tip's **pitch** (theta_33 for the Barrett hand, gamma for the
Shadow hand): the angle of the thumb's distal link below the tangent plane at ``p``. With the
pitch and the thumb's own joint values chosen, the wrist pose follows from forward kinematics
(eq. 6.9):

    T_object_wrist = T_object_pad(p, n, d, pitch) @ inv(T_wrist_pad(q_thumb))

so the search space is (pitch, thumb flexion, spread): 3-D (eq. 6.12), the other fingers close
by autograsp. Both hands use the same three variables here: the Barrett hand's thumb flexion
is its F3 motor (proximal = motor, distal = motor / 3, eq. 6.10) and its spread theta_4; the
Shadow hand's are the thumb joints of eigengrasp 1 (flexion) and eigengrasp 2 (abduction),
eqs. 6.14-6.16 with d = 2 reduced DOFs. Non-sphere types keep the spread at 0 (adducted).

Geometry of the thumb tip
-------------------------
The thumb's distal collision capsule ends in a half-sphere (radius ``r``) whose centre ``C``
is placed at ``p + r n``: the cap touches the surface at ``p`` for every pitch, which is the
dissertation's "centre of the thumb fingertip" mapping (``u_h -> u_r`` by a translation). The
**pad frame** on the distal link has ``x`` along the capsule toward the tip, ``z`` the pad
normal (out of the finger's inner side, perpendicular to the flexion axis, toward the other
fingertips) and its origin on the pad surface at the end of the capsule's cylinder. At
pitch 0 the thumb lies along ``d`` in the tangent plane with its pad on the surface; at
pitch -90 degrees it points straight into the surface (tip-on); positive pitches lift the
thumb's tip off the tangent plane and are possible on convex surfaces (a flat one rejects them
as an initial collision).

Grid: the default window is pitch -90..30 and flexion 0..140 degrees (the Barrett's proximal
range) at 5 degrees, 25 x 29 = 725 candidates per label and thumb direction. Power grasps of
thin handles need it: on the hammer (30 mm handle) the palm reaches the handle only at about
120 degrees of thumb flexion with pitch -80..-70 or +20..+30. The dissertation's "around 250
candidates per label at 5 degrees" (6.3.2) fits a narrower window, pitch -60..0 x flexion
0..90 = 13 x 19 = 247 (:meth:`SearchGrid.dissertation`, used by ``benchmark_planner`` for its
scale example).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "PlanningInputError",
    "SearchGrid",
    "ThumbPad",
    "pad_target",
    "thumb_pad",
    "thumb_posture",
    "wrist_from_thumb",
]


class PlanningInputError(ValueError):
    """A planner input (label, grid, hand) that cannot be used as given."""


@dataclass(frozen=True)
class ThumbPad:
    """The thumb tip's pad frame on its distal link (see the module docstring).

    Attributes
    ----------
    link : str
        The thumb's distal link.
    T_link_pad : (4, 4) array
        Pad frame in that link's frame (m).
    radius : float
        Radius of the distal capsule (m): the cap centre is ``radius`` behind the pad along
        ``-z`` and the tip cap's centre is the pad origin ``- radius z``.
    """

    link: str
    T_link_pad: np.ndarray
    radius: float


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def thumb_pad(hand) -> ThumbPad:
    """The :class:`ThumbPad` of ``hand`` (its ``thumb_tip_frame`` link's capsule).

    For the Barrett hand this is exactly the ``f3_tip`` frame of the model (tested).
    """
    link = hand.frame_map[hand.thumb_tip_frame].link
    capsules = [s for s in hand.shapes if s.link == link and s.kind == "capsule"]
    if not capsules:
        raise PlanningInputError(
            f"hand {hand.name!r}: the thumb tip link {link!r} has no capsule shape; the thumb "
            "constraint needs a capsule fingertip."
        )
    shape = max(capsules, key=lambda s: s.size[1])
    r, length = float(shape.size[0]), float(shape.size[1])
    T_shape = np.asarray(shape.T_link_shape, dtype=float)
    centre, axis = T_shape[:3, 3], T_shape[:3, 2]
    tip_point = np.asarray(hand.frame_map[hand.thumb_tip_frame].T_link_frame)[:3, 3]
    if (tip_point - centre) @ axis < 0:
        axis = -axis
    joint = next(j for j in hand.joints if j.child == link)
    z = _unit(np.cross(np.asarray(joint.axis, dtype=float), axis))
    # the pad faces the other fingertips (the inside of the grasp) at the open posture
    q0 = hand.zero()
    poses = hand.fk(q0)
    T_world_link = poses[link]
    others = [
        hand.frame_pose(q0, f)[:3, 3] for f in hand.fingertip_frames if f != hand.thumb_tip_frame
    ]
    target = np.linalg.inv(T_world_link) @ np.append(np.mean(others, axis=0), 1.0)
    if (target[:3] - centre) @ z < 0:
        z = -z
    T = np.eye(4)
    T[:3, :3] = np.column_stack([axis, np.cross(z, axis), z])
    T[:3, 3] = centre + (length / 2) * axis + r * z
    return ThumbPad(link, T, r)


def pad_target(position, normal, direction, pitch: float, *, radius: float) -> np.ndarray:
    """The pad frame ``T_object_pad`` (4, 4) for a thumb placement and a pitch.

    Parameters
    ----------
    position : (3,) array
        Label point on the surface, object frame (m).
    normal : (3,) array
        Outward unit surface normal there.
    direction : (3,) array
        Allowed thumb direction (projected onto the tangent plane; must not be along
        ``normal``).
    pitch : float
        Angle of the thumb's distal link below the tangent plane (rad, <= 0 points the tip
        into the surface).
    radius : float
        The fingertip capsule radius (m), :attr:`ThumbPad.radius`.
    """
    n = _unit(normal)
    d = np.asarray(direction, dtype=float)
    d = d - (d @ n) * n
    if np.linalg.norm(d) < 1e-6:
        raise PlanningInputError(
            "thumb direction is along the surface normal; expected a direction with a "
            "tangential part (labels keep |d . n| <= 0.5)."
        )
    d = _unit(d)
    c, s = np.cos(pitch), np.sin(pitch)
    x = c * d + s * n
    z = s * d - c * n
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = np.asarray(position, dtype=float) + radius * n + radius * z
    return T


def thumb_posture(hand, flexion: float, spread: float) -> np.ndarray:
    """Pre-grasp joint vector with the thumb at ``flexion`` and the fingers spread by ``spread``.

    Barrett: F3 motor = ``flexion`` (rad; proximal = motor, distal = motor x 1/3), both spread
    joints = ``spread`` (rad), F1/F2 open. Shadow: the thumb joints of ``origin + flexion E1``
    and the abduction joints of ``spread E2`` (amplitudes, rad of joint-space length), every
    other finger joint open. Returns (n_joints,) clipped to the limits.
    """
    q = hand.zero()
    if hand.name == "barrett_bh8_280":
        c = float(hand.extra["coupling"])
        q[hand.joint_index("f3_proximal")] = flexion
        q[hand.joint_index("f3_distal")] = flexion * c
        q[hand.joint_index("f1_spread")] = spread
        q[hand.joint_index("f2_spread")] = spread
        return hand.clip(q)
    if hand.eigengrasps is None:
        raise PlanningInputError(
            f"hand {hand.name!r}: the thumb-constrained planner knows the Barrett hand and "
            "hands with eigengrasps (Shadow); this one has neither."
        )
    E = np.asarray(hand.eigengrasps)
    thumb = np.array([n.startswith("TH") for n in hand.joint_names])
    flexed = hand.eigengrasp_posture([flexion, 0.0])
    spread_q = hand.eigengrasp_posture([0.0, spread])
    q = np.asarray(hand.eigengrasp_origin, dtype=float).copy()
    q[thumb] = flexed[thumb]
    moved = np.abs(E[1]) > 1e-12
    q[moved] = spread_q[moved]
    return hand.clip(q)


def wrist_from_thumb(hand, pad: ThumbPad, q, T_object_pad) -> np.ndarray:
    """``T_object_wrist`` (4, 4) that puts the pad frame at ``T_object_pad`` at posture ``q``."""
    T_wrist_pad = hand.fk(q)[pad.link] @ pad.T_link_pad
    return np.asarray(T_object_pad) @ np.linalg.inv(T_wrist_pad)


@dataclass(frozen=True)
class SearchGrid:
    """The (pitch, flexion, spread) grid of the thumb-constrained search (radians).

    Defaults: pitch -90..30 and flexion 0..140 degrees at 5 degrees (725 per label), spread
    0..90 degrees at 5 degrees for sphere types (second stage), fixed at 0 otherwise. For the
    Shadow hand flexion and spread are eigengrasp amplitudes (see :func:`thumb_posture`); its
    config gives their ranges.
    """

    pitch: tuple[float, float] = (np.deg2rad(-90.0), np.deg2rad(30.0))
    flexion: tuple[float, float] = (0.0, np.deg2rad(140.0))
    spread: tuple[float, float] = (0.0, np.deg2rad(90.0))
    step: float = np.deg2rad(5.0)
    flexion_step: float | None = None
    spread_step: float | None = None
    stage1_spread: float = np.deg2rad(60.0)

    def __post_init__(self):
        for name in ("pitch", "flexion", "spread"):
            lo, hi = getattr(self, name)
            if not (np.isfinite(lo) and np.isfinite(hi) and lo <= hi):
                raise PlanningInputError(
                    f"search grid {name}: expected [low, high] with low <= high; found [{lo}, {hi}]"
                )
        for name in ("step", "flexion_step", "spread_step"):
            v = getattr(self, name)
            if v is not None and not v > 0:
                raise PlanningInputError(f"search grid {name}: expected > 0; found {v}")

    @staticmethod
    def _axis(lo: float, hi: float, step: float) -> np.ndarray:
        n = int(np.floor((hi - lo) / step + 1e-9)) + 1
        return lo + step * np.arange(n)

    def pitches(self) -> np.ndarray:
        return self._axis(*self.pitch, self.step)

    def flexions(self) -> np.ndarray:
        return self._axis(*self.flexion, self.flexion_step or self.step)

    def spreads(self) -> np.ndarray:
        return self._axis(*self.spread, self.spread_step or self.step)

    @classmethod
    def dissertation(cls, **kwargs) -> SearchGrid:
        """The window of the dissertation's ~250 candidates per label (see the module doc)."""
        return cls(pitch=(np.deg2rad(-60.0), 0.0), flexion=(0.0, np.deg2rad(90.0)), **kwargs)

    @property
    def per_label(self) -> int:
        """Candidates of the first stage per label and thumb direction."""
        return len(self.pitches()) * len(self.flexions())
