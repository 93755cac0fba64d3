"""Headless grasp renders: a matplotlib PNG figure and an interactive GLB / HTML 3-D scene.

Both draw the same geometry: the object's surface mesh (object frame), the hand's collision
primitives at the grasp posture (:meth:`HandModel.shape_poses`, composed with the wrist pose),
and the contacts (points, with their inward normals as short arrows). No pybullet needed.

matplotlib draws every triangle as a polygon, so an object mesh over :data:`MAX_PLOT_FACES` faces
is decimated for the figure (:func:`display_mesh`: quadric edge collapse with the
``fast_simplification`` package, MIT) to that budget; it keeps the silhouette (bounding box and
area within a few per cent, see the tests) where drawing every k-th face gave a speckled,
see-through cloud. ``parts=True`` draws the object's collision parts (``obj.parts``, the convex
decomposition the simulation uses) in distinct translucent colours instead of its surface.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

__all__ = [
    "MAX_PLOT_FACES",
    "display_mesh",
    "grasp_scene",
    "hand_meshes",
    "part_colours",
    "plot_grasp",
    "write_grasp_glb",
    "write_grasp_html",
]

#: Face budget of an object mesh in a matplotlib figure.
MAX_PLOT_FACES = 6000

_HAND_RGBA = (70, 110, 190, 255)
_PALM_RGBA = (40, 60, 110, 255)
_OBJECT_RGBA = (200, 190, 170, 255)
_CONTACT_RGBA = (220, 30, 30, 255)


def _primitive_mesh(shape) -> trimesh.Trimesh:
    if shape.kind == "capsule":
        r, length = shape.size
        return trimesh.creation.capsule(height=float(length), radius=float(r), count=[10, 10])
    if shape.kind == "cylinder":
        r, length = shape.size
        return trimesh.creation.cylinder(radius=float(r), height=float(length), sections=16)
    if shape.kind == "box":
        return trimesh.creation.box(extents=[float(v) for v in shape.size])
    if shape.kind == "sphere":
        return trimesh.creation.icosphere(subdivisions=1, radius=float(shape.size[0]))
    raise ValueError(f"unknown shape kind {shape.kind!r}; expected capsule, cylinder, box, sphere")


def display_mesh(mesh: trimesh.Trimesh, max_faces: int = MAX_PLOT_FACES) -> trimesh.Trimesh:
    """``mesh`` itself when it has at most ``max_faces`` faces, else a decimated copy.

    Quadric edge-collapse decimation (``fast_simplification.simplify``, MIT, aggressiveness 3)
    to ``max_faces`` faces; for drawing only (the simulation always uses the full mesh and the
    parts). A mesh whose collapses stop early keeps more faces than the budget.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    max_faces : int
        Face budget (>= 4).

    Returns
    -------
    trimesh.Trimesh
        Same frame and units, at most about ``max_faces`` faces.
    """
    if max_faces < 4:
        raise ValueError(f"max_faces={max_faces}; expected a face budget of at least 4")
    if len(mesh.faces) <= max_faces:
        return mesh
    import fast_simplification

    points, faces = fast_simplification.simplify(
        np.asarray(mesh.vertices, dtype=np.float64),
        np.asarray(mesh.faces, dtype=np.int32),
        target_count=int(max_faces),
        agg=3.0,  # 7 (the default) lost 7-16 % of the area of thin-walled scans at 1/3 faces
    )
    return trimesh.Trimesh(points, faces, process=False)


def part_colours(n: int, alpha: float = 0.35) -> np.ndarray:
    """``n`` distinct RGBA colours (matplotlib's tab20 cycle), floats in [0, 1], (n, 4)."""
    from matplotlib import colormaps

    cmap = colormaps["tab20"]
    rgba = np.array([cmap(k % cmap.N) for k in range(n)], dtype=float).reshape(-1, 4)
    rgba[:, 3] = alpha
    return rgba


def hand_meshes(hand, q, T_object_wrist) -> list:
    """``[(link name, trimesh.Trimesh in the object frame), ...]`` of the hand's primitives."""
    T = np.asarray(T_object_wrist, dtype=float)
    out = []
    for shape, T_base_shape in hand.shape_poses(q, check=False):
        mesh = _primitive_mesh(shape)
        mesh.apply_transform(T @ T_base_shape)
        out.append((shape.link, mesh))
    return out


def plot_grasp(
    result,
    hand,
    obj,
    *,
    ax=None,
    title=None,
    normal_length=None,
    elev=20,
    azim=-60,
    note="simulated (taskgrasp autograsp)",
    draw_base=False,
    parts=False,
    max_faces=MAX_PLOT_FACES,
):
    """Draw a grasp (hand + object + contacts) on a 3-D matplotlib axes; returns the figure.

    Parameters
    ----------
    result : GraspResult
    hand : HandModel
    obj : ObjectModel
    ax : mpl_toolkits.mplot3d.Axes3D, optional
    normal_length : float, optional
        Arrow length of the inward normals (m); default 0.3 x the characteristic length.
    note : str
        Subtitle (simulated data is labelled as such).
    draw_base : bool
        Draw the base link when it is not a palm link (the Shadow forearm; off by default:
        it is large and hides the grasp). The GLB / HTML scenes always include it.
    parts : bool
        Draw the object's collision parts in distinct translucent colours instead of its
        surface.
    max_faces : int
        Face budget of the object in the figure (:func:`display_mesh`; the parts share it).
    """
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    if ax is None:
        fig = Figure(figsize=(5.0, 5.0))
        ax = fig.add_subplot(projection="3d")
    fig = ax.figure
    mesh = obj.mesh
    if parts:
        for part, rgba in zip(obj.parts, part_colours(len(obj.parts)), strict=True):
            shown = display_mesh(part, max(4, max_faces // max(1, len(obj.parts))))
            ax.add_collection3d(
                Poly3DCollection(
                    shown.triangles,
                    facecolors=rgba[:3],
                    edgecolor="none",
                    alpha=rgba[3],
                    shade=True,
                )
            )
    else:
        ax.add_collection3d(
            Poly3DCollection(
                display_mesh(mesh, max_faces).triangles,
                facecolors=np.array(_OBJECT_RGBA[:3]) / 255,
                edgecolor="none",
                alpha=0.55,
                shade=True,
            )
        )
    palm = set(hand.palm_links)
    pts = [mesh.vertices]
    for link, m in hand_meshes(hand, result.q, result.T_object_wrist):
        if link == hand.base_link and link not in palm and not draw_base:
            continue  # e.g. the Shadow forearm: large, and it hides the grasp
        rgba = _PALM_RGBA if link in palm else _HAND_RGBA
        ax.add_collection3d(
            Poly3DCollection(
                m.triangles,
                facecolors=np.array(rgba[:3]) / 255,
                edgecolor="none",
                alpha=0.4,
                shade=True,
            )
        )
        pts.append(m.vertices)
    c = result.contacts
    if len(c):
        L = normal_length or 0.3 * obj.characteristic_length
        p, n = c.points, c.normals
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], color="red", s=25, depthshade=False, zorder=10)
        ax.quiver(
            p[:, 0],
            p[:, 1],
            p[:, 2],
            n[:, 0],
            n[:, 1],
            n[:, 2],
            length=L,
            color="red",
            linewidth=1.2,
        )
    allp = np.vstack(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    centre, half = (lo + hi) / 2, 0.55 * (hi - lo).max()
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    label = "failed: " + result.failure if result.failure else f"{len(c)} contacts"
    ax.set_title(title or f"{hand.name} on {obj.name}: {label}\n{note}", fontsize=9)
    return fig


def grasp_scene(
    result, hand, obj, *, contact_radius: float = 0.003, parts: bool = False
) -> trimesh.Scene:
    """A ``trimesh.Scene`` of the grasp (object, hand primitives, contact spheres), object frame.

    With ``parts`` the object's collision parts replace its surface, one translucent colour each
    (nodes ``part_<k>``).
    """
    scene = trimesh.Scene()
    if parts:
        for k, (part, rgba) in enumerate(zip(obj.parts, part_colours(len(obj.parts)), strict=True)):
            pm = part.copy()
            pm.visual.face_colors = np.round(255 * rgba).astype(np.uint8)
            scene.add_geometry(pm, node_name=f"part_{k}", geom_name=f"part_{k}")
    else:
        om = obj.mesh.copy()
        om.visual.face_colors = _OBJECT_RGBA
        scene.add_geometry(om, node_name=f"object_{obj.name}", geom_name=f"object_{obj.name}")
    palm = set(hand.palm_links)
    for k, (link, m) in enumerate(hand_meshes(hand, result.q, result.T_object_wrist)):
        m.visual.face_colors = _PALM_RGBA if link in palm else _HAND_RGBA
        scene.add_geometry(m, node_name=f"{link}_{k}", geom_name=f"{link}_{k}")
    for k, p in enumerate(result.contacts.points):
        s = trimesh.creation.icosphere(subdivisions=1, radius=contact_radius)
        s.apply_translation(p)
        s.visual.face_colors = _CONTACT_RGBA
        scene.add_geometry(s, node_name=f"contact_{k}", geom_name=f"contact_{k}")
    return scene


def write_grasp_glb(result, hand, obj, path, *, parts: bool = False) -> Path:
    """Write the grasp scene as a binary glTF (GLB) file; returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(grasp_scene(result, hand, obj, parts=parts).export(file_type="glb"))
    return path


def write_grasp_html(result, hand, obj, path, *, parts: bool = False) -> Path:
    """Write a self-contained HTML viewer of the grasp (three.js and the GLB are embedded,
    via ``trimesh.viewer.notebook.scene_to_html``); returns the path."""
    from trimesh.viewer.notebook import scene_to_html

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    scene = grasp_scene(result, hand, obj, parts=parts)
    path.write_text(scene_to_html(scene), encoding="utf-8")
    return path
