"""Import user objects from mesh files (OBJ, STL, PLY, GLB) as :class:`ObjectModel`.

- Multi-part files (an OBJ with several ``o``/``g`` groups, e.g. a V-HACD convex
  decomposition, or a GLB scene) keep their parts: each part becomes its convex hull (a
  collision part), and the object's surface is the union of the parts (one watertight solid).
- Single-part meshes are checked: an edge shared by more than two faces is a
  :class:`NonManifoldError`; holes are repaired (merge vertices, fill holes, fix winding) or a
  :class:`NotWatertightError` names the fix (``repair="convex_hull"``).
- Units: ``units="m" | "cm" | "mm"`` scales to metres; a largest extent above
  :data:`MAX_EXTENT_M` after scaling is a :class:`MeshUnitsError` suggesting ``units="mm"``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

from .model import (
    MeshFormatError,
    MeshUnitsError,
    NonManifoldError,
    NotWatertightError,
    ObjectModel,
    ZeroVolumeError,
    make_object_model,
)

UNITS: dict[str, float] = {"m": 1.0, "cm": 0.01, "mm": 0.001}
#: Largest plausible extent of a graspable object, metres.
MAX_EXTENT_M = 2.0
#: Smallest plausible extent, metres.
MIN_EXTENT_M = 0.002
FORMATS = ("obj", "stl", "ply", "glb")
#: Default density of imported objects without a given mass (kg/m^3), like GraspIt!'s default.
DEFAULT_DENSITY = 1000.0


def read_obj_parts(path: str | Path) -> list[trimesh.Trimesh]:
    """Read an OBJ file's ``o``/``g`` groups as separate meshes (vertices and faces only)."""
    vertices: list[list[float]] = []
    groups: list[list[list[int]]] = [[]]
    for line in Path(path).read_text(encoding="utf-8", errors="replace").splitlines():
        if line.startswith("v "):
            vertices.append([float(x) for x in line.split()[1:4]])
        elif line.startswith(("o ", "g ")):
            if groups[-1]:
                groups.append([])
        elif line.startswith("f "):
            idx = []
            for token in line.split()[1:]:
                k = int(token.split("/")[0])
                idx.append(k - 1 if k > 0 else len(vertices) + k)
            for j in range(1, len(idx) - 1):  # fan-triangulate polygons
                groups[-1].append([idx[0], idx[j], idx[j + 1]])
    v = np.asarray(vertices, dtype=float)
    parts = []
    for faces in groups:
        if faces:
            f = np.asarray(faces)
            used, inverse = np.unique(f, return_inverse=True)
            parts.append(trimesh.Trimesh(v[used], inverse.reshape(f.shape), process=True))
    return parts


def read_mesh_parts(path: str | Path) -> list[trimesh.Trimesh]:
    """Read a mesh file as its parts (file frame and units, no repair)."""
    path = Path(path)
    ext = path.suffix.lower().lstrip(".")
    if ext not in FORMATS:
        raise MeshFormatError(
            f"mesh {path}: format {ext!r} is not supported; expected one of {', '.join(FORMATS)}. "
            "Fix: convert it, e.g. trimesh.load(path).export('object.obj')."
        )
    if not path.is_file():
        raise MeshFormatError(f"mesh {path}: no such file")
    try:
        if ext == "obj":
            parts = read_obj_parts(path)
        else:
            loaded = trimesh.load(path, force=None)
            if isinstance(loaded, trimesh.Scene):
                parts = [g for g in loaded.dump() if isinstance(g, trimesh.Trimesh)]
            else:
                parts = [loaded]
    except (ValueError, IndexError, KeyError) as err:
        raise MeshFormatError(f"mesh {path}: cannot be read as a triangle mesh ({err})") from None
    parts = [p for p in parts if len(p.faces)]
    if not parts:
        raise MeshFormatError(f"mesh {path}: the file has no triangles")
    return parts


def non_manifold_edges(mesh: trimesh.Trimesh) -> np.ndarray:
    """Edges (k, 2) shared by more than two faces."""
    edges, counts = np.unique(mesh.edges_sorted, axis=0, return_counts=True)
    return edges[counts > 2]


def _check_units(parts, path, units) -> float:
    if units not in UNITS:
        raise ValueError(f"mesh {path}: units {units!r} unknown; expected one of {list(UNITS)}")
    scale = UNITS[units]
    lo = np.min([p.bounds[0] for p in parts], axis=0)
    hi = np.max([p.bounds[1] for p in parts], axis=0)
    extent = float((hi - lo).max()) * scale
    if extent > MAX_EXTENT_M:
        guess = "mm" if extent / 1000 <= MAX_EXTENT_M else "a smaller unit"
        raise MeshUnitsError(
            f"mesh {path}: largest extent {extent:.4g} m in units={units!r}; expected a "
            f"graspable object under {MAX_EXTENT_M} m, so the file is probably in millimetres. "
            f"Fix: import_object(path, units={guess!r})."
        )
    if extent < MIN_EXTENT_M:
        raise MeshUnitsError(
            f"mesh {path}: largest extent {extent:.3g} m in units={units!r}; expected at least "
            f"{MIN_EXTENT_M} m. Fix: pass the file's real units, e.g. units='m' for a file in "
            "metres read as millimetres."
        )
    return scale


def _check_volume(mesh: trimesh.Trimesh, path) -> float:
    tri = mesh.triangles
    volume = float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6)
    if abs(volume) <= 1e-12:
        raise ZeroVolumeError(
            f"mesh {path}: encloses volume {volume:.3g} m^3; expected a solid with "
            "positive volume. Fix: give a closed solid, not a sheet or a flat shape."
        )
    return volume


def _repair_single(mesh: trimesh.Trimesh, path, repair: str) -> trimesh.Trimesh:
    mesh = mesh.copy()
    mesh.merge_vertices()
    bad = non_manifold_edges(mesh)
    if len(bad):
        raise NonManifoldError(
            f"mesh {path}: {len(bad)} edge(s) shared by more than two faces (first: vertices "
            f"{bad[0].tolist()}); expected a 2-manifold surface. Fix: repair it in a mesh editor, "
            "or import_object(path, repair='convex_hull') to use its convex hull."
        )
    if not mesh.is_watertight and repair != "none":
        mesh.update_faces(mesh.nondegenerate_faces())
        mesh.remove_unreferenced_vertices()
        trimesh.repair.fill_holes(mesh)
    if not mesh.is_watertight:
        raise NotWatertightError(
            f"mesh {path}: surface has open edges after repair (repair={repair!r}); expected "
            "a closed surface. Fix: close it in a mesh editor, or "
            "import_object(path, repair='convex_hull')."
        )
    _check_volume(mesh, path)
    trimesh.repair.fix_normals(mesh)
    return mesh


def import_object(
    path: str | Path,
    *,
    name: str | None = None,
    units: str = "m",
    mass: float | None = None,
    density: float | None = None,
    repair: str = "fill",
    licence: str | None = None,
) -> ObjectModel:
    """Import a mesh file as an :class:`ObjectModel` in its principal-axes frame.

    Parameters
    ----------
    path : str or Path
        OBJ, STL, PLY or GLB file.
    name : str, optional
        Object name (default: the file stem).
    units : {"m", "cm", "mm"}
        Units of the file's coordinates.
    mass, density : float, optional
        kg or kg/m^3 (at most one; default density :data:`DEFAULT_DENSITY`).
    repair : {"fill", "none", "convex_hull"}
        How a single-part mesh with holes is handled: fill holes (then error if still open),
        no repair (error if open), or replace the mesh by its convex hull.
    licence : str, optional
        Licence of the file, recorded on the model.

    Raises
    ------
    MeshUnitsError, ZeroVolumeError, NonManifoldError, NotWatertightError, MeshFormatError
    """
    path = Path(path)
    name = name or path.stem
    if repair not in ("fill", "none", "convex_hull"):
        raise ValueError(f"repair={repair!r}; expected 'fill', 'none' or 'convex_hull'")
    if mass is not None and density is not None:
        raise ValueError(f"object {name}: give mass or density, not both")
    parts = read_mesh_parts(path)
    scale = _check_units(parts, path, units)
    for p in parts:
        p.apply_scale(scale)
    if len(parts) > 1 or repair == "convex_hull":
        hulls = []
        for k, p in enumerate(parts):
            if np.linalg.matrix_rank(p.vertices - p.vertices.mean(axis=0), tol=1e-9) < 3:
                raise ZeroVolumeError(
                    f"mesh {path}: part {k} is flat (its vertices span less than 3-D); expected "
                    "solid convex parts. Fix: remove the part or thicken it."
                )
            hulls.append(p.convex_hull)
        surface = hulls[0] if len(hulls) == 1 else trimesh.boolean.union(hulls, engine="manifold")
        how = f"union of {len(hulls)} convex parts" if len(hulls) > 1 else "convex hull"
    else:
        surface = _repair_single(parts[0], path, repair)
        hulls = [surface.convex_hull]
        how = "single watertight surface"
    _check_volume(surface, path)
    if mass is None and density is None:
        density = DEFAULT_DENSITY
    mass_source = (
        f"given mass {mass:g} kg" if mass is not None else f"density {density:g} kg/m^3 x volume"
    )
    return make_object_model(
        name,
        surface,
        mass=mass,
        density=density,
        mass_source=mass_source,
        source="imported",
        parts=hulls,
        path=str(path),
        licence=licence,
        description=f"imported from {path.name} ({how}, units {units})",
    )
