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
from a seeded generator): synthetic labels, not the dissertation participants' labels.
"""

from __future__ import annotations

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
    area = model.mesh.area_faces[faces]
    axis_names = [snap_to_axis(model, d) for d in spec.directions]
    got_p, got_n, got_a, count = [], [], [], 0
    for _ in range(40):
        m = batch * spec.n
        chosen = faces[rng.choice(len(faces), size=m, p=area / area.sum())]
        u, v = rng.random(m), rng.random(m)
        flip = u + v > 1
        u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
        tri = model.mesh.triangles[chosen]
        points = (
            tri[:, 0] + u[:, None] * (tri[:, 1] - tri[:, 0]) + v[:, None] * (tri[:, 2] - tri[:, 0])
        )
        normals = model.mesh.face_normals[chosen]
        design = model.to_design(points)
        inside = np.all((design >= lo) & (design <= hi), axis=1)
        axes = np.array([""] * m, dtype=object)
        for name in reversed(axis_names):  # the first admissible direction wins
            axes[np.abs(normals @ AXES[name]) <= MAX_NORMAL_COS] = name
        keep = np.flatnonzero(inside & (axes != ""))[: spec.n - count]
        got_p.append(points[keep]), got_n.append(normals[keep]), got_a.append(axes[keep])
        count += len(keep)
        if count == spec.n:
            return np.vstack(got_p), np.vstack(got_n), np.concatenate(got_a).astype(str)
    raise ValueError(
        f"object {model.name}: region {spec.name!r} gave {count} admissible labels of "
        f"{spec.n}; expected directions {axis_names} tangent to the region's surface. Fix: "
        "change the region's directions or its box."
    )


def demonstrated_pose(model: ObjectModel, spec: RegionSpec):
    """One demonstrated thumb pose on top of the region: position (3,), normal (3,), axis.

    The query point is 2 cm above the centre of the region's box (design frame), projected to
    the closest surface point; the direction is the region's first admissible one there.
    """
    lo, hi = _region_box(model, spec.name)
    query = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, hi[2] + 0.02])
    point, _, tri = trimesh.proximity.closest_point(model.mesh, model.to_object(query[None]))
    normal = model.mesh.face_normals[tri[0]]
    for d in spec.directions:
        name = snap_to_axis(model, d)
        if abs(normal @ AXES[name]) <= MAX_NORMAL_COS:
            return point[0], normal, name
    raise ValueError(f"object {model.name}: no admissible direction at the demonstrated pose")


def label_object(
    model: ObjectModel, rng: np.random.Generator, specs: tuple[RegionSpec, ...] | None = None
) -> ThumbLabels:
    """All labels of an object: each region's samples, then one demonstrated pose."""
    specs = specs if specs is not None else LABEL_SPECS[model.name]
    pos, nor, axes, regions, sources = [], [], [], [], []
    for spec in specs:
        p, n, a = sample_region(model, spec, rng)
        pos.append(p), nor.append(n), axes.append(a)
        regions += [spec.name] * len(p)
        sources += ["labelled"] * len(p)
    p, n, a = demonstrated_pose(model, specs[0])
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
