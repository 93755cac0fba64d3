"""Import a one-body URDF (a graspable object) as an :class:`ObjectModel`.

What is read (``xml.etree``; joints are ignored, an object is one rigid body):

- **The link.** The link that has geometry (``<visual>`` or ``<collision>``). A URDF with
  several such links is refused unless ``link=`` names one: merging bodies joined by joints
  would invent a rigid object the file does not describe.
- **Surface** from the ``<visual>`` elements (or the ``<collision>`` ones when there is no
  visual), each ``<origin xyz rpy>`` applied: ``<mesh filename scale>`` (OBJ/STL/PLY/GLB;
  ``scale`` may differ per axis), ``<box size>``, ``<cylinder radius length>`` (axis z),
  ``<sphere radius>``. Several elements are unioned. The design frame is the link frame.
- **Collision parts** from the ``<collision>`` elements: every part of every collision mesh
  file as its convex hull (as pybullet makes them), primitives as they are. A single-part
  collision mesh whose hull is more than 20 % too large follows ``decompose=`` like
  :func:`~taskgrasp.models.objects.mesh_import.import_object`. Without ``<collision>`` the
  parts come from the surface the same way.
- **Mass and inertia.** The ``<inertial><mass>`` is the model's mass (``mass_source`` says
  ``URDF <inertial>``) unless ``mass=``/``density=`` is passed. The inertia is always the
  mesh's at that mass (uniform density, principal frame as for every object), because the
  planner's frame and the wrench space follow the mesh; the URDF's ``<inertia>`` (rotated by
  its ``<origin rpy>`` into the link frame) is compared with it and an
  :class:`InertiaMismatchWarning` names the relative difference when it is above
  ``inertia_rtol`` (25 %), as well as a COM offset above 5 mm. Both are kept in
  ``import_info`` (``urdf_inertia``, ``urdf_com``, ``inertia_difference``).
- **Mesh paths** are relative to the URDF. ``package://pkg/rest`` is looked up as ``rest`` and
  ``pkg/rest`` beside the URDF and in its parent folders (ROS packages keep ``urdf/`` next to
  ``meshes/``); the error lists where it looked. ``file://`` is stripped.
"""

from __future__ import annotations

import warnings
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

from .mesh_import import (
    FORMATS,
    _check_units,
    _mass_arguments,
    _model_from_parts,
    _repair_single,
    check_mesh_path,
    check_positive,
    collision_parts,
    file_part_hulls,
    read_mesh_parts,
)
from .model import ObjectModel, ObjectModelError

#: Relative (Frobenius) difference of URDF and mesh inertia above which a warning is given.
INERTIA_RTOL = 0.25
#: COM offset (m) between the URDF's ``<inertial><origin>`` and the mesh above which it warns.
COM_TOL_M = 0.005


class UrdfError(ObjectModelError):
    """The URDF cannot be read as one rigid object (bad XML, no link, missing mesh)."""


class InertiaMismatchWarning(UserWarning):
    """The URDF's ``<inertial>`` disagrees with the mesh's mass distribution."""


def _floats(text: str | None, n: int, default: tuple, where: str) -> np.ndarray:
    if text is None:
        return np.asarray(default, dtype=float)
    try:
        values = [float(v) for v in text.split()]
    except ValueError:
        values = []
    if len(values) != n:
        raise UrdfError(f"{where}: {text!r}; expected {n} numbers separated by spaces")
    return np.asarray(values)


def origin_transform(element: ET.Element | None, where: str) -> np.ndarray:
    """The 4x4 pose of an ``<origin xyz rpy>`` (fixed-axis roll, pitch, yaw as URDF says)."""
    transform = np.eye(4)
    if element is None:
        return transform
    xyz = _floats(element.get("xyz"), 3, (0, 0, 0), f"{where} <origin xyz>")
    rpy = _floats(element.get("rpy"), 3, (0, 0, 0), f"{where} <origin rpy>")
    transform[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()
    transform[:3, 3] = xyz
    return transform


def resolve_mesh_filename(filename: str, urdf: Path) -> Path:
    """The mesh file a URDF ``filename`` points at (relative to the URDF; ``package://``)."""
    folder = urdf.parent
    if filename.startswith("file://"):
        filename = filename[len("file://") :]
    if not filename.startswith("package://"):
        path = Path(filename)
        return path if path.is_absolute() else folder / path
    package, _, rest = filename[len("package://") :].partition("/")
    candidates = []
    for base in [folder, *list(folder.parents)[:3]]:
        candidates += [base / rest, base / package / rest]
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    raise UrdfError(
        f"URDF {urdf}: mesh {filename!r} not found; looked for {rest!r} and "
        f"{package + '/' + rest!r} beside the URDF and up to 3 folders above it (ROS package "
        f"paths are not searched). Fix: put the file there, or write filename= relative to the "
        "URDF"
    )


def _mesh_parts(geometry: ET.Element, urdf: Path, where: str) -> tuple[list, dict]:
    """Parts (link-frame before the origin, metres) of one ``<geometry>`` and what it was."""
    mesh = geometry.find("mesh")
    if mesh is not None:
        filename = mesh.get("filename")
        if not filename:
            raise UrdfError(f'{where} <mesh> has no filename; expected filename="meshes/x.obj"')
        path = resolve_mesh_filename(filename, urdf)
        check_mesh_path(path, FORMATS)
        scale = _floats(mesh.get("scale"), 3, (1, 1, 1), f"{where} <mesh scale>")
        if not np.all(scale > 0):
            raise UrdfError(f"{where} <mesh scale> {scale.tolist()}; expected 3 numbers > 0")
        parts = read_mesh_parts(path)
        for p in parts:
            p.apply_transform(np.diag([*scale, 1.0]))
        return parts, {"kind": "mesh", "file": str(path), "filename": filename,
                       "scale": scale.tolist()}  # fmt: skip
    box, cylinder, sphere = (geometry.find(t) for t in ("box", "cylinder", "sphere"))
    if box is not None:
        size = _floats(box.get("size"), 3, (), f"{where} <box size>")
        return [trimesh.creation.box(extents=size)], {"kind": "box", "size": size.tolist()}
    if cylinder is not None:
        r = check_positive(_number(cylinder, "radius", where), f"{where} radius", "m", "0.02")
        h = check_positive(_number(cylinder, "length", where), f"{where} length", "m", "0.1")
        shape = trimesh.creation.cylinder(radius=r, height=h, sections=48)
        return [shape], {"kind": "cylinder", "radius": r, "length": h}
    if sphere is not None:
        r = check_positive(_number(sphere, "radius", where), f"{where} radius", "m", "0.02")
        return [trimesh.creation.icosphere(subdivisions=3, radius=r)], {"kind": "sphere",
                                                                      "radius": r}  # fmt: skip
    raise UrdfError(f"{where} <geometry> has no mesh, box, cylinder or sphere")


def _number(element: ET.Element, key: str, where: str) -> float:
    try:
        return float(element.get(key, "nan"))
    except ValueError:
        raise UrdfError(f"{where} {key}={element.get(key)!r}; expected a number") from None


def _elements(link: ET.Element, tag: str, urdf: Path) -> list[tuple[list, dict]]:
    """Each ``<tag>`` element of the link: its parts in the link frame and a description."""
    out = []
    for k, element in enumerate(link.findall(tag)):
        where = f"URDF {urdf}: link {link.get('name')!r} <{tag}> {k}"
        geometry = element.find("geometry")
        if geometry is None:
            raise UrdfError(f"{where} has no <geometry>")
        parts, what = _mesh_parts(geometry, urdf, where)
        transform = origin_transform(element.find("origin"), where)
        for p in parts:
            p.apply_transform(transform)
        out.append((parts, what))
    return out


def _select_link(root: ET.Element, urdf: Path, link: str | None) -> ET.Element:
    links = root.findall("link")
    if link is not None:
        found = [lk for lk in links if lk.get("name") == link]
        if not found:
            names = ", ".join(repr(lk.get("name")) for lk in links)
            raise UrdfError(f"URDF {urdf}: no link {link!r}; links: {names}")
        return found[0]
    shaped = [lk for lk in links if lk.find("visual") is not None or lk.find("collision")
              is not None]  # fmt: skip
    if len(shaped) == 1:
        return shaped[0]
    if not shaped:
        raise UrdfError(
            f"URDF {urdf}: no <link> has a <visual> or <collision> geometry; expected one link "
            "with the object's mesh"
        )
    names = ", ".join(repr(lk.get("name")) for lk in shaped)
    raise UrdfError(
        f"URDF {urdf}: {len(shaped)} links have geometry ({names}); expected one rigid object. "
        f"Fix: import_urdf(path, link={shaped[0].get('name')!r}) to take one link"
    )


def read_inertial(link: ET.Element, urdf: Path) -> dict | None:
    """The link's ``<inertial>``: mass (kg), COM (3,) and inertia (3, 3) in the link frame."""
    inertial = link.find("inertial")
    if inertial is None:
        return None
    where = f"URDF {urdf}: link {link.get('name')!r} <inertial>"
    mass_el = inertial.find("mass")
    if mass_el is None:
        raise UrdfError(f"{where} has no <mass value=...>; expected the mass in kg")
    raw = mass_el.get("value")
    try:
        value = float(raw)
    except (TypeError, ValueError):
        value = raw
    mass = check_positive(value, f"{where} <mass value>", "kg", 'write <mass value="0.3"/>')
    frame = origin_transform(inertial.find("origin"), where)
    result = {"mass": mass, "com": frame[:3, 3].copy(), "inertia": None}
    inertia_el = inertial.find("inertia")
    if inertia_el is not None:
        keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
        v = dict(zip(keys, (_number(inertia_el, k, where) for k in keys), strict=True))
        local = np.array(
            [
                [v["ixx"], v["ixy"], v["ixz"]],
                [v["ixy"], v["iyy"], v["iyz"]],
                [v["ixz"], v["iyz"], v["izz"]],
            ]
        )
        rot = frame[:3, :3]
        result["inertia"] = rot @ local @ rot.T
    return result


def _surface_parts(elements, urdf: Path, repair: str) -> list[trimesh.Trimesh]:
    """One watertight design-frame surface per element, or the raw parts of a single element."""
    if len(elements) == 1:
        return elements[0][0]
    solids = []
    for parts, _ in elements:
        if len(parts) == 1:
            solids.append(_repair_single(parts[0], urdf, repair))
        else:
            solids.append(trimesh.boolean.union(file_part_hulls(parts, urdf), engine="manifold"))
    return [trimesh.boolean.union(solids, engine="manifold")]


def _collision_from_elements(elements, urdf: Path, how: str, params) -> tuple[list, list[dict]]:
    """Convex collision parts (link frame) of the ``<collision>`` elements."""
    parts, notes = [], []
    for element_parts, what in elements:
        if len(element_parts) == 1 and what["kind"] == "mesh":
            solid = _repair_single(element_parts[0], urdf, "fill")
            pieces, info = collision_parts(solid, urdf, how, params)
            notes.append({**what, "collision": info["collision"]})
        else:
            pieces = file_part_hulls(element_parts, urdf)
            notes.append({**what, "collision": "file_parts"})
        parts += pieces
    return parts, notes


def import_urdf(
    path: str | Path,
    *,
    name: str | None = None,
    link: str | None = None,
    mass: float | None = None,
    density: float | None = None,
    repair: str = "fill",
    licence: str | None = None,
    decompose: str = "auto",
    decompose_params: dict | None = None,
    inertia_rtol: float = INERTIA_RTOL,
) -> ObjectModel:
    """Import the object of a one-body URDF (see the module docstring for what is read).

    Parameters
    ----------
    path : str or Path
        The ``.urdf`` file.
    name : str, optional
        Object name (default: the ``<robot name>``, else the file stem).
    link : str, optional
        The link to take when several have geometry.
    mass, density : float, optional
        Override the URDF's ``<inertial><mass>`` (finite, > 0); without either and without an
        ``<inertial>`` the default density is used.
    repair, licence, decompose, decompose_params
        As in :func:`~taskgrasp.models.objects.mesh_import.import_object`.
    inertia_rtol : float
        Relative inertia difference (Frobenius norm) above which an
        :class:`InertiaMismatchWarning` is given.

    Returns
    -------
    ObjectModel
        Design frame = the link frame (metres); ``import_info["format"] == "urdf"``.
    """
    urdf = Path(path)
    check_mesh_path(urdf, ("urdf",), what="URDF")
    try:
        root = ET.parse(urdf).getroot()
    except ET.ParseError as err:
        raise UrdfError(
            f"URDF {urdf}: not valid XML ({err}); expected a <robot> document"
        ) from None
    if root.tag != "robot":
        raise UrdfError(f"URDF {urdf}: root element is <{root.tag}>; expected <robot>")
    name = name or root.get("name") or urdf.stem
    chosen = _select_link(root, urdf, link)
    visuals = _elements(chosen, "visual", urdf)
    collisions = _elements(chosen, "collision", urdf)
    inertial = read_inertial(chosen, urdf)
    if mass is None and density is None and inertial is not None:
        mass_, density_, mass_source = (
            inertial["mass"],
            None,
            (f"URDF <inertial> mass {inertial['mass']:g} kg ({urdf.name})"),
        )
    else:
        mass_, density_, mass_source = _mass_arguments(name, mass, density)
    surface_parts = _surface_parts(visuals or collisions, urdf, repair)
    _check_units(surface_parts, urdf, "m")
    given, notes = (
        _collision_from_elements(collisions, urdf, decompose, decompose_params)
        if collisions and visuals
        else (None, [])
    )
    model, info = _model_from_parts(
        name, surface_parts, urdf, repair=repair, how=decompose, params=decompose_params,
        mass=mass_, density=density_, mass_source=mass_source, licence=licence,
        origin=f"imported from URDF {urdf.name}, link {chosen.get('name')!r}", collision=given,
    )  # fmt: skip
    described = [w for _, w in visuals or collisions]
    info = {
        "format": "urdf",
        "units": "m",
        "scale": 1.0,
        "link": chosen.get("name"),
        "visual": described,
        "collision_elements": notes,
        **info,
    }
    if inertial is not None:
        info.update(_compare_inertial(model, inertial, urdf, inertia_rtol))
    return replace(model, import_info=info)


def _compare_inertial(model: ObjectModel, inertial: dict, urdf: Path, rtol: float) -> dict:
    """URDF vs mesh inertia (link frame, at the model's mass); warn past ``rtol`` / 5 mm."""
    rot = model.T_design_object[:3, :3]
    mesh_inertia = rot @ model.inertia @ rot.T  # about the COM, link-frame axes
    mesh_com = model.T_design_object[:3, 3]
    offset = float(np.linalg.norm(inertial["com"] - mesh_com))
    out = {"urdf_mass": inertial["mass"], "urdf_com": inertial["com"].tolist(),
           "com_offset_m": offset, "urdf_inertia": None, "inertia_difference": None}  # fmt: skip
    problems = []
    if inertial["inertia"] is not None:
        urdf_inertia = inertial["inertia"] * (model.mass / inertial["mass"])
        diff = float(np.linalg.norm(urdf_inertia - mesh_inertia) / np.linalg.norm(mesh_inertia))
        out.update(urdf_inertia=inertial["inertia"].tolist(), inertia_difference=diff)
        if diff > rtol:
            problems.append(
                f"its <inertia> differs from the mesh's by {100 * diff:.0f} % (above "
                f"{100 * rtol:.0f} %; mesh diagonal "
                f"{np.diag(mesh_inertia).round(8).tolist()} kg m^2)"
            )
    if offset > COM_TOL_M:
        problems.append(
            f"its <inertial><origin> is {1000 * offset:.1f} mm from the mesh's centre of mass"
        )
    if problems:
        warnings.warn(
            f"URDF {urdf}: {'; '.join(problems)}. taskgrasp uses the URDF mass with the mesh's "
            "uniform-density inertia and COM. Fix: correct the <inertial>, or ignore this if "
            "the object's density is not uniform",
            InertiaMismatchWarning,
            stacklevel=3,
        )
    return out
