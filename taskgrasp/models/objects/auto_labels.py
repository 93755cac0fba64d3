"""Automatic thumb labels for any object: points the thumb pad can touch, spread evenly.

An object outside the library has no labelled regions (:data:`labels.LABEL_SPECS`), so its
labels are generated from the geometry alone (issue #15, part 3a):

1. **Candidates**: ``n_candidates`` points drawn uniformly by area over the whole surface (seeded
   generator), each with its face's outward normal.
2. **The thumb pad fits** (:func:`pad_clearance`): the thumb tip is a sphere of radius
   ``pad_radius`` (default :data:`PAD_RADIUS` = 10 mm: the Barrett hand's fingertip pad offset
   is 9.5 mm and the Shadow hand's thumb-tip capsule radius 9.2 mm, close to a human thumb's
   pad; the planner places the pad's centre at ``p + r n`` exactly like this, see
   :mod:`taskgrasp.planning.thumb`). A point is kept when the sphere centred at ``p + r n``
   stays out of the solid: its distance to the surface is at least ``r -`` :data:`MAX_PENETRATION`
   (0.5 mm: creases where convex parts of a V-HACD union meet at a few degrees would otherwise
   reject their neighbourhood; the rim of a slot narrower than ``2 r`` is still rejected).
   On a convex surface the distance is exactly ``r``; slots, holes and gaps narrower than the
   pad (fork tines, the inside of a handle loop) fail.
3. **Not deep inside a concavity** (:func:`access_depth`): the pad must reach the point from
   outside the object's convex hull along a straight, unobstructed path no longer than
   ``max_depth`` (default :data:`MAX_HULL_DEPTH` = 20 mm, one pad diameter). A pocket wide
   enough for the pad (the inside of a cup or a bowl) passes step 2, but a hand reaches into it
   only about as deep as its thumb tip is wide before the rest of the finger and the palm meet
   the rim; the inner rim of a cup stays labelled, its bottom does not. The plain distance to
   the hull (:func:`hull_depth`) is not enough: the inside bottom of a bowl is a few
   millimetres from the hull's base *through the material*.
4. **Directions**: the first admissible object axis of ``prefer`` (``|axis . n| <=``
   :data:`labels.MAX_NORMAL_COS`); points with none are dropped. The default prefers the two
   axes across the long axis (``+y``, ``+z``) and falls back to the long axis ``+x``: a power
   wrap around a handle flexes the thumb in a plane across the handle, which is how the library's
   handle labels are coloured (hammer, knife, pans, brush, iron; Fig. 40's tote handle: ``y`` on
   top, ``z`` on the sides). ``axes="all"`` gives one label per admissible axis instead.
5. **Even spread**: farthest-point subsampling (:func:`farthest_points`) of the kept candidates
   down to ``n``, starting from the first kept candidate (the candidates are random draws), so
   labels cover the graspable surface instead of clustering on its largest faces. The ray test
   of step 3 runs lazily, only on the candidates the subsampling reaches; the picks are the same
   as testing every candidate first (:func:`auto_candidates` does that, for diagnostics).

Labels are synthetic: region ``auto``, source ``automatic``; there is no demonstrated pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from .labels import AXES, MAX_NORMAL_COS, ThumbLabels, admissible_axes, sample_faces
from .model import ObjectModel

__all__ = [
    "DEFAULT_PREFER",
    "MAX_HULL_DEPTH",
    "MAX_PENETRATION",
    "PAD_RADIUS",
    "AutoLabelCandidates",
    "auto_candidates",
    "auto_labels",
    "farthest_points",
    "hull_depth",
    "pad_clearance",
]

#: Thumb pad radius, m (Barrett pad offset 9.5 mm, Shadow thumb-tip capsule 9.2 mm).
PAD_RADIUS = 0.010
#: How far the pad sphere may dip into neighbouring surface and still count as fitting, m.
MAX_PENETRATION = 0.0005
#: Longest straight way of the pad inside the convex hull to a label, m (one pad diameter).
MAX_HULL_DEPTH = 0.020
#: Axis preference: across the long axis first (the wrap of a handle), the long axis last.
DEFAULT_PREFER = ("+y", "+z", "+x")


def pad_clearance(mesh: trimesh.Trimesh, points, normals, radius: float = PAD_RADIUS):
    """Distance (m) from the pad centre ``p + radius n`` to the surface, per point.

    Equal to ``radius`` where the pad touches the surface only at ``p`` (any convex
    neighbourhood), smaller where other surface comes within the pad (a concavity narrower than
    the pad). A pad centre inside the solid is always closer than ``radius`` to the surface (the
    segment from ``p`` crossed it), so the unsigned distance is enough.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Watertight surface, same frame as the points.
    points, normals : (n, 3) float arrays
        Surface points (m) and outward unit normals.
    radius : float
        Pad radius, m.

    Returns
    -------
    (n,) float array, m
    """
    centres = np.asarray(points, float) + radius * np.asarray(normals, float)
    _, dist, _ = trimesh.proximity.closest_point(mesh, centres)
    return np.asarray(dist)


def _hull_planes(mesh: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray]:
    hull = mesh.convex_hull
    normals = hull.face_normals
    return normals, np.einsum("ij,ij->i", normals, hull.triangles[:, 0])


def hull_depth(mesh: trimesh.Trimesh, points) -> np.ndarray:
    """Euclidean distance (m) of points inside the convex hull to the hull's surface.

    For a point inside a convex polytope the distance to its boundary is the smallest distance
    to a facet plane; points on or outside the hull give 0. This is a lower bound of
    :func:`access_depth` (a straight path out is at least this long).

    Parameters
    ----------
    mesh : trimesh.Trimesh
    points : (n, 3) float array, m, same frame

    Returns
    -------
    (n,) float array, m, >= 0
    """
    normals, offsets = _hull_planes(mesh)
    depth = (offsets[None, :] - np.asarray(points, float) @ normals.T).min(axis=1)
    return np.clip(depth, 0.0, None)


def fan_directions(normal: np.ndarray, tilts=(0.0, 40.0, 75.0), azimuths: int = 8) -> np.ndarray:
    """Unit directions around ``normal``: the normal, then rings tilted by ``tilts`` (degrees).

    Returns
    -------
    (1 + azimuths * (len(tilts) - 1), 3) float array (a tilt of 0 gives the normal once)
    """
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    helper = np.eye(3)[int(np.argmin(np.abs(n)))]
    u = np.cross(n, helper)
    u /= np.linalg.norm(u)
    v = np.cross(n, u)
    out = []
    for tilt in np.deg2rad(tilts):
        if tilt == 0:
            out.append(n)
            continue
        for phi in np.linspace(0, 2 * np.pi, azimuths, endpoint=False):
            out.append(np.cos(tilt) * n + np.sin(tilt) * (np.cos(phi) * u + np.sin(phi) * v))
    return np.asarray(out)


def access_depth(
    mesh: trimesh.Trimesh,
    points,
    normals,
    radius: float = PAD_RADIUS,
    *,
    max_depth: float | None = None,
) -> np.ndarray:
    """How far (m) the thumb pad must travel inside the convex hull to reach each point.

    The pad centre ``c = p + radius n`` is connected to the outside of the convex hull by
    straight rays over a fan of directions (:func:`fan_directions`: the normal and rings at
    40 and 75 degrees from it); a ray that hits the object before leaving the hull is blocked.
    The depth is the shortest unblocked ray's length inside the hull (0 when ``c`` is outside
    the hull, ``inf`` when every ray is blocked). The pad's width along the ray is not checked
    (the pad-fit test covers the neighbourhood of ``p``).

    Parameters
    ----------
    mesh : trimesh.Trimesh
    points, normals : (n, 3) float arrays, m and outward unit normals
    radius : float
        Pad radius, m.
    max_depth : float, optional
        Points whose :func:`hull_depth` already exceeds it are returned as that lower bound
        (no rays cast): they are deeper than ``max_depth`` whatever the rays say.

    Returns
    -------
    (n,) float array, m
    """
    centres = np.asarray(points, float) + radius * np.asarray(normals, float)
    hn, hb = _hull_planes(mesh)
    slack = hb[None, :] - centres @ hn.T  # (n, faces) >= 0 inside
    depth = np.clip(slack.min(axis=1), 0.0, None)
    todo = np.flatnonzero(slack.min(axis=1) > 0)
    if max_depth is not None:
        todo = todo[depth[todo] <= max_depth]
    if len(todo) == 0:
        return depth
    fans = np.stack([fan_directions(normals[k]) for k in todo])  # (t, d, 3)
    n_dir = fans.shape[1]
    origins = np.repeat(centres[todo], n_dir, axis=0)
    dirs = fans.reshape(-1, 3)
    speed = dirs @ hn.T  # (rays, faces)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_plane = np.where(speed > 1e-12, np.repeat(slack[todo], n_dir, axis=0) / speed, np.inf)
    t_exit = t_plane.min(axis=1)
    locations, index_ray, _ = mesh.ray.intersects_location(origins, dirs, multiple_hits=False)
    t_hit = np.full(len(origins), np.inf)
    t_hit[index_ray] = np.einsum("ij,ij->i", locations - origins[index_ray], dirs[index_ray])
    free = np.where(t_hit > t_exit, t_exit, np.inf).reshape(len(todo), n_dir)
    depth[todo] = free.min(axis=1)
    return depth


def farthest_points(points: np.ndarray, n: int, accept=None, *, batch: int = 24) -> np.ndarray:
    """Indices of ``n`` points by farthest-point sampling, the first being point 0.

    Each pick is the point farthest from those picked so far (ties: the lowest index). With
    ``accept`` the sampling runs over the accepted points only, testing lazily: a point is
    tested when it would be picked next (with the ``batch - 1`` next-farthest untested ones),
    so an expensive test runs on a fraction of the points; the picks equal those of sampling
    over the accepted subset (first point: the lowest accepted index).

    Parameters
    ----------
    points : (m, 3) float array
    n : int
        Number to pick; all accepted points (in pick order) when fewer.
    accept : callable, optional
        ``accept(indices (k,) int) -> (k,) bool``.
    batch : int
        Points tested per call of ``accept``.

    Returns
    -------
    (<= n,) int array, in pick order
    """
    m = len(points)
    status = np.zeros(m, dtype=int) if accept is not None else np.ones(m, dtype=int)
    score = np.full(m, np.inf)  # distance to the picked set; -inf = rejected or picked
    picked: list[int] = []
    while len(picked) < n:
        best = int(np.argmax(score)) if m else 0
        if m == 0 or score[best] == -np.inf:
            break
        if status[best] == 0:
            order = np.flatnonzero((status == 0) & (score > -np.inf))
            if np.isinf(score[best]):  # nothing picked yet: lowest indices first
                todo = order[:batch]
            else:
                todo = order[np.argsort(-score[order], kind="stable")[:batch]]
            ok = np.asarray(accept(todo), dtype=bool)
            status[todo] = np.where(ok, 1, -1)
            score[todo[~ok]] = -np.inf
            continue
        picked.append(best)
        d = np.linalg.norm(points - points[best], axis=1)
        score = np.where(score == -np.inf, -np.inf, np.minimum(score, d))
        score[best] = -np.inf
    return np.asarray(picked, dtype=int)


@dataclass(frozen=True)
class AutoLabelCandidates:
    """Surface candidates of automatic labelling and why each was kept or not.

    Attributes
    ----------
    positions, normals : (m, 3) float arrays, object frame (m, outward unit)
    clearance : (m,) float array
        :func:`pad_clearance`, m.
    depth : (m,) float array
        :func:`access_depth`, m; NaN where not measured (the pad does not fit or no axis).
    axes : (m,) str array
        First admissible preferred axis, ``""`` where none.
    pad_fits, shallow, keep : (m,) bool arrays
        Clearance test, depth test, and both with an admissible axis.
    """

    positions: np.ndarray
    normals: np.ndarray
    clearance: np.ndarray
    depth: np.ndarray
    axes: np.ndarray
    pad_fits: np.ndarray
    shallow: np.ndarray
    keep: np.ndarray


def auto_candidates(
    obj: ObjectModel,
    rng: np.random.Generator,
    *,
    n_candidates: int = 2400,
    pad_radius: float = PAD_RADIUS,
    max_penetration: float = MAX_PENETRATION,
    max_depth: float = MAX_HULL_DEPTH,
    prefer: tuple[str, ...] = DEFAULT_PREFER,
) -> AutoLabelCandidates:
    """Steps 1-4 of automatic labelling (module docstring): candidates and their tests."""
    mesh = obj.mesh
    faces = np.arange(len(mesh.faces))
    points, chosen = sample_faces(mesh, faces, n_candidates, rng)
    normals = mesh.face_normals[chosen]
    clearance = pad_clearance(mesh, points, normals, pad_radius)
    axes = admissible_axes(normals, prefer)
    pad_fits = clearance >= pad_radius - max_penetration
    depth = np.full(len(points), np.nan)  # measured only where the pad fits with an axis
    test = np.flatnonzero(pad_fits & (axes != ""))
    depth[test] = access_depth(mesh, points[test], normals[test], pad_radius, max_depth=max_depth)
    shallow = depth <= max_depth
    return AutoLabelCandidates(
        positions=points,
        normals=normals,
        clearance=clearance,
        depth=depth,
        axes=axes,
        pad_fits=pad_fits,
        shallow=shallow,
        keep=pad_fits & shallow & (axes != ""),
    )


def _check_args(obj, n, n_candidates, pad_radius, max_depth, prefer, axes) -> None:
    if not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"auto_labels on {obj.name}: n={n!r}; expected an integer >= 1")
    if n_candidates < n:
        raise ValueError(
            f"auto_labels on {obj.name}: n_candidates={n_candidates} < n={n}; expected at least "
            "n candidates (default 40 n)"
        )
    if not pad_radius > 0 or not max_depth >= 0:
        raise ValueError(
            f"auto_labels on {obj.name}: pad_radius={pad_radius}, max_depth={max_depth}; "
            "expected pad_radius > 0 and max_depth >= 0 (metres)"
        )
    bad = [a for a in prefer if a not in AXES]
    if bad or not prefer:
        raise ValueError(
            f"auto_labels on {obj.name}: prefer={prefer!r}; expected axes from {list(AXES)}"
        )
    if axes not in ("first", "all"):
        raise ValueError(f"auto_labels on {obj.name}: axes={axes!r}; expected 'first' or 'all'")


def auto_labels(
    obj: ObjectModel,
    rng: np.random.Generator,
    *,
    n: int = 60,
    n_candidates: int | None = None,
    pad_radius: float = PAD_RADIUS,
    max_penetration: float = MAX_PENETRATION,
    max_depth: float = MAX_HULL_DEPTH,
    prefer: tuple[str, ...] = DEFAULT_PREFER,
    axes: str = "first",
) -> ThumbLabels:
    """Automatic thumb labels over the surface the thumb pad can touch (module docstring).

    Parameters
    ----------
    obj : ObjectModel
        Any object (library or imported); labels are in its object frame.
    rng : numpy.random.Generator
        Source of every draw: the same seed gives the same labels.
    n : int
        Number of label points.
    n_candidates : int, optional
        Area-weighted surface candidates (default ``max(40 n, 2000)``).
    pad_radius : float
        Thumb pad sphere radius, m.
    max_penetration : float
        Allowed dip of the pad sphere into neighbouring surface, m.
    max_depth : float
        Deepest allowed point inside the convex hull, m.
    prefer : tuple of str
        Object axes in order of preference.
    axes : {"first", "all"}
        One label per point with its first admissible axis, or one per admissible axis.

    Returns
    -------
    ThumbLabels
        ``n`` points (fewer only when fewer candidates pass; then all of them), region ``auto``,
        source ``automatic``. With ``axes="all"`` a point appears once per admissible axis.

    Raises
    ------
    ValueError
        Bad arguments, or no candidate passes (the message gives the counts per test).
    """
    n_candidates = max(40 * n, 2000) if n_candidates is None else n_candidates
    _check_args(obj, n, n_candidates, pad_radius, max_depth, prefer, axes)
    mesh = obj.mesh
    points, chosen = sample_faces(mesh, np.arange(len(mesh.faces)), n_candidates, rng)
    normals = mesh.face_normals[chosen]
    first = admissible_axes(normals, prefer)
    clearance = pad_clearance(mesh, points, normals, pad_radius)
    cheap = np.flatnonzero((clearance >= pad_radius - max_penetration) & (first != ""))

    def shallow(idx):  # the ray test (access_depth) runs lazily, on the points FPS reaches
        k = cheap[idx]
        return access_depth(mesh, points[k], normals[k], pad_radius, max_depth=max_depth) <= (
            max_depth
        )

    pick = cheap[farthest_points(points[cheap], n, shallow)]
    if len(pick) == 0:
        fits = int((clearance >= pad_radius - max_penetration).sum())
        raise ValueError(
            f"auto_labels on {obj.name}: none of {n_candidates} surface points is graspable "
            f"(a pad of {1e3 * pad_radius:g} mm fits at {fits}, an axis of {list(prefer)} is "
            f"admissible at {int((first != '').sum())}, both at {len(cheap)}, and none of those "
            f"is within {1e3 * max_depth:g} mm of the outside of the convex hull); try a "
            "smaller pad_radius, a larger max_depth or more axes in prefer"
        )
    pos, nor = points[pick], normals[pick]
    if axes == "first":
        names = first[pick]
    else:
        rows = [(k, a) for k in range(len(pick)) for a in prefer]
        rows = [(k, a) for k, a in rows if abs(nor[k] @ AXES[a]) <= MAX_NORMAL_COS]
        pos = np.array([pos[k] for k, _ in rows])
        nor = np.array([nor[k] for k, _ in rows])
        names = np.array([a for _, a in rows])
    names = np.asarray(names, dtype=str)
    return ThumbLabels(
        object=obj.name,
        positions=np.asarray(pos, float),
        normals=np.asarray(nor, float),
        directions=np.array([AXES[a] for a in names]),
        axes=names,
        regions=np.array(["auto"] * len(names)),
        sources=np.array(["automatic"] * len(names)),
    )
