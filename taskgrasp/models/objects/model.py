"""The object model: a watertight mesh in its principal-axes frame with its mass properties.

Frames
------
- *design frame*: the frame a mesh was built (procedural objects) or stored (imported files) in.
- *object frame*: origin at the centre of mass, axes along the principal axes of inertia,
  ordered by increasing principal moment (``x`` carries the smallest moment, which is the long
  axis of an elongated object). Wrenches, contacts and thumb labels use this frame.

``T_design_object`` maps object-frame coordinates to design-frame coordinates
(``p_design = T_design_object @ p_object``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh

#: Relative size of off-diagonal inertia terms below which the design axes are taken as principal.
_DIAGONAL_RTOL = 1e-9


class ObjectModelError(ValueError):
    """An object mesh cannot become an object model (bad units, no volume, broken surface)."""


class MeshUnitsError(ObjectModelError):
    """The mesh's size is implausible in the declared units (e.g. a mesh in millimetres)."""


class ZeroVolumeError(ObjectModelError):
    """The mesh encloses no volume (flat, degenerate, or an open sheet)."""


class NonManifoldError(ObjectModelError):
    """An edge is shared by more than two faces, so the surface has no inside/outside."""


class NotWatertightError(ObjectModelError):
    """The surface has holes that repair could not close."""


class MeshFormatError(ObjectModelError):
    """The file cannot be read as a triangle mesh."""


def mass_properties(
    vertices: np.ndarray, faces: np.ndarray, mass: float
) -> tuple[float, np.ndarray, np.ndarray]:
    """Volume, centre of mass and inertia at the COM of a closed triangle mesh of given mass.

    Sums signed tetrahedra (origin, a, b, c) over the faces (divergence theorem); uniform density
    ``mass / volume``. Independent of trimesh's implementation, so the two can check each other.

    Parameters
    ----------
    vertices : (n, 3) float array, metres
    faces : (m, 3) int array, counter-clockwise seen from outside
    mass : float, kg

    Returns
    -------
    volume : float, m^3 (positive for outward-wound faces)
    com : (3,) float array, metres, in the vertices' frame
    inertia : (3, 3) float array, kg m^2, about the COM, axes of the vertices' frame
    """
    v = np.asarray(vertices, dtype=float)
    tri = v[np.asarray(faces)]  # (m, 3, 3)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    det = np.einsum("ij,ij->i", a, np.cross(b, c))  # 6 x signed tetra volume
    volume = det.sum() / 6.0
    if not np.isfinite(volume) or abs(volume) < 1e-15:
        raise ZeroVolumeError(
            f"mesh with {len(tri)} faces encloses volume {volume:.3g} m^3; expected a closed "
            "solid with positive volume. Fix: give a closed surface (not a sheet or a flat shape)."
        )
    s = a + b + c
    com = (det[:, None] * s).sum(axis=0) / 24.0 / volume
    # second moment of each tetra about the origin: V/20 (a a^T + b b^T + c c^T + s s^T)
    outer = (
        np.einsum("ni,nj->nij", a, a)
        + np.einsum("ni,nj->nij", b, b)
        + np.einsum("ni,nj->nij", c, c)
        + np.einsum("ni,nj->nij", s, s)
    )
    second = (det[:, None, None] / 6.0 / 20.0 * outer).sum(axis=0)
    density = mass / volume
    second_com = density * (second - volume * np.outer(com, com))
    inertia = np.trace(second_com) * np.eye(3) - second_com
    return float(volume), com, 0.5 * (inertia + inertia.T)


def principal_frame(mesh: trimesh.Trimesh, mass: float) -> np.ndarray:
    """``T_design_object``: COM origin, principal axes ordered by increasing moment.

    Where the design frame is already principal (off-diagonals below 1e-9 of the trace) the
    rotation is an axis permutation (ties keep design order), so symmetric objects keep their
    design axes. Otherwise the eigenvectors of the inertia, each signed so its largest design
    component is positive, the third flipped if needed for a right-handed frame.

    Returns
    -------
    (4, 4) float array
    """
    _, com, inertia = mass_properties(mesh.vertices, mesh.faces, mass)
    scale = np.trace(inertia)
    off = inertia - np.diag(np.diag(inertia))
    if np.abs(off).max() <= _DIAGONAL_RTOL * scale:
        order = np.argsort(np.round(np.diag(inertia) / scale, 9), kind="stable")
        rot = np.eye(3)[:, order]
    else:
        _, rot = np.linalg.eigh(inertia)  # ascending moments
        for k in range(3):
            if rot[np.argmax(np.abs(rot[:, k])), k] < 0:
                rot[:, k] *= -1
    if np.linalg.det(rot) < 0:
        rot[:, 2] *= -1
    transform = np.eye(4)
    transform[:3, :3] = rot
    transform[:3, 3] = com
    return transform


@dataclass(frozen=True, eq=False)
class ObjectModel:
    """A rigid object: mesh and convex parts in the object frame, mass properties, provenance.

    Attributes
    ----------
    name : str
    mesh : trimesh.Trimesh
        Watertight surface in the object frame (COM at the origin, principal axes), metres.
    mass : float
        kg.
    inertia : (3, 3) float array
        kg m^2 about the COM in the object frame (diagonal up to round-off).
    characteristic_length : float
        Largest COM-to-surface distance (m), the default torque scale of the wrench space.
    dimensions : (3,) float array
        Extents of the object-frame bounding box (m), along object x, y, z.
    source : str
        ``procedural`` (built by taskgrasp) or ``imported`` (read from a file).
    mass_source : str
        Where the mass comes from (a published value, or ``density x volume`` with the density).
    parts : tuple of trimesh.Trimesh
        Convex parts in the object frame (a convex decomposition for collision shapes).
    T_design_object : (4, 4) float array
        Object frame in the design/file frame.
    density : float
        kg/m^3, ``mass / volume``.
    path : str or None
        File the mesh came from (imported objects).
    licence : str or None
        Licence of an imported mesh.
    description : str
        Design dimensions in words (procedural objects).
    design_mesh : trimesh.Trimesh
        The mesh in the design frame.
    regions : dict
        Named design-frame boxes ``name -> ((xmin, ymin, zmin), (xmax, ymax, zmax))`` of the
        object's parts (handle, body, ...), used to define thumb-label regions.
    mesh_digest : str or None
        ``sha256:<hex>`` of the mesh file's bytes (imported objects).
    dataset_ref : str or None
        ``name@version`` of the stored object this model was loaded from (imported objects).
    import_info : dict
        How an imported object was read (JSON-able): ``format``, ``units``, ``scale``,
        ``collision`` (``file_parts`` | ``coacd`` | ``vhacd`` | ``hull``), ``collision_params``,
        ``hull_excess``; empty for library objects.
    """

    name: str
    mesh: trimesh.Trimesh
    mass: float
    inertia: np.ndarray
    characteristic_length: float
    dimensions: np.ndarray
    source: str
    mass_source: str
    parts: tuple[trimesh.Trimesh, ...]
    T_design_object: np.ndarray
    density: float
    path: str | None = None
    licence: str | None = None
    description: str = ""
    design_mesh: trimesh.Trimesh | None = field(default=None, repr=False)
    regions: dict = field(default_factory=dict, repr=False)
    mesh_digest: str | None = None
    dataset_ref: str | None = None
    import_info: dict = field(default_factory=dict, repr=False)

    @property
    def volume(self) -> float:
        """Enclosed volume, m^3."""
        return float(self.mesh.volume)

    @property
    def com(self) -> np.ndarray:
        """Centre of mass in the object frame: the origin, (3,)."""
        return np.zeros(3)

    def to_design(self, points: np.ndarray) -> np.ndarray:
        """Object-frame points (n, 3) -> design-frame points (n, 3)."""
        t = self.T_design_object
        return np.asarray(points) @ t[:3, :3].T + t[:3, 3]

    def to_object(self, points: np.ndarray) -> np.ndarray:
        """Design-frame points (n, 3) -> object-frame points (n, 3)."""
        t = self.T_design_object
        return (np.asarray(points) - t[:3, 3]) @ t[:3, :3]

    def export_obj(self, path: str | Path) -> Path:
        """Write the object-frame mesh as OBJ (for ``pybullet.createCollisionShape``)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        self.mesh.export(path, file_type="obj")
        return path

    def export_parts_obj(self, path: str | Path) -> Path:
        """Write the convex parts as one OBJ with an ``o part_N`` group per part.

        pybullet's ``createCollisionShape(GEOM_MESH, fileName=...)`` makes a compound of
        convex hulls from such a file (one hull per group).
        """
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        lines, offset = [], 1
        for k, part in enumerate(self.parts):
            lines.append(f"o part_{k}")
            lines.extend(f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in part.vertices)
            lines.extend(f"f {a + offset} {b + offset} {c + offset}" for a, b, c in part.faces)
            offset += len(part.vertices)
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
        return path


def make_object_model(
    name: str,
    design_mesh: trimesh.Trimesh,
    *,
    mass: float | None = None,
    density: float | None = None,
    mass_source: str,
    source: str,
    parts: list[trimesh.Trimesh] | None = None,
    path: str | None = None,
    licence: str | None = None,
    description: str = "",
    regions: dict | None = None,
) -> ObjectModel:
    """Build an :class:`ObjectModel` from a watertight design-frame mesh.

    Exactly one of ``mass`` (kg) and ``density`` (kg/m^3) is given. ``parts`` (design frame)
    default to the mesh's convex hull.
    """
    if (mass is None) == (density is None):
        raise ValueError(f"object {name}: give exactly one of mass and density")
    if not design_mesh.is_watertight:
        raise NotWatertightError(
            f"object {name}: mesh is not watertight; expected a closed surface. Fix: repair it "
            "(taskgrasp.models.objects.mesh_import.import_object repairs or explains)."
        )
    volume, _, _ = mass_properties(design_mesh.vertices, design_mesh.faces, 1.0)
    if volume < 0:
        design_mesh = design_mesh.copy()
        design_mesh.invert()
        volume = -volume
    if mass is None:
        mass = density * volume
    transform = principal_frame(design_mesh, mass)
    inverse = np.linalg.inv(transform)
    mesh = design_mesh.copy()
    mesh.apply_transform(inverse)
    _, _, inertia = mass_properties(mesh.vertices, mesh.faces, mass)
    hulls = parts if parts else [design_mesh.convex_hull]
    obj_parts = []
    for part in hulls:
        p = part.copy()
        p.apply_transform(inverse)
        obj_parts.append(p)
    char_length = float(np.linalg.norm(mesh.vertices, axis=1).max())
    return ObjectModel(
        name=name,
        mesh=mesh,
        mass=float(mass),
        inertia=inertia,
        characteristic_length=char_length,
        dimensions=mesh.extents.copy(),
        source=source,
        mass_source=mass_source,
        parts=tuple(obj_parts),
        T_design_object=transform,
        density=float(mass / volume),
        path=path,
        licence=licence,
        description=description,
        design_mesh=design_mesh,
        regions=dict(regions or {}),
    )
