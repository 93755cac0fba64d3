"""Linearised friction cones of point contacts.

A hard-finger (point contact with friction) contact with inward unit normal ``n`` and Coulomb
coefficient ``mu`` admits the forces ``{f : |f_t| <= mu f_n}`` (dissertation eq. 4.2). The cone
is linearised as an m-sided pyramid (eq. 4.3) whose edges are inscribed in the circular cone
and have a **unit normal component**::

    f_j = n + mu (cos(theta_j) t1 + sin(theta_j) t2),   theta_j = phase + 2 pi j / m,  j = 0..m-1

so ``f = sum_j alpha_j f_j`` with ``sum_j alpha_j = f_n``. The tangent basis ``(t1, t2, n)`` is
right-handed; ``t1`` is either given or chosen by :func:`tangent_basis`'s deterministic rule.

Orientation. Every edge lies on the cone's surface, so the pyramid is **inscribed**: it is a
subset of the circular cone and contains the cone of coefficient ``mu cos(pi / m)``. Where its
first edge points in the tangent plane is arbitrary; ``phase`` (radians, about the normal,
from ``t1`` toward ``t2``; a scalar or one per contact) turns it. ``phase = 0`` (the default)
gives exactly the edges of the unrotated pyramid (``theta + 0.0`` is ``theta`` bit for bit), and
a phase of ``2 pi / m`` only permutes the edges. Pyramids of ``m`` and ``k m`` edges at the same
phase are nested (the finer one contains every edge of the coarser one).

The optional soft-finger extension adds torsional friction about the normal,
``|tau_n| <= gamma f_n`` (``gamma`` in metres), linearised by the two pure-torsion edges
``(f, tau) = (n, +-gamma n)`` (see :func:`taskgrasp.wrench.grasp_matrix.primitive_wrenches`).
"""

from __future__ import annotations

import numpy as np

from ._validate import friction, positive_int, unit_vectors
from .errors import WrenchInputError

__all__ = ["cone_edges_local", "friction_cone_edges", "pyramid_angles", "tangent_basis"]


def tangent_basis(normals, tangents=None, *, normalize: bool = False):
    """Right-handed tangent bases ``(t1, t2)`` of contact normals.

    Parameters
    ----------
    normals : array_like, shape (n, 3)
        Inward unit contact normals, object frame.
    tangents : array_like, shape (n, 3), optional
        Preferred first tangent directions. Each is projected onto the plane orthogonal to its
        normal and normalised; a tangent (nearly) parallel to its normal is an error. If
        omitted, ``t1 = normalize(n x e)`` with ``e`` the coordinate axis least aligned with
        ``n`` (first such axis on ties): deterministic, but not rotation-equivariant; pass
        ``tangents`` when pyramid orientation must follow a rotation of the grasp.
    normalize : bool
        Passed to the normal validation rule (see ``_validate.unit_vectors``).

    Returns
    -------
    t1, t2 : ndarray, shape (n, 3)
        Unit tangents with ``t1 x t2 = n``.
    """
    return _tangent_basis(unit_vectors(normals, "normals", normalize=normalize), tangents)


def _tangent_basis(n: np.ndarray, tangents=None):
    """:func:`tangent_basis` for validated unit normals ``n`` (n, 3)."""
    if tangents is None:
        axis = np.argmin(np.abs(n), axis=1)
        e = np.zeros_like(n)
        e[np.arange(len(n)), axis] = 1.0
        t1 = cross(n, e)
    else:
        t = np.asarray(tangents, dtype=np.float64)
        if t.shape != n.shape or not np.all(np.isfinite(t)):
            raise WrenchInputError(
                f"tangents: expected finite values of shape {n.shape} (one per normal); found "
                f"shape {t.shape}."
            )
        t1 = t - np.sum(t * n, axis=1, keepdims=True) * n
    lengths = np.linalg.norm(t1, axis=1)
    if np.any(lengths < 1e-9):
        i = int(np.argmax(lengths < 1e-9))
        raise WrenchInputError(
            f"tangents: row {i} is parallel to its normal; give a direction in the contact plane."
        )
    t1 = t1 / lengths[:, None]
    t2 = cross(n, t1)
    return t1, t2


def cone_edges_local(mu: float = 1.0, m: int = 8, *, phase: float = 0.0) -> np.ndarray:
    """Pyramid edges in the contact frame ``(t1, t2, n)``.

    Parameters
    ----------
    mu : float
        Coulomb friction coefficient, > 0.
    m : int
        Number of pyramid edges, >= 3.
    phase : float
        Angle of the first edge from ``t1`` toward ``t2``, radians.

    Returns
    -------
    ndarray, shape (m, 3)
        ``(mu cos theta_j, mu sin theta_j, 1)``, ``theta_j = phase + 2 pi j / m``: unit normal
        component.
    """
    mu = float(friction(mu, 1)[0])
    m = positive_int(m, "m", minimum=3)
    theta = pyramid_angles(m, _phase(phase, 1))[0]
    return np.column_stack([mu * np.cos(theta), mu * np.sin(theta), np.ones(m)])


def pyramid_angles(m: int, phase=0.0) -> np.ndarray:
    """Edge angles ``theta_j = phase + 2 pi j / m`` in the tangent plane, radians.

    Parameters
    ----------
    m : int
        Pyramid edges, >= 3.
    phase : float or array_like, shape (n,)
        Orientation of the first edge (radians), one value for all contacts or one per contact.

    Returns
    -------
    ndarray, shape (1, m) for a scalar phase, (n, m) for one phase per contact
    """
    m = positive_int(m, "m", minimum=3)
    base = 2.0 * np.pi * np.arange(m) / m
    p = np.asarray(phase, dtype=np.float64)
    return base[None, :] + (p[:, None] if p.ndim == 1 else p)


def _phase(phase, n: int):
    """A validated phase: a finite float (all contacts) or a finite (n,) array."""
    p = np.asarray(phase, dtype=np.float64) if phase is not None else np.float64(0.0)
    if p.ndim == 0 and np.isfinite(p):
        return float(p)
    if p.shape == (n,) and np.all(np.isfinite(p)):
        return p
    raise WrenchInputError(
        f"phase: expected a finite angle in radians (one for every contact) or a finite array "
        f"of shape ({n},) (one per contact); found {phase!r}."
    )


def friction_cone_edges(
    normals, mu=1.0, m: int = 8, *, tangents=None, phase=0.0, normalize: bool = False
) -> np.ndarray:
    """Edges of each contact's linearised friction cone in the object frame.

    Parameters
    ----------
    normals : array_like, shape (n, 3)
        Inward unit contact normals, object frame.
    mu : float or array_like, shape (n,)
        Coulomb friction coefficient(s), > 0.
    m : int
        Pyramid edges per contact, >= 3 (dissertation: 8).
    tangents : array_like, shape (n, 3), optional
        First tangent direction per contact (see :func:`tangent_basis`).
    phase : float or array_like, shape (n,)
        Pyramid orientation about each normal, radians from ``t1`` toward ``t2`` (see the
        module doc); 0 (default) is the unrotated pyramid.
    normalize : bool
        Normalise non-unit normals instead of rejecting them.

    Returns
    -------
    ndarray, shape (n, m, 3)
        Contact forces (per unit normal force) on the pyramid edges, object frame.
    """
    n = unit_vectors(normals, "normals", normalize=normalize)
    m = positive_int(m, "m", minimum=3)
    return _cone_edges(n, friction(mu, len(n)), m, tangents, _phase(phase, len(n)))


def _cone_edges(n: np.ndarray, mus: np.ndarray, m: int, tangents=None, phase=0.0) -> np.ndarray:
    """:func:`friction_cone_edges` for validated inputs (``phase``: float or (n,) array)."""
    t1, t2 = _tangent_basis(n, tangents)
    theta = pyramid_angles(m, phase)  # (1, m) or (n, m)
    c, s = np.cos(theta), np.sin(theta)
    tang = c[:, :, None] * t1[:, None, :] + s[:, :, None] * t2[:, None, :]
    return n[:, None, :] + mus[:, None, None] * tang


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product over the last axis (length 3) with broadcasting; faster than np.cross
    for the small arrays used here."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)
