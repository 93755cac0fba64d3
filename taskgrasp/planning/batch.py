"""Plan over a folder of mesh files: the files, their timed import, one summary row per plan.

The library side of the ``plan_objects`` and ``benchmark_objects`` experiments (they add Hydra
and MLflow). Everything here takes typed arguments; nothing reads a config.

- :func:`mesh_files`: the mesh files of a folder, sorted by name.
- :func:`import_mesh`: import one file (timed), with the file's sha256 digest on the model.
- :func:`summary_row`: the numbers of one plan (success = a force-closure grasp was found).
"""

from __future__ import annotations

import dataclasses
import hashlib
import time
from pathlib import Path

from taskgrasp.models.objects import get_object
from taskgrasp.models.objects.mesh_import import FORMATS, import_object
from taskgrasp.models.objects.model import ObjectModel

from .plan import PlanResult
from .thumb import PlanningInputError

__all__ = [
    "file_digest",
    "import_mesh",
    "library_meshes",
    "mesh_files",
    "summary_row",
]


def mesh_files(folder: str | Path, names: list[str] | None = None) -> list[Path]:
    """The mesh files (:data:`~taskgrasp.models.objects.mesh_import.FORMATS`) of ``folder``.

    Parameters
    ----------
    folder : str or Path
    names : list of str, optional
        Keep only these file stems, in this order (default: every mesh file, by name).

    Raises
    ------
    PlanningInputError
        The folder is missing, holds no mesh file, or lacks one of ``names``.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise PlanningInputError(f"objects folder {folder} does not exist; give a folder of "
                                 f"mesh files ({', '.join(FORMATS)})")  # fmt: skip
    files = sorted(p for p in folder.iterdir() if p.suffix.lower().lstrip(".") in FORMATS)
    if not files:
        raise PlanningInputError(
            f"objects folder {folder} holds no mesh file; expected {', '.join(FORMATS)} files"
        )
    if names is None:
        return files
    by_stem = {p.stem: p for p in files}
    missing = [n for n in names if n not in by_stem]
    if missing:
        raise PlanningInputError(f"objects folder {folder} has no {', '.join(missing)}; files: "
                                 f"{', '.join(sorted(by_stem))}")  # fmt: skip
    return [by_stem[n] for n in names]


def library_meshes(names: list[str], folder: str | Path) -> dict[str, Path]:
    """Write library objects' design-frame meshes as OBJ files (a stand-in for a folder of
    scans on a machine without one: procedural shapes, not scans).

    Returns
    -------
    dict
        Object name -> the written file ``folder/<name>.obj``.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = {}
    for name in names:
        path = folder / f"{name}.obj"
        get_object(name).design_mesh.export(path, file_type="obj")
        out[name] = path
    return out


def file_digest(path: str | Path) -> str:
    """``sha256:<hex>`` of a file's bytes."""
    return "sha256:" + hashlib.sha256(Path(path).read_bytes()).hexdigest()


def import_mesh(
    path: str | Path,
    *,
    mass: float | None = None,
    density: float | None = None,
    decompose: str | None = None,
    name: str | None = None,
) -> tuple[ObjectModel, float]:
    """Import one mesh file and time it.

    Parameters
    ----------
    path : str or Path
    mass, density : float, optional
        kg or kg/m^3 (default: the importer's default density).
    decompose : str, optional
        Convex decomposition method passed to ``import_object(decompose=...)``; None = the
        importer's default.
    name : str, optional
        Object name (default: the file stem).

    Returns
    -------
    model : ObjectModel
        With ``mesh_digest`` set to the file's sha256 (when the importer did not).
    seconds : float
        Wall time of the import (s), decomposition included.
    """
    t0 = time.perf_counter()
    model = import_object(path, name=name, mass=mass, density=density,
                          decompose=decompose or "auto")  # fmt: skip
    seconds = time.perf_counter() - t0
    if model.mesh_digest is None:
        model = dataclasses.replace(model, mesh_digest=file_digest(path))
    return model, seconds


def summary_row(result: PlanResult) -> dict:
    """The numbers of one plan.

    Returns
    -------
    dict
        ``success`` (a force-closure grasp was found), ``epsilon`` (best L1 epsilon, NaN when
        none), ``force_closure_grasps`` (force-closure candidates seen), ``evaluations``
        (candidates evaluated), ``seconds`` (wall time of the plan).
    """
    n_fc = sum(1 for e in result.evaluations if e.scored and e.force_closure)
    return {
        "success": bool(result.grasps),
        "epsilon": float(result.grasps[0].epsilon) if result.grasps else float("nan"),
        "force_closure_grasps": n_fc,
        "evaluations": result.n_evaluations,
        "seconds": float(result.seconds),
    }
