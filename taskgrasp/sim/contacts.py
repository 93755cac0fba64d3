"""Contact sets reported by the simulator, in the object frame, ready for :mod:`taskgrasp.wrench`.

A :class:`Contacts` holds point contacts between hand links and the object: points on the
object's surface, **inward** unit normals (pointing from the contact into the object, the
convention of :func:`taskgrasp.wrench.primitive_wrenches`), the gap, the link's name and whether
the link counts as palm or fingertip. :func:`grasp_quality` turns them into the epsilon quality
of the L1 grasp wrench space, or NaN with a reason (failure is never a score).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from taskgrasp.wrench import DegenerateGraspError, GraspWrenchSpace, primitive_wrenches
from taskgrasp.wrench.gws import l1_epsilon

__all__ = ["Contacts", "GraspQuality", "contacts_from_closest_points", "grasp_quality"]


@dataclass(frozen=True, eq=False)
class Contacts:
    """Point contacts between a hand and an object, object frame.

    Attributes
    ----------
    points : (n, 3) float array
        Contact points on the object surface, m, object frame.
    normals : (n, 3) float array
        Inward unit normals (into the object), object frame.
    distances : (n,) float array
        Signed link-object gap at each contact, m (negative = slight overlap).
    links : tuple of str
        Hand link of each contact.
    palm : (n,) bool array
        The link is one of the hand's ``palm_links``.
    fingertip : (n,) bool array
        The link carries one of the hand's fingertip frames (a distal link).
    """

    points: np.ndarray
    normals: np.ndarray
    distances: np.ndarray
    links: tuple
    palm: np.ndarray
    fingertip: np.ndarray

    @classmethod
    def empty(cls) -> Contacts:
        """No contacts."""
        z = np.zeros((0, 3))
        return cls(z, z.copy(), np.zeros(0), (), np.zeros(0, bool), np.zeros(0, bool))

    def __len__(self) -> int:
        return len(self.points)

    @property
    def n_links(self) -> int:
        """Number of distinct links in contact."""
        return len(set(self.links))

    @property
    def has_palm(self) -> bool:
        """Whether a palm link touches (power grasps need one, dissertation Table 3)."""
        return bool(self.palm.any())

    def wrench_space(self, char_length: float, *, mu: float = 0.9, m: int = 8, **kwargs):
        """The :class:`~taskgrasp.wrench.GraspWrenchSpace` of these contacts (L1 by default).

        ``char_length`` (m) is the torque scale (usually the object's
        ``characteristic_length``); ``kwargs`` go to ``GraspWrenchSpace.from_contacts``
        (e.g. ``torsional_friction`` for soft-finger pads, ``phase`` (rad) to turn every
        friction pyramid about its normal, ``tangents`` to fix each pyramid's first tangent
        direction; :mod:`taskgrasp.wrench.cones`). Raises
        :class:`~taskgrasp.wrench.DegenerateGraspError` for too few / degenerate contacts.
        """
        return GraspWrenchSpace.from_contacts(
            self.points, self.normals, char_length=char_length, mu=mu, m=m, **kwargs
        )

    def as_dict(self) -> dict:
        """Plain columns (for a DataFrame / table)."""
        return {
            "link": list(self.links),
            "x": self.points[:, 0],
            "y": self.points[:, 1],
            "z": self.points[:, 2],
            "nx": self.normals[:, 0],
            "ny": self.normals[:, 1],
            "nz": self.normals[:, 2],
            "distance": self.distances,
            "palm": self.palm,
            "fingertip": self.fingertip,
        }


def contacts_from_closest_points(
    rows, link_names: dict, palm_links, fingertip_links, *, merge_tol: float = 1e-3
) -> Contacts:
    """Build :class:`Contacts` from pybullet ``getClosestPoints(hand, object)`` rows.

    pybullet's ``positionOnB`` lies on the object (body B) and ``contactNormalOnB`` points from
    B toward A (out of the object), so the inward normal is its negative. The object sits at the
    world origin with identity orientation, so world = object frame.

    Parameters
    ----------
    rows : list of tuples
        pybullet closest-point records (bodyA = hand, bodyB = object).
    link_names : dict
        pybullet link index -> link name.
    palm_links, fingertip_links : collections of str
    merge_tol : float
        Contacts of the same link closer than this (m) with normals within ~8 deg are one
        contact (a link touching two adjoining convex parts of an object at one spot).
    """
    if not rows:
        return Contacts.empty()
    pts = np.array([r[6] for r in rows], dtype=float)
    nrm = -np.array([r[7] for r in rows], dtype=float)
    norms = np.linalg.norm(nrm, axis=1)
    ok = norms > 0.5  # pybullet gives a zero normal for exactly coincident features
    pts, nrm, rows = (
        pts[ok],
        nrm[ok] / norms[ok, None],
        [r for r, k in zip(rows, ok, strict=True) if k],
    )
    if not rows:
        return Contacts.empty()
    keep: list[int] = []
    for i, r in enumerate(rows):
        if not any(
            rows[k][3] == r[3]
            and np.linalg.norm(pts[k] - pts[i]) < merge_tol
            and nrm[k] @ nrm[i] > 0.99
            for k in keep
        ):
            keep.append(i)
    pts, nrm, rows = pts[keep], nrm[keep], [rows[k] for k in keep]
    links = tuple(link_names[int(r[3])] for r in rows)
    palm = set(palm_links)
    tips = set(fingertip_links)
    return Contacts(
        points=pts,
        normals=nrm,
        distances=np.array([r[8] for r in rows], dtype=float),
        links=links,
        palm=np.array([n in palm for n in links], dtype=bool),
        fingertip=np.array([n in tips for n in links], dtype=bool),
    )


@dataclass(frozen=True)
class GraspQuality:
    """Epsilon quality of a simulated grasp, or NaN with the reason it has none.

    ``epsilon`` is the signed L1 epsilon (negative = not force closure, see
    :attr:`GraspWrenchSpace.epsilon`); NaN with ``reason`` set when there is no wrench space
    (a failed grasp, too few or degenerate contacts).
    """

    epsilon: float
    force_closure: bool
    n_contacts: int
    reason: str | None = None


def grasp_quality(contacts: Contacts, char_length: float, *, mu=0.9, m=8, pretest=True, **kwargs):
    """:class:`GraspQuality` of ``contacts`` (L1 epsilon; dissertation 6.4.2: mu 0.9, 8 edges).

    Never raises for a degenerate grasp: returns NaN with ``reason`` instead. The wrench
    module's outward-normal heuristic (``check_inward``) is off by default here: simulated
    normals are inward by construction (tested), and on a non-convex object (the far side of a
    hammer head) every inward normal may point away from the COM.

    ``pretest`` (default on, L1 only) decides non-closure grasps without the 6-D hull
    (:func:`~taskgrasp.wrench.gws.l1_epsilon`: their negative epsilon agrees with the hull's to
    rounding, 1e-12; force-closure epsilons are the hull's bit for bit); ``pretest=False`` is
    the hull for every grasp (the reference). ``kwargs`` go to
    :meth:`Contacts.wrench_space`.
    """
    kwargs.setdefault("check_inward", False)
    if len(contacts) == 0:
        return GraspQuality(float("nan"), False, 0, "no_contact")
    try:
        if pretest and kwargs.get("norm", "l1") == "l1":
            kw = {k: v for k, v in kwargs.items() if k != "norm"}
            w = primitive_wrenches(
                contacts.points, contacts.normals, char_length=char_length, mu=mu, m=m, **kw
            )
            epsilon, closure = l1_epsilon(w, char_length=char_length)
        else:
            gws = contacts.wrench_space(char_length, mu=mu, m=m, **kwargs)
            epsilon, closure = float(gws.epsilon), bool(gws.force_closure)
    except DegenerateGraspError as err:
        return GraspQuality(
            float("nan"), False, len(contacts), getattr(err, "reason", None) or "degenerate"
        )
    return GraspQuality(epsilon, closure, len(contacts))
