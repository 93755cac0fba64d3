"""Contact frames, grasp matrix and primitive wrenches.

Conventions (``../shared/DESIGN.md``): everything is in the **object frame**; a wrench is
``[fx, fy, fz, tx, ty, tz]`` with the torque taken about the centre of mass ``com`` and divided
by a characteristic length ``char_length`` (metres) so that all six components are in newtons.
The characteristic length is a parameter of every function here and is recorded on the
:class:`~taskgrasp.wrench.gws.GraspWrenchSpace`; DESIGN.md's default is the object's largest
COM-to-surface distance (:func:`characteristic_length`), as in GraspIt!.
"""

from __future__ import annotations

import numpy as np

from ._validate import friction, points3, positive_float, positive_int, unit_vectors
from .cones import _cone_edges, _phase, _tangent_basis, cross
from .errors import WrenchInputError

__all__ = [
    "characteristic_length",
    "contact_frames",
    "grasp_matrix",
    "primitive_wrenches",
]


def characteristic_length(surface_points, com=(0.0, 0.0, 0.0)) -> float:
    """Largest distance from the COM to the object's surface (DESIGN.md's default length).

    Parameters
    ----------
    surface_points : array_like, shape (p, 3)
        Surface samples or mesh vertices, metres, object frame.
    com : array_like, shape (3,)
        Centre of mass, metres, object frame.

    Returns
    -------
    float
        ``max_i |p_i - com|`` in metres (> 0).
    """
    p = points3(surface_points, "surface_points")
    c = _com(com)
    d = float(np.max(np.linalg.norm(p - c, axis=1)))
    if d <= 0.0:
        raise WrenchInputError("surface_points: all points coincide with the COM; length is 0.")
    return d


def contact_frames(normals, tangents=None, *, normalize: bool = False) -> np.ndarray:
    """Rotation of each contact frame in the object frame.

    Parameters
    ----------
    normals : array_like, shape (n, 3)
        Inward unit contact normals, object frame.
    tangents : array_like, shape (n, 3), optional
        First tangent directions (see :func:`taskgrasp.wrench.cones.tangent_basis`).
    normalize : bool
        Normalise non-unit normals instead of rejecting them.

    Returns
    -------
    ndarray, shape (n, 3, 3)
        ``R_i`` with columns ``(t1, t2, n)``: maps contact-frame vectors to the object frame.
    """
    n = unit_vectors(normals, "normals", normalize=normalize)
    t1, t2 = _tangent_basis(n, tangents)
    return np.stack([t1, t2, n], axis=2)


def grasp_matrix(
    points,
    normals,
    *,
    char_length: float,
    com=(0.0, 0.0, 0.0),
    soft_finger: bool = False,
    tangents=None,
    normalize: bool = False,
) -> np.ndarray:
    """Grasp matrix G (dissertation eq. 4.4): contact-frame forces to the object wrench.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Contact points, metres, object frame.
    normals : array_like, shape (n, 3)
        Inward unit contact normals, object frame.
    char_length : float
        Torque scale L in metres (> 0); torque rows are divided by it.
    com : array_like, shape (3,)
        Centre of mass, metres, object frame (torque reference point).
    soft_finger : bool
        Add a fourth column per contact: the torsional moment about the normal (N m).
    tangents : array_like, shape (n, 3), optional
        First tangent directions of the contact frames.
    normalize : bool
        Normalise non-unit normals instead of rejecting them.

    Returns
    -------
    ndarray, shape (6, 3n) or (6, 4n)
        Columns of contact ``i`` map its force ``(f_t1, f_t2, f_n)`` (N, contact frame) and, for
        soft fingers, its torsion ``tau_n`` (N m) to ``[f; (r_i x f + tau_n n) / L]``,
        ``r_i = p_i - com``.
    """
    p = points3(points, "points", allow_empty=True)
    n = unit_vectors(normals, "normals", normalize=normalize, n=len(p))
    L = positive_float(char_length, "char_length")
    R = contact_frames(n, tangents)
    r = p - _com(com)
    blocks = []
    for i in range(len(p)):
        Gi = np.zeros((6, 4 if soft_finger else 3))
        Gi[:3, :3] = R[i]
        Gi[3:, :3] = _skew(r[i]) @ R[i] / L
        if soft_finger:
            Gi[3:, 3] = n[i] / L
        blocks.append(Gi)
    return np.hstack(blocks) if blocks else np.zeros((6, 0))


def primitive_wrenches(
    points,
    normals,
    *,
    char_length: float,
    com=(0.0, 0.0, 0.0),
    mu=1.0,
    m: int = 8,
    torsional_friction: float | None = None,
    tangents=None,
    phase=0.0,
    normalize: bool = False,
    check_inward: bool = True,
) -> np.ndarray:
    """Wrenches of the friction-pyramid edges of every contact (unit normal force each).

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Contact points, metres, object frame.
    normals : array_like, shape (n, 3)
        **Inward** unit contact normals (pointing into the object), object frame. A length
        within 1e-6 of 1 is accepted; other lengths are rejected unless ``normalize=True``.
    char_length : float
        Torque scale L in metres (> 0).
    com : array_like, shape (3,)
        Centre of mass, metres, object frame.
    mu : float or array_like, shape (n,)
        Coulomb friction coefficient(s), > 0.
    m : int
        Pyramid edges per contact, >= 3.
    torsional_friction : float, optional
        Soft-finger torsional coefficient ``gamma`` in metres (``|tau_n| <= gamma f_n``). Adds
        the two edges ``(n, +-gamma n / L)`` per contact (a linearised "linear" soft-finger
        model: the hull of the pyramid and the two pure-torsion edges, an inner approximation
        of the elliptic model). ``None`` (default): hard finger.
    tangents : array_like, shape (n, 3), optional
        First tangent direction per contact (pyramid orientation).
    phase : float or array_like, shape (n,)
        Pyramid orientation about each normal: angle of the first edge from ``t1`` toward
        ``t2``, radians (:mod:`taskgrasp.wrench.cones`). 0 (default) is the unrotated pyramid,
        bit for bit; ``2 pi / m`` permutes the edges (the same GWS).
    normalize : bool
        Normalise non-unit normals instead of rejecting them.
    check_inward : bool
        Reject a grasp in which **every** normal points away from the COM
        (``n . (com - p) < 0`` for all contacts): the signature of outward normals. Internal
        grasps (e.g. expanding inside a ring) legitimately do this; pass ``False`` for them.

    Returns
    -------
    ndarray, shape (n, e, 6)
        ``e = m`` (hard finger) or ``m + 2`` (soft finger) wrenches per contact, in newtons
        per newton of normal force (torque divided by ``char_length``), object frame.
    """
    p = points3(points, "points", allow_empty=True)
    n = unit_vectors(normals, "normals", normalize=normalize, n=len(p))
    L = positive_float(char_length, "char_length")
    mus = friction(mu, len(p))
    m = positive_int(m, "m", minimum=3)
    phi = _phase(phase, len(p))
    c = _com(com)
    r = p - c
    if check_inward and len(p) and np.all(np.sum(n * (c - p), axis=1) < 0.0):
        raise WrenchInputError(
            "normals: every contact normal points away from the centre of mass; taskgrasp "
            "expects inward normals (into the object). Negate them (normals = -normals), or pass "
            "check_inward=False for an internal grasp."
        )
    if len(p) == 0:
        return np.zeros((0, m + (2 if torsional_friction is not None else 0), 6))
    f = _cone_edges(n, mus, m, tangents, phi)  # (n, m, 3)
    tau = cross(r[:, None, :], f) / L
    w = np.concatenate([f, tau], axis=2)
    if torsional_friction is not None:
        g = positive_float(torsional_friction, "torsional_friction")
        base = cross(r, n) / L
        tors = np.stack(
            [
                np.concatenate([n, base + g * n / L], axis=1),
                np.concatenate([n, base - g * n / L], axis=1),
            ],
            axis=1,
        )
        w = np.concatenate([w, tors], axis=1)
    return w


def _com(com) -> np.ndarray:
    c = np.asarray(com, dtype=np.float64)
    if c.shape != (3,) or not np.all(np.isfinite(c)):
        raise WrenchInputError(
            f"com: expected a finite point of shape (3,) in metres (object frame); found {c!r}."
        )
    return c


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
