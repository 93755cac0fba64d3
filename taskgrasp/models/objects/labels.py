"""Thumb-placement labels: where on an object the thumb may go, and which way it may point.

Dissertation section 6.3.2 and Fig. 40: participants coloured regions of an object's surface;
the thumb may be placed only on a coloured region, and the colour fixes the thumb direction
along one of the object's principal axes (red: x, green: y, blue: z). The tote tool carries 161
labelled placements on its handle. Besides labelled regions, a single *demonstrated* thumb
pose (one position, normal and direction) can constrain the search.

A label is a point on the surface (object frame, metres), the outward unit surface normal
there, and a unit thumb direction along an object axis (``+x``, ``+y`` or ``+z``; the sign is a
convention, the planner treats the axis as the constraint). A direction is admissible at a point
when it is roughly tangent to the surface: ``|direction . normal| <= MAX_NORMAL_COS``.

The labels here are authored by taskgrasp (region boxes on the procedural parts, points drawn
from a seeded generator): synthetic labels, not the dissertation participants' labels. Objects
outside the library have no region boxes: label them automatically
(:func:`taskgrasp.models.objects.auto_labels.auto_labels`) or carry a library object's labels
across by shape matching (:func:`taskgrasp.models.objects.label_transfer.transfer_labels`).
:func:`check_labels_on_surface` refuses labels that belong to another object.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import trimesh

from .model import ObjectModel

#: A thumb direction must be at least 60 degrees away from the surface normal.
MAX_NORMAL_COS = 0.5
AXES = {"+x": np.array([1.0, 0, 0]), "+y": np.array([0, 1.0, 0]), "+z": np.array([0, 0, 1.0])}
_X, _Y, _Z = (1, 0, 0), (0, 1, 0), (0, 0, 1)


@dataclass(frozen=True)
class RegionSpec:
    """A labelled region: faces whose design-frame centroid lies in ``box``.

    Attributes
    ----------
    name : str
        Region name (a key of ``ObjectModel.regions``, or ``all`` for the whole surface).
    directions : tuple of (3,) design-frame vectors
        Allowed thumb directions in order of preference; each is snapped to the nearest
        object axis. A point takes the first admissible one; points with none are skipped.
    n : int
        Number of labels in the region.
    """

    name: str
    directions: tuple[tuple[float, float, float], ...]
    n: int


#: Label regions per library object (design-frame directions).
LABEL_SPECS: dict[str, tuple[RegionSpec, ...]] = {
    "banana": (RegionSpec("all", (_X, _Y), 40),),
    "beer_bottle": (RegionSpec("body", (_Z,), 50), RegionSpec("neck", (_Z,), 20)),
    "square_bowl": (RegionSpec("rim", (_X, _Y), 50),),
    "bucket": (RegionSpec("handle", (_Y, _Z), 40), RegionSpec("rim", (_Z,), 40)),
    "clothes_iron": (RegionSpec("handle", (_Y, _Z), 60),),
    "headphones": (RegionSpec("band", (_Y, _X), 40), RegionSpec("cups", (_Z, _Y), 40)),
    "hair_brush": (RegionSpec("handle", (_Y, _Z), 60),),
    "hammer": (RegionSpec("handle", (_Y, _Z), 80),),
    "kitchen_knife": (RegionSpec("handle", (_Y, _Z), 60),),
    "mug": (RegionSpec("handle", (_Z, _Y), 40), RegionSpec("body", (_Z,), 40)),
    "dust_pan": (RegionSpec("handle", (_Y, _Z), 40),),
    "frying_pan": (RegionSpec("handle", (_Y, _Z), 60),),
    "screwdriver": (RegionSpec("handle", (_X,), 60),),
    "telephone_handset": (RegionSpec("handle", (_X,), 60),),
    "light_bulb": (RegionSpec("glass", (_Z, _X, _Y), 50),),
    "cup": (RegionSpec("body", (_Z,), 50),),
    "power_drill": (RegionSpec("handle", (_Y, _X), 60),),
    "onion": (RegionSpec("bulb", (_Z, _X, _Y), 50),),
    "spoon": (RegionSpec("handle", (_X,), 50),),
    "pencil": (RegionSpec("body", (_X,), 40),),
    "computer_mouse": (RegionSpec("top", (_X,), 40),),
    "power_adapter": (RegionSpec("case", (_X, _Y, _Z), 50),),
    # Fig. 40: 161 labels on the tote tool's handle; top of the bar -> y, sides -> z
    "tote_tool": (RegionSpec("handle", (_Y, _Z), 161),),
    # the thumb on the rim's top face, pointing along the rim (radially or tangentially)
    "plate": (RegionSpec("rim", (_X, _Y), 50),),
    "sphere": (RegionSpec("all", (_X, _Y, _Z), 60),),
    "box": (RegionSpec("all", (_X, _Y, _Z), 60),),
    "cylinder": (RegionSpec("all", (_Z, _X, _Y), 60),),
    "torus": (RegionSpec("all", (_Z, _X, _Y), 60),),
    "cone": (RegionSpec("all", (_Z, _X, _Y), 60),),
}


@dataclass(frozen=True)
class ThumbLabels:
    """Thumb placements of one object, object frame.

    Attributes
    ----------
    object : str
    positions : (n, 3) float array, metres, on the surface
    normals : (n, 3) float array, outward unit normals
    directions : (n, 3) float array, unit thumb directions along object axes
    axes : (n,) str array, ``+x`` / ``+y`` / ``+z``
    regions : (n,) str array, region names (``demonstrated`` for the demonstrated pose)
    sources : (n,) str array, ``labelled`` or ``demonstrated``
    """

    object: str
    positions: np.ndarray
    normals: np.ndarray
    directions: np.ndarray
    axes: np.ndarray
    regions: np.ndarray
    sources: np.ndarray

    def __len__(self) -> int:
        return len(self.positions)


def snap_to_axis(model: ObjectModel, direction_design) -> str:
    """The object axis (``+x``, ``+y``, ``+z``) nearest to a design-frame direction."""
    d = model.T_design_object[:3, :3].T @ np.asarray(direction_design, float)
    return ("+x", "+y", "+z")[int(np.argmax(np.abs(d)))]


def _region_box(model: ObjectModel, region: str) -> tuple[np.ndarray, np.ndarray]:
    if region == "all":
        lo, hi = model.design_mesh.bounds
        return lo - 1e-3, hi + 1e-3
    if region not in model.regions:
        raise KeyError(
            f"object {model.name}: no region {region!r}; regions: {sorted(model.regions)} or 'all'"
        )
    lo, hi = (np.asarray(b, float) for b in model.regions[region])
    return lo, hi


def region_faces(model: ObjectModel, region: str) -> np.ndarray:
    """Indices of the faces whose design-frame bounding box overlaps the region's box."""
    lo, hi = _region_box(model, region)
    tri = model.to_design(model.mesh.triangles.reshape(-1, 3)).reshape(-1, 3, 3)
    overlap = np.all((tri.min(axis=1) <= hi) & (tri.max(axis=1) >= lo), axis=1)
    return np.flatnonzero(overlap)


def sample_faces(
    mesh: trimesh.Trimesh, faces: np.ndarray, m: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """``m`` points drawn uniformly by area on the faces ``faces`` of ``mesh``.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    faces : (k,) int array
        Indices of the faces to sample.
    m : int
    rng : numpy.random.Generator
        One ``choice`` (faces, area-weighted) and two ``random`` draws (barycentric) of ``m``.

    Returns
    -------
    points : (m, 3) float array, in the mesh's frame
    face_ids : (m,) int array, the face each point lies on
    """
    area = mesh.area_faces[faces]
    chosen = faces[rng.choice(len(faces), size=m, p=area / area.sum())]
    u, v = rng.random(m), rng.random(m)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    tri = mesh.triangles[chosen]
    points = tri[:, 0] + u[:, None] * (tri[:, 1] - tri[:, 0]) + v[:, None] * (tri[:, 2] - tri[:, 0])
    return points, chosen


def admissible_axes(normals: np.ndarray, prefer: tuple[str, ...]) -> np.ndarray:
    """The first axis of ``prefer`` that is admissible at each normal, ``""`` where none is.

    Parameters
    ----------
    normals : (n, 3) float array
        Outward unit normals, object frame.
    prefer : tuple of str
        Axis names (keys of :data:`AXES`) in order of preference.

    Returns
    -------
    (n,) str array
        An axis with ``|axis . normal| <= MAX_NORMAL_COS``, or ``""``.
    """
    axes = np.array([""] * len(normals), dtype=object)
    for name in reversed(prefer):  # the first admissible direction wins
        axes[np.abs(np.asarray(normals) @ AXES[name]) <= MAX_NORMAL_COS] = name
    return axes.astype(str)


def sample_region(model: ObjectModel, spec: RegionSpec, rng: np.random.Generator, batch: int = 8):
    """Sample ``spec.n`` labels in a region: surface points inside the region's box.

    Points are drawn area-weighted on the faces overlapping the box, in batches of
    ``batch * spec.n``, and kept when inside the box with an admissible direction.

    Returns
    -------
    positions : (n, 3), normals : (n, 3), axes : (n,) str

    Raises
    ------
    ValueError
        If the region yields fewer admissible points than ``spec.n`` (a bad region definition).
    """
    faces = region_faces(model, spec.name)
    if len(faces) == 0:
        raise ValueError(f"object {model.name}: region {spec.name!r} selects no faces")
    lo, hi = _region_box(model, spec.name)
    axis_names = tuple(snap_to_axis(model, d) for d in spec.directions)
    got_p, got_n, got_a, count = [], [], [], 0
    for _ in range(40):
        m = batch * spec.n
        points, chosen = sample_faces(model.mesh, faces, m, rng)
        normals = model.mesh.face_normals[chosen]
        design = model.to_design(points)
        inside = np.all((design >= lo) & (design <= hi), axis=1)
        axes = admissible_axes(normals, axis_names)
        keep = np.flatnonzero(inside & (axes != ""))[: spec.n - count]
        got_p.append(points[keep]), got_n.append(normals[keep]), got_a.append(axes[keep])
        count += len(keep)
        if count == spec.n:
            return np.vstack(got_p), np.vstack(got_n), np.concatenate(got_a).astype(str)
    raise ValueError(
        f"object {model.name}: region {spec.name!r} gave {count} admissible labels of "
        f"{spec.n}; expected directions {list(axis_names)} tangent to the region's surface. Fix: "
        "change the region's directions or its box."
    )


class NoLabelSpecsError(ValueError):
    """An object has no label regions (it is not a library object) and none were given."""


class LabelsMismatchError(ValueError):
    """Thumb labels lie off an object's surface: they were made for another object."""


def demonstrated_pose(model: ObjectModel, spec: RegionSpec, samples=None):
    """One demonstrated thumb pose on top of the region: position (3,), normal (3,), axis.

    The query point is 2 cm above the centre of the region's box (design frame), projected to
    the closest surface point; the direction is the region's first admissible one there.

    The top of a region often faces along one of the region's directions (a spec allowing only
    the design ``z`` axis on a whole object, whose top faces ``+z``): then no direction is
    admissible at the projected point. With ``samples`` (the region's sampled labels) the pose
    falls back to the sample nearest the projected point, which is on the surface, inside the
    region and admissible by construction; without, that is a ValueError.

    Parameters
    ----------
    model : ObjectModel
    spec : RegionSpec
    samples : tuple (positions (k, 3), normals (k, 3), axes (k,)), optional
        The region's labels from :func:`sample_region`.
    """
    lo, hi = _region_box(model, spec.name)
    query = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, hi[2] + 0.02])
    point, _, tri = trimesh.proximity.closest_point(model.mesh, model.to_object(query[None]))
    normal = model.mesh.face_normals[tri[0]]
    for d in spec.directions:
        name = snap_to_axis(model, d)
        if abs(normal @ AXES[name]) <= MAX_NORMAL_COS:
            return point[0], normal, name
    if samples is not None and len(samples[0]):
        k = int(np.argmin(np.linalg.norm(samples[0] - point[0], axis=1)))
        return samples[0][k], samples[1][k], str(samples[2][k])
    raise ValueError(
        f"object {model.name}: no admissible direction of region {spec.name!r} at the "
        "demonstrated pose (the top of the region faces along its directions); pass the "
        "region's samples or label_object(..., demonstrated=False)"
    )


def label_object(
    model: ObjectModel,
    rng: np.random.Generator,
    specs: tuple[RegionSpec, ...] | None = None,
    *,
    demonstrated: bool = True,
) -> ThumbLabels:
    """All labels of an object: each region's samples, then (optionally) one demonstrated pose.

    Parameters
    ----------
    model : ObjectModel
    rng : numpy.random.Generator
    specs : tuple of RegionSpec, optional
        Label regions; default :data:`LABEL_SPECS` of a library object.
    demonstrated : bool
        Append the demonstrated pose of the first region (:func:`demonstrated_pose`, falling
        back to the region's sample nearest the top when the top admits no direction).

    Raises
    ------
    NoLabelSpecsError
        If ``specs`` is None and the object is not in :data:`LABEL_SPECS`.
    """
    if specs is None:
        if model.name not in LABEL_SPECS:
            raise NoLabelSpecsError(
                f"object {model.name!r} has no label regions (it is not a library object); "
                "label it with auto_labels(obj, rng) or transfer_labels(obj, source, "
                "source_labels) (labels=auto or labels=transfer:<library object>), or pass specs"
            )
        specs = LABEL_SPECS[model.name]
    pos, nor, axes, regions, sources = [], [], [], [], []
    for spec in specs:
        p, n, a = sample_region(model, spec, rng)
        pos.append(p), nor.append(n), axes.append(a)
        regions += [spec.name] * len(p)
        sources += ["labelled"] * len(p)
    if demonstrated:
        p, n, a = demonstrated_pose(model, specs[0], (pos[0], nor[0], axes[0]))
        pos.append(p[None]), nor.append(n[None]), axes.append(np.array([a]))
        regions.append("demonstrated")
        sources.append("demonstrated")
    axes_all = np.concatenate(axes)
    return ThumbLabels(
        object=model.name,
        positions=np.vstack(pos),
        normals=np.vstack(nor),
        directions=np.array([AXES[a] for a in axes_all]),
        axes=axes_all,
        regions=np.array(regions),
        sources=np.array(sources),
    )


def surface_distances(model: ObjectModel, points: np.ndarray) -> np.ndarray:
    """Unsigned distance (m) of object-frame points (n, 3) to the object's surface, (n,)."""
    _, dist, _ = trimesh.proximity.closest_point(model.mesh, np.asarray(points, float))
    return np.asarray(dist)


def check_labels_on_surface(model: ObjectModel, labels: ThumbLabels, tol: float = 0.002) -> None:
    """Refuse labels that do not lie on ``model``'s surface (they belong to another object).

    Every producer of labels (region sampling, automatic labels, transfer) puts them on the
    surface of the object they are for (to round-off), so a label farther than ``tol`` from
    ``model.mesh`` means the labels were made on another mesh (e.g. the library hammer's labels
    on an imported hammer scan).

    Parameters
    ----------
    model : ObjectModel
    labels : ThumbLabels
        Positions in ``model``'s object frame.
    tol : float
        Largest allowed distance of any label to the surface, m.

    Raises
    ------
    LabelsMismatchError
        If any label is farther than ``tol`` from the surface (median and max in the message).
    """
    if len(labels) == 0:
        return
    dist = surface_distances(model, labels.positions)
    off = int((dist > tol).sum())
    where = model.dataset_ref or (os.path.basename(model.path) if model.path else None)
    surface = f"{model.name}'s surface" + (f" ({where})" if where else "")
    if off:
        raise LabelsMismatchError(
            f"labels of {labels.object} are {1e3 * np.median(dist):.1f} mm (median; max "
            f"{1e3 * dist.max():.1f} mm, {off} of {len(dist)} beyond {1e3 * tol:g} mm) off "
            f"{surface}: they belong to another object; use labels=auto or "
            "transfer:<object>"
        )
