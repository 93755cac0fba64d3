"""Robustness of a planned grasp to perception errors (dissertation 6.4.4, Figs. 49, 51).

A planned grasp is a wrist pose and a pre-grasp posture in the *perceived* (nominal) object's
frame. Execution on a slightly different real object is simulated by re-closing the same
pre-grasp with autograsp on a perturbed object or from a perturbed wrist pose and scoring the
new contacts:

- **size error**: the real object is the nominal one scaled by ``s = 1 + e`` about its centre
  of mass (:func:`scaled_object`; same density, so the mass scales by ``s^3``);
- **thumb position error**: the wrist is translated by ``e`` along a direction of the tangent
  plane at the thumb's label point (:func:`thumb_shift`), so the thumb lands ``e`` away from
  where it was planned.

A perturbed pre-grasp may overlap the object (a larger object, a thumb shifted onto a bulge).
The robot would then stop short: :func:`reclose` backs the wrist off (along the thumb's
surface normal in the experiments: the thumb touches first) until the open hand is free, and
closes from there.
A perturbation of 0 re-closes the planned grasp exactly (same pose, same posture).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from taskgrasp.models.objects.model import make_object_model
from taskgrasp.sim.autograsp import CONTACT_TOL, QUERY_DIST, hand_chains, palm_direction
from taskgrasp.sim.client import get_client

from .evaluate import Evaluation, Evaluator
from .thumb import PlanningInputError

__all__ = ["Reclosed", "reclose", "scaled_object", "start_gap", "tangent_basis", "thumb_shift"]


def scaled_object(obj, scale: float, *, name: str | None = None):
    """``obj`` scaled by ``scale`` about its centre of mass, in the same object frame.

    Parameters
    ----------
    obj : ObjectModel
    scale : float
        Size factor (> 0): 1.05 is a 5% larger object.
    name : str, optional
        Default ``<name>_x<scale>``.

    Returns
    -------
    ObjectModel
        Mesh and convex parts scaled by ``scale`` (object frame: same COM, same axes),
        same density (mass x ``scale^3``, inertia x ``scale^5``), characteristic length x
        ``scale``. Regions are dropped (they serve labelling, not grasping).
    """
    scale = float(scale)
    if not (np.isfinite(scale) and scale > 0):
        raise PlanningInputError(f"scaled_object: expected a scale > 0; found {scale}")
    S = np.diag([scale, scale, scale, 1.0])
    mesh = obj.mesh.copy()
    mesh.apply_transform(S)
    parts = []
    for p in obj.parts:
        p = p.copy()
        p.apply_transform(S)
        parts.append(p)
    model = make_object_model(
        name or f"{obj.name}_x{scale:.4g}",
        mesh,
        density=obj.density,
        mass_source=f"{obj.mass_source}; scaled x{scale:.4g} at the same density",
        source=obj.source,
        parts=parts,
        description=f"{obj.description} scaled x{scale:.4g}",
    )
    # the object-frame mesh is already principal, so the frame must come back unchanged
    T = model.T_design_object
    size = float(np.abs(mesh.vertices).max())
    if not (np.allclose(T[:3, :3], np.eye(3), atol=1e-6) and np.abs(T[:3, 3]).max() < 1e-6 * size):
        raise PlanningInputError(
            f"scaled_object: {obj.name} x{scale:g} changed its principal frame (near-equal "
            "moments?); expected the same axes. Scale a model whose moments are distinct or equal."
        )
    return model


def tangent_basis(normal, direction) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal tangent vectors ``(t1, t2)`` at a surface point: ``t1`` along the thumb
    direction projected onto the tangent plane, ``t2 = n x t1``."""
    n = np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    d = np.asarray(direction, float)
    t1 = d - (d @ n) * n
    if np.linalg.norm(t1) < 1e-9:
        raise PlanningInputError("tangent_basis: the thumb direction is along the normal")
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def thumb_shift(T_object_wrist, normal, direction, error: float, angle: float) -> np.ndarray:
    """The wrist pose (4, 4) with the hand translated by ``error`` (m) along the tangent
    direction ``cos(angle) t1 + sin(angle) t2`` (:func:`tangent_basis`); orientation kept."""
    t1, t2 = tangent_basis(normal, direction)
    T = np.array(T_object_wrist, dtype=float, copy=True)
    T[:3, 3] += float(error) * (np.cos(angle) * t1 + np.sin(angle) * t2)
    return T


def start_gap(hand, obj, T_object_wrist, q_start, *, client=None) -> float:
    """Smallest gap (m, negative = overlap) between the hand at its pre-grasp and the object,
    measured as autograsp's start check does (chains at their start of closing)."""
    client = client or get_client()
    lh, ob = client.hand(hand), client.object(obj)
    q0 = hand.check_q(q_start).copy()
    q = q0.copy()
    for ch in hand_chains(hand):
        q[list(ch.joints)] = ch.path(ch.s_start(q0), q0)
    lh.set_wrist(np.asarray(T_object_wrist, float))
    lh.set_q(q)
    return float(lh.gap(ob, QUERY_DIST))


@dataclass(frozen=True, eq=False)
class Reclosed:
    """A re-closed grasp: its :class:`Evaluation` and how far the wrist was backed off (m)."""

    evaluation: Evaluation
    backoff: float

    @property
    def epsilon(self) -> float:
        return self.evaluation.epsilon

    @property
    def force_closure(self) -> bool:
        return bool(self.evaluation.force_closure)


def reclose(
    hand,
    obj,
    T_object_wrist,
    q_start,
    *,
    retreat=None,
    max_backoff: float = 0.03,
    mu: float = 0.9,
    m: int = 8,
) -> Reclosed:
    """Close ``q_start`` from ``T_object_wrist`` on ``obj`` and score it (no grasp-type rule).

    When the open hand overlaps the object, the wrist is first translated along ``retreat``
    (object frame; default: back along the hand's approach axis,
    :func:`taskgrasp.sim.autograsp.palm_direction`) until the overlap is within autograsp's
    contact tolerance, at most ``max_backoff`` (m; farther, autograsp reports
    ``initial_collision``). For thumb-constrained grasps the retreat that frees the hand is
    the outward normal at the thumb's label point: the thumb is what touches at the pre-grasp,
    and a flexed thumb can hook behind the object, so backing off along the approach axis can
    push it deeper. Scores as the planner's :class:`Evaluator` (L1 epsilon and volume,
    ``mu``, ``m`` pyramid edges, torque / the object's characteristic length).
    """
    T = np.array(T_object_wrist, dtype=float, copy=True)
    if retreat is None:
        retreat = -(T[:3, :3] @ palm_direction(hand))
    retreat = np.asarray(retreat, float)
    retreat = retreat / np.linalg.norm(retreat)
    backoff = 0.0
    gap = start_gap(hand, obj, T, q_start)
    # march out: each step the current penetration depth (a lower bound of the distance still
    # needed when moving straight out), at least 0.2 mm, never past max_backoff
    while gap < -CONTACT_TOL and backoff < max_backoff:  # autograsp's own start rule
        step = min(max(-gap, 2e-4), max_backoff - backoff)
        backoff += step
        T[:3, 3] += step * retreat
        gap = start_gap(hand, obj, T, q_start)
    ev = Evaluator(hand, obj, None, mu=mu, m=m)
    return Reclosed(ev(T, q_start), backoff)
