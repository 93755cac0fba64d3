"""Figures of the object library and its thumb-placement labels.

Figures are built with :class:`matplotlib.figure.Figure` directly (no pyplot state, no GUI
backend); save them with ``fig.savefig(path)``. Label colours follow the dissertation's Fig. 40:
red = thumb along object x, green = y, blue = z.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import pyarrow as pa
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from taskgrasp.models.objects.model import ObjectModel

__all__ = ["AXIS_COLOURS", "object_table", "plot_library_gallery", "plot_object_labels"]

AXIS_COLOURS = {"+x": "#d62728", "+y": "#2ca02c", "+z": "#1f77b4"}


def _draw_mesh(ax, mesh, colour="0.8", alpha=0.35, max_faces=20000) -> None:
    faces = mesh.faces
    if len(faces) > max_faces:  # keep the figure light: every k-th face
        faces = faces[:: int(np.ceil(len(faces) / max_faces))]
    tri = mesh.vertices[faces]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-15)
    light = np.array([-0.4, -0.5, 0.77])
    shade = 0.45 + 0.55 * np.clip(normals @ (light / np.linalg.norm(light)), 0, 1)
    rgb = np.asarray(to_rgb(colour))
    poly = Poly3DCollection(tri, facecolors=shade[:, None] * rgb, edgecolor="none", alpha=alpha)
    ax.add_collection3d(poly)
    lo, hi = mesh.bounds
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre, strict=True):
        setter(c - half, c + half)
    ax.set_box_aspect((1, 1, 1))


def _labels_of(labels: pa.Table | pd.DataFrame, name: str) -> pd.DataFrame:
    frame = labels.to_pandas() if isinstance(labels, pa.Table) else labels
    return frame[frame["object"] == name]


def plot_object_labels(
    model: ObjectModel,
    labels: pa.Table | pd.DataFrame,
    *,
    arrow_length: float | None = None,
    source_label: str = "synthetic",
    view: tuple[float, float] = (25.0, -60.0),
) -> Figure:
    """An object with its thumb labels coloured by direction (Fig. 40 style), object frame.

    Parameters
    ----------
    model : ObjectModel
    labels : pyarrow.Table or DataFrame with the ``thumb_placements`` schema
    arrow_length : float, optional
        Length of the direction arrows (m); default 6 % of the largest dimension.
    source_label : str
        Where the labels come from, printed in the title (``synthetic`` for taskgrasp's own).
    """
    rows = _labels_of(labels, model.name)
    if rows.empty:
        raise ValueError(f"no thumb labels for object {model.name!r} in the table")
    fig = Figure(figsize=(6.4, 5.2))
    ax = fig.add_subplot(projection="3d")
    _draw_mesh(ax, model.mesh)
    length = arrow_length or 0.06 * float(model.dimensions.max())
    pos = np.stack(rows["position"].to_numpy())
    direction = np.stack(rows["direction"].to_numpy())
    colours = [AXIS_COLOURS[a] for a in rows["axis"]]
    labelled = (rows["source"] == "labelled").to_numpy()
    ax.scatter(*pos[labelled].T, c=np.array(colours)[labelled], s=8, depthshade=False)
    ax.quiver(
        *pos[labelled].T,
        *(length * direction[labelled]).T,
        colors=np.array(colours)[labelled],
        linewidths=0.6,
    )
    demo = ~labelled
    if demo.any():
        ax.scatter(*pos[demo].T, c="k", marker="*", s=120, depthshade=False)
        ax.quiver(*pos[demo].T, *(2 * length * direction[demo]).T, colors="k", linewidths=1.5)
    ax.view_init(*view)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    handles = [
        Line2D([], [], color=c, marker="o", ls="", label=f"thumb along {a[1]}")
        for a, c in AXIS_COLOURS.items()
        if a in set(rows["axis"][labelled])
    ] + [Line2D([], [], color="k", marker="*", ls="", label="demonstrated pose")]
    ax.legend(handles=handles, loc="upper left", fontsize=8)
    n = int(labelled.sum())
    ax.set_title(f"{model.name}: {n} thumb labels ({source_label}), object frame", fontsize=10)
    return fig


def plot_library_gallery(models: Sequence[ObjectModel], *, ncols: int = 7) -> Figure:
    """A grid of the library's objects, upright in their design frames, each to its own scale."""
    nrows = int(np.ceil(len(models) / ncols))
    fig = Figure(figsize=(2.1 * ncols, 2.2 * nrows))
    for k, model in enumerate(models):
        ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d")
        mesh = model.design_mesh if model.design_mesh is not None else model.mesh
        _draw_mesh(ax, mesh, colour="#8899bb", alpha=1.0, max_faces=20000)
        ax.view_init(25, -60)
        ax.set_axis_off()
        ax.set_title(
            f"{model.name}\n{1000 * model.dimensions.max():.0f} mm, {1000 * model.mass:.0f} g",
            fontsize=7,
        )
    fig.suptitle(
        "taskgrasp object library: procedural meshes built by taskgrasp (design frames)",
        fontsize=10,
    )
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.9, wspace=0, hspace=0.25)
    return fig


def object_table(objects: pa.Table | pd.DataFrame) -> pd.DataFrame:
    """A Table 4-style table of an ``object_set`` table: one row per object, SI units.

    Columns: category, dimensions (mm), mass (g), principal moments (kg m^2), characteristic
    length (mm), mass source; index ``object``.
    """
    frame = objects.to_pandas() if isinstance(objects, pa.Table) else objects.copy()
    dims = np.stack(frame["dimensions"].to_numpy()) * 1000
    inertia = np.stack(frame["inertia"].to_numpy()).reshape(-1, 3, 3)
    moments = np.einsum("nii->ni", inertia)
    out = pd.DataFrame(
        {
            "object": frame["name"],
            "category": frame["category"],
            "size_mm": [f"{a:.0f} x {b:.0f} x {c:.0f}" for a, b, c in dims],
            "mass_g": (frame["mass"] * 1000).round(1),
            "Ixx_kgm2": moments[:, 0],
            "Iyy_kgm2": moments[:, 1],
            "Izz_kgm2": moments[:, 2],
            "char_length_mm": (frame["characteristic_length"] * 1000).round(1),
            "mass_source": [
                "YCB published" if "YCB object set" in s else s.split(":")[0]
                for s in frame["mass_source"]
            ],
        }
    )
    return out.set_index("object")
