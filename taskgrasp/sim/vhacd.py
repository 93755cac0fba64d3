"""pybullet's built-in V-HACD (v2.2, BSD) as a convex-decomposition method.

Importing this module registers ``"vhacd"`` in
:data:`taskgrasp.models.objects.decompose.DECOMPOSERS` (only the ``sim`` layer imports
pybullet). V-HACD voxelises the mesh (``resolution`` voxels), so its parts grow the surface by
about half a voxel; it has no random draw.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from pathlib import Path

import trimesh

from taskgrasp.models.objects.decompose import register_decomposer
from taskgrasp.models.objects.mesh_import import read_obj_parts

__all__ = ["vhacd_parts"]


@contextlib.contextmanager
def _quiet_stdout():
    """Silence C-level stdout (pybullet's V-HACD prints its progress there)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 1)
            yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def vhacd_parts(mesh: trimesh.Trimesh, **params) -> list[trimesh.Trimesh]:
    """Convex parts of ``mesh`` (its frame, metres) by ``pybullet.vhacd``.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Watertight single part.
    **params
        ``pybullet.vhacd`` keywords: ``resolution`` (voxels, 1e4..1.6e7), ``concavity``,
        ``maxNumVerticesPerCH``, ``depth``, ``alpha``, ``beta``, ``gamma``, ...

    Returns
    -------
    list of trimesh.Trimesh
        The parts V-HACD wrote (one OBJ group each).
    """
    import pybullet

    with tempfile.TemporaryDirectory(prefix="taskgrasp-vhacd-") as folder:
        src, dst, log = (str(Path(folder) / n) for n in ("in.obj", "out.obj", "log.txt"))
        mesh.export(src, file_type="obj")
        with _quiet_stdout():
            pybullet.vhacd(src, dst, log, **params)
        if not Path(dst).is_file():
            return []
        return read_obj_parts(dst)


register_decomposer("vhacd", vhacd_parts)
