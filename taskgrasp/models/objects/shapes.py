"""Mesh building blocks of the library objects (design frame, metres; trimesh + manifold3d).

Cylinders, boxes, ellipsoids, convex hulls, solids and shells of revolution, tubes along a
polyline and their unions; the solids that come with convex parts return ``(mesh, parts)``.
:mod:`.library` builds every built-in object from these.
"""

from __future__ import annotations

import numpy as np
import trimesh
from trimesh.transformations import rotation_matrix, translation_matrix

__all__ = [
    "AXIS_ROT",
    "Box",
    "arc",
    "at",
    "bounds",
    "box",
    "cylinder",
    "ellipsoid",
    "hull",
    "revolve",
    "revolved_shell",
    "tube",
    "union",
]

#: An axis-aligned box ``((xmin, ymin, zmin), (xmax, ymax, zmax))`` (m).
Box = tuple[tuple[float, float, float], tuple[float, float, float]]


def at(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> np.ndarray:
    return translation_matrix((x, y, z))


AXIS_ROT = {
    "x": rotation_matrix(np.pi / 2, (0, 1, 0)),
    "y": rotation_matrix(-np.pi / 2, (1, 0, 0)),
    "z": np.eye(4),
}


def cylinder(r, length, axis="z", centre=(0, 0, 0), sections=48) -> trimesh.Trimesh:
    return trimesh.creation.cylinder(
        radius=r, height=length, sections=sections, transform=at(*centre) @ AXIS_ROT[axis]
    )


def box(extents, centre=(0, 0, 0)) -> trimesh.Trimesh:
    return trimesh.creation.box(extents=extents, transform=at(*centre))


def ellipsoid(radii, centre=(0, 0, 0), subdivisions=3) -> trimesh.Trimesh:
    m = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    m.apply_scale(radii)
    m.apply_translation(centre)
    return m


def hull(points) -> trimesh.Trimesh:
    return trimesh.Trimesh(np.asarray(points, dtype=float)).convex_hull


def union(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    if len(meshes) == 1:
        return meshes[0]
    return trimesh.boolean.union(meshes, engine="manifold")


def revolve(profile, sections=64) -> trimesh.Trimesh:
    """Solid of revolution about z of a closed (r, z) profile starting and ending on the axis."""
    m = trimesh.creation.revolve(np.asarray(profile, dtype=float), sections=sections)
    if m.volume < 0:
        m.invert()
    return m


def revolved_shell(outer, inner, sections=64, part_sections=16):
    """A wall of revolution between an outer and an inner (r, z) polyline, both from the axis.

    Returns the solid and its convex parts (hulls of wedge slices of each wall segment).
    """
    outer, inner = np.asarray(outer, float), np.asarray(inner, float)
    profile = np.vstack([outer, inner[::-1]])
    mesh = revolve(profile, sections)
    parts = []
    angles = np.linspace(0, 2 * np.pi, part_sections + 1)
    for j in range(len(outer) - 1):
        ring = np.vstack([outer[j : j + 2], inner[j : j + 2]])
        for a0, a1 in zip(angles[:-1], angles[1:], strict=True):
            pts = [(r * np.cos(a), r * np.sin(a), z) for a in (a0, a1) for r, z in ring]
            parts.append(hull(pts))
    return mesh, parts


def tube(centreline, radii, binormal, sections=24, rings_per_part=3):
    """A closed tube along a planar polyline (n, 3) with radius (n,), capped at both ends."""
    c = np.asarray(centreline, float)
    r = np.broadcast_to(np.asarray(radii, float), (len(c),))
    b = np.asarray(binormal, float) / np.linalg.norm(binormal)
    t = np.gradient(c, axis=0)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    n = np.cross(b, t)
    theta = np.linspace(0, 2 * np.pi, sections, endpoint=False)
    rings = c[:, None, :] + r[:, None, None] * (
        np.cos(theta)[None, :, None] * n[:, None, :] + np.sin(theta)[None, :, None] * b
    )
    verts = np.vstack([rings.reshape(-1, 3), c[0], c[-1]])
    faces = []
    m = sections
    for i in range(len(c) - 1):
        for k in range(m):
            a, bb = i * m + k, i * m + (k + 1) % m
            cc, d = a + m, bb + m
            faces += [(a, bb, d), (a, d, cc)]
    s0, s1 = len(verts) - 2, len(verts) - 1
    last = (len(c) - 1) * m
    for k in range(m):
        faces.append((s0, (k + 1) % m, k))
        faces.append((s1, last + k, last + (k + 1) % m))
    mesh = trimesh.Trimesh(verts, np.array(faces), process=True)
    if mesh.volume < 0:
        mesh.invert()
    parts = [
        hull(rings[i : i + rings_per_part + 1].reshape(-1, 3))
        for i in range(0, len(c) - 1, rings_per_part)
    ]
    return mesh, parts


def arc(radius, a0, a1, n, centre=(0, 0, 0), plane="xz"):
    a = np.linspace(a0, a1, n)
    pts = np.zeros((n, 3))
    i, j = {"xz": (0, 2), "xy": (0, 1), "yz": (1, 2)}[plane]
    pts[:, i] = radius * np.cos(a)
    pts[:, j] = radius * np.sin(a)
    return pts + np.asarray(centre)


def bounds(mesh: trimesh.Trimesh, pad: float = 1e-3) -> Box:
    lo, hi = mesh.bounds
    return tuple(lo - pad), tuple(hi + pad)
