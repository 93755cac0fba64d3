"""Import user objects from mesh files (OBJ, STL, PLY, GLB) as :class:`ObjectModel`.

- Multi-part files (an OBJ with several ``o``/``g`` groups, e.g. a V-HACD convex
  decomposition, or a GLB scene) keep their parts: each part becomes its convex hull (a
  collision part), and the object's surface is the union of the parts (one watertight solid).
- Single-part meshes are checked: an edge shared by more than two faces is a
  :class:`NonManifoldError`; holes are repaired (merge vertices, fill holes, fix winding) or a
  :class:`NotWatertightError` names the fix (``repair="convex_hull"``).
- Collision geometry (``decompose=``): a single-part mesh whose convex hull exceeds its
  volume by more than :data:`~taskgrasp.models.objects.decompose.HULL_EXCESS_WARN` (20 %) is
  split into convex parts (``"auto"``, CoACD by default; or ``"coacd"`` / ``"vhacd"`` always);
  ``"hull"`` keeps the hull and warns (:class:`ConvexHullWarning`) when it is that far off.
  The model's ``import_info`` and description record how the parts were made.
- Units: ``units="m" | "cm" | "mm"`` scales to metres; a largest extent above
  :data:`MAX_EXTENT_M` after scaling is a :class:`MeshUnitsError` suggesting ``units="mm"``.
- Mass: ``mass`` (kg) or ``density`` (kg/m^3) must be a finite number > 0
  (:class:`MassValueError` otherwise).
"""

from __future__ import annotations

import math
import numbers
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import trimesh

from .decompose import DEFAULT_METHOD, DEFAULT_PARAMS, HULL_EXCESS_WARN, decompose, hull_excess
from .model import (
    MeshFormatError,
    MeshUnitsError,
    NonManifoldError,
    NotWatertightError,
    ObjectModel,
    ObjectModelError,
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
#: Values of ``import_object(decompose=...)``.
DECOMPOSE_CHOICES = ("auto", "coacd", "vhacd", "hull")


class MassValueError(ObjectModelError):
    """A mass or density that is not a finite number above zero."""


class ConvexHullWarning(UserWarning):
    """A concave mesh is simulated as its convex hull (fingers rest off the real surface)."""


def check_positive(value, what: str, unit: str, fix: str) -> float:
    """``value`` as a float if it is a finite real number > 0, else :class:`MassValueError`.

    Parameters
    ----------
    value : object
        The user's value (a string, bool or None is refused, never formatted as a number).
    what, unit, fix : str
        Its name (``"mass"``), unit (``"kg"``) and an example of a right value for the message.
    """
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool)
    if ok and math.isfinite(float(value)) and float(value) > 0:
        return float(value)
    raise MassValueError(
        f"{what} {value!r} ({type(value).__name__}); expected a finite number > 0 in {unit}. "
        f"Fix: {fix}"
    )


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


def check_mesh_path(path: Path, formats: tuple[str, ...], what: str = "mesh") -> None:
    """Refuse a directory, a missing file or an unsupported extension, one line each."""
    listed = ", ".join(formats)
    if path.is_dir():
        inside = sorted(f.name for f in path.iterdir() if f.suffix.lower().lstrip(".") in formats)[
            :5
        ]
        raise MeshFormatError(
            f"{what} {path}: is a directory, not a {what} file; expected a .{' / .'.join(formats)}"
            " file. Fix: give the file inside it"
            + (f" (e.g. {path / inside[0]}; found {', '.join(inside)})" if inside else "")
        )
    if not path.exists():
        raise MeshFormatError(
            f"{what} {path}: no such file; expected an existing {listed} file. Fix: check the "
            "path (relative paths start at the current folder)"
        )
    ext = path.suffix.lower().lstrip(".")
    if ext not in formats:
        raise MeshFormatError(
            f"{what} {path}: format {ext or '(no extension)'!r} is not supported; expected one "
            f"of {listed}. Fix: convert it, e.g. trimesh.load(path).export('object.obj')."
        )


def read_mesh_parts(path: str | Path) -> list[trimesh.Trimesh]:
    """Read a mesh file as its parts (file frame and units, no repair)."""
    path = Path(path)
    check_mesh_path(path, FORMATS)
    ext = path.suffix.lower().lstrip(".")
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


def _flat_part_error(path, k: int) -> ZeroVolumeError:
    return ZeroVolumeError(
        f"mesh {path}: part {k} is flat (its vertices span less than 3-D); expected "
        "solid convex parts. Fix: remove the part or thicken it."
    )


def file_part_hulls(parts: list[trimesh.Trimesh], path) -> list[trimesh.Trimesh]:
    """Each file part as its convex hull (a collision part); a flat part is an error."""
    hulls = []
    for k, p in enumerate(parts):
        if np.linalg.matrix_rank(p.vertices - p.vertices.mean(axis=0), tol=1e-9) < 3:
            raise _flat_part_error(path, k)
        hulls.append(p.convex_hull)
    return hulls


def collision_parts(
    surface: trimesh.Trimesh,
    path,
    how: str,
    params: dict | None = None,
) -> tuple[list[trimesh.Trimesh], dict]:
    """Convex collision parts of one watertight surface, and how they were made.

    Parameters
    ----------
    surface : trimesh.Trimesh
        Watertight design-frame mesh, metres.
    path : str or Path
        For messages.
    how : {"auto", "coacd", "vhacd", "hull"}
        ``auto`` decomposes when the hull excess is above :data:`HULL_EXCESS_WARN`.
    params : dict, optional
        Decomposition parameters (override the method's defaults).

    Returns
    -------
    parts : list of trimesh.Trimesh
    info : dict
        ``collision`` (method or ``hull``), ``collision_params``, ``hull_excess``.
    """
    if how not in DECOMPOSE_CHOICES:
        raise ValueError(
            f"mesh {path}: decompose={how!r}; expected one of {', '.join(DECOMPOSE_CHOICES)}"
        )
    excess = hull_excess(surface)
    method = DEFAULT_METHOD if how == "auto" and excess > HULL_EXCESS_WARN else how
    if method in ("auto", "hull"):
        if method == "hull" and excess > HULL_EXCESS_WARN:
            warnings.warn(
                f"mesh {path}: its convex hull holds {100 * excess:.0f} % more volume than the "
                f"mesh (above {100 * HULL_EXCESS_WARN:.0f} %), so fingers will rest on the hull, "
                f"off the real surface. Fix: decompose='auto' (or '{DEFAULT_METHOD}'/'vhacd')",
                ConvexHullWarning,
                stacklevel=3,
            )
        return [surface.convex_hull], {"collision": "hull", "collision_params": {},
                                       "hull_excess": excess}  # fmt: skip
    used = {**DEFAULT_PARAMS.get(method, {}), **(params or {})}
    parts = decompose(surface, method, **used)
    return parts, {"collision": method, "collision_params": used, "hull_excess": excess}


def _mass_arguments(name: str, mass, density) -> tuple[float | None, float | None, str]:
    """Checked (mass, density, mass_source); default density :data:`DEFAULT_DENSITY`."""
    if mass is not None and density is not None:
        raise MassValueError(
            f"object {name}: mass {mass!r} and density {density!r} both given; expected one. "
            "Fix: pass only mass (kg) or only density (kg/m^3)"
        )
    if mass is not None:
        mass = check_positive(mass, f"object {name}: mass", "kg", "mass=0.25 (kg)")
        return mass, None, f"given mass {mass:g} kg"
    if density is not None:
        density = check_positive(
            density, f"object {name}: density", "kg/m^3", "density=700 (kg/m^3, wood)"
        )
    else:
        density = DEFAULT_DENSITY
    return None, density, f"density {density:g} kg/m^3 x volume"


def _describe(info: dict, n_parts: int) -> str:
    kind = info["collision"]
    if kind == "file_parts":
        return f"collision: the file's {n_parts} parts (convex hulls)"
    if kind == "given":
        return f"collision: {n_parts} parts as given (URDF <collision>)"
    if kind == "hull":
        return f"collision: convex hull (hull excess {100 * info['hull_excess']:.0f} %)"
    params = ", ".join(f"{k}={v}" for k, v in sorted(info["collision_params"].items()))
    return (
        f"collision: {kind} decomposition into {n_parts} convex parts ({params}; hull excess "
        f"{100 * info['hull_excess']:.0f} %)"
    )


def import_object(
    path: str | Path,
    *,
    name: str | None = None,
    units: str = "m",
    mass: float | None = None,
    density: float | None = None,
    repair: str = "fill",
    licence: str | None = None,
    decompose: str = "auto",
    decompose_params: dict | None = None,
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
        kg or kg/m^3 (at most one, finite and > 0; default density :data:`DEFAULT_DENSITY`).
    repair : {"fill", "none", "convex_hull"}
        How a single-part mesh with holes is handled: fill holes (then error if still open),
        no repair (error if open), or replace the mesh by its convex hull.
    licence : str, optional
        Licence of the file, recorded on the model.
    decompose : {"auto", "coacd", "vhacd", "hull"}
        Collision parts of a single-part mesh: ``auto`` decomposes (CoACD) when the hull
        holds more than 20 % extra volume, ``coacd``/``vhacd`` always decompose, ``hull``
        keeps the hull (with a :class:`ConvexHullWarning` above 20 %). Multi-part files keep
        their parts whatever this says.
    decompose_params : dict, optional
        Parameters of the decomposition (see :data:`~.decompose.DEFAULT_PARAMS`).

    Returns
    -------
    ObjectModel
        With ``import_info`` = format, units, scale, collision method/params, hull excess.

    Raises
    ------
    MeshUnitsError, ZeroVolumeError, NonManifoldError, NotWatertightError, MeshFormatError,
    MassValueError
    """
    path = Path(path)
    name = name or path.stem
    if repair not in ("fill", "none", "convex_hull"):
        raise ValueError(f"repair={repair!r}; expected 'fill', 'none' or 'convex_hull'")
    if decompose not in DECOMPOSE_CHOICES:
        raise ValueError(
            f"mesh {path}: decompose={decompose!r}; expected one of {', '.join(DECOMPOSE_CHOICES)}"
        )
    mass, density, mass_source = _mass_arguments(name, mass, density)
    parts = read_mesh_parts(path)
    scale = _check_units(parts, path, units)
    for p in parts:
        p.apply_scale(scale)
    model, info = _model_from_parts(
        name, parts, path, repair=repair, how=decompose, params=decompose_params,
        mass=mass, density=density, mass_source=mass_source, licence=licence,
        origin=f"imported from {path.name} (units {units})",
    )  # fmt: skip
    info = {"format": path.suffix.lower().lstrip("."), "units": units, "scale": scale, **info}
    return replace(model, import_info=info)


def _model_from_parts(
    name: str,
    parts: list[trimesh.Trimesh],
    path,
    *,
    repair: str,
    how: str,
    params: dict | None,
    mass: float | None,
    density: float | None,
    mass_source: str,
    licence: str | None,
    origin: str,
    collision: list[trimesh.Trimesh] | None = None,
) -> tuple[ObjectModel, dict]:
    """Surface, collision parts and model from design-frame parts (metres).

    ``collision`` (design frame), when given, are the collision parts as they are (a URDF's
    ``<collision>``); else they follow :func:`collision_parts` / the file's parts.
    """
    if len(parts) > 1 or repair == "convex_hull":
        hulls = file_part_hulls(parts, path)
        surface = hulls[0] if len(hulls) == 1 else trimesh.boolean.union(hulls, engine="manifold")
        shape = f"union of {len(hulls)} convex parts" if len(hulls) > 1 else "convex hull"
        info = {"collision": "file_parts" if len(hulls) > 1 else "hull", "collision_params": {},
                "hull_excess": hull_excess(surface)}  # fmt: skip
    else:
        surface = _repair_single(parts[0], path, repair)
        shape = "single watertight surface"
        hulls, info = (None, None) if collision else collision_parts(surface, path, how, params)
    _check_volume(surface, path)
    if collision:
        hulls = collision
        info = {"collision": "given", "collision_params": {}, "hull_excess": hull_excess(surface)}
    model = make_object_model(
        name,
        surface,
        mass=mass,
        density=density,
        mass_source=mass_source,
        source="imported",
        parts=hulls,
        path=str(path),
        licence=licence,
        description=f"{origin}: {shape}; {_describe(info, len(hulls))}",
    )
    return model, info
