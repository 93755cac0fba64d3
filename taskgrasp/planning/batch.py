"""Plan over a folder of mesh files: import each, label it, plan each hand, one row per plan.

The library side of the ``plan_objects`` and ``benchmark_objects`` experiments (they add Hydra
and MLflow). Everything here takes typed arguments; nothing reads a config.

- :func:`mesh_files`: the mesh files of a folder, sorted by name.
- :func:`import_mesh`: import one file (timed), with the file's sha256 digest on the model.
- :func:`surface_labels`: thumb labels over the whole surface (every axis allowed) for an object
  without labels of its own.
- :func:`plan_with_labels`: :func:`~taskgrasp.planning.plan.plan`'s stages with the labels given
  (until ``plan(labels=...)`` exists).
- :func:`summary_row`: the numbers of one plan (success = a force-closure grasp was found).
"""

from __future__ import annotations

import dataclasses
import hashlib
import time
from pathlib import Path

import numpy as np

from taskgrasp.models.objects import get_object
from taskgrasp.models.objects.labels import AXES, RegionSpec, ThumbLabels, sample_region
from taskgrasp.models.objects.mesh_import import FORMATS, import_object
from taskgrasp.models.objects.model import ObjectModel

from .plan import (
    PlanResult,
    build_evaluator,
    check_request,
    closed_grasps,
    planned_grasps,
    resolve_inputs,
)
from .search import coarse_to_fine, grid_search
from .thumb import PlanningInputError

__all__ = [
    "file_digest",
    "import_mesh",
    "library_meshes",
    "mesh_files",
    "plan_with_labels",
    "summary_row",
    "surface_labels",
]

#: Thumb directions of :func:`surface_labels`: any object axis tangent to the surface.
ALL_AXES = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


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
    kwargs = dict(name=name, mass=mass, density=density)
    if decompose is not None:
        kwargs["decompose"] = decompose
    t0 = time.perf_counter()
    try:
        model = import_object(path, **kwargs)
    except TypeError as err:
        if "decompose" not in str(err):
            raise
        raise PlanningInputError(
            f"decompose={decompose!r}: this taskgrasp's import_object has no convex "
            "decomposition; leave decompose unset (null)"
        ) from None
    seconds = time.perf_counter() - t0
    if model.mesh_digest is None:
        model = dataclasses.replace(model, mesh_digest=file_digest(path))
    return model, seconds


def surface_labels(model: ObjectModel, rng: np.random.Generator, n: int = 40) -> ThumbLabels:
    """``n`` thumb labels drawn over the whole surface, each with the first object axis
    tangent to the surface there (the automatic labels of an object without its own).

    Returns
    -------
    ThumbLabels
        Object frame; region ``all``, source ``labelled`` (SYNTHETIC: drawn by taskgrasp).
    """
    positions, normals, axes = sample_region(model, RegionSpec("all", ALL_AXES, int(n)), rng)
    return ThumbLabels(
        object=model.name,
        positions=positions,
        normals=normals,
        directions=np.array([AXES[a] for a in axes]),
        axes=axes,
        regions=np.array(["all"] * len(axes)),
        sources=np.array(["labelled"] * len(axes)),
    )


def plan_with_labels(
    model: ObjectModel,
    hand: str,
    grasp_type: str | None,
    labels: ThumbLabels,
    *,
    planner: str = "thumb_refine",
    max_labels: int | None = None,
    top_n: int = 5,
    seed: int = 0,
    mu: float = 0.9,
    m: int = 8,
    store=None,
) -> PlanResult:
    """Plan ``model`` with the thumb ``labels`` given, no task (ranked by epsilon).

    The stages of :func:`~taskgrasp.planning.plan.plan` (check, inputs, evaluator, the thumb
    search, force-closure grasps, ranking) with the labels passed in instead of read from the
    ``thumb_placements`` dataset by the object's name. ``planner`` is ``thumb_refine`` or
    ``thumb_grid``; other arguments as in ``plan``.
    """
    if planner not in ("thumb_refine", "thumb_grid"):
        raise PlanningInputError(
            f"planner {planner!r} cannot take given labels; use thumb_refine or thumb_grid"
        )
    rank = check_request(model.name, hand, None, planner=planner, rank=None, arm=None,
                         top_n=top_n, n_jobs=1, budget=1, known_object=True)  # fmt: skip
    t0 = time.perf_counter()
    inputs = resolve_inputs(model.name, hand, None, grasp_type, store=store, obj=model, seed=seed)
    ev = build_evaluator(inputs, planner, mu=mu, m=m)
    ids = list(range(len(labels)))
    if max_labels is not None and max_labels < len(ids):
        ids = [int(i) for i in np.linspace(0, len(ids) - 1, max_labels).round()]
    search = coarse_to_fine if planner == "thumb_refine" else grid_search
    evals = search(ev, labels, inputs.grid, label_ids=ids, search_spread=inputs.sphere)
    good = closed_grasps(evals)
    grasps = planned_grasps(good, np.full(len(good), np.nan), inputs, None, rank=rank,
                            top_n=top_n)  # fmt: skip
    config = dict(object=model.name, hand=hand, task=None, grasp_type=grasp_type,
                  planner=planner, rank=rank, top_n=top_n, seed=seed, max_labels=max_labels,
                  labels=f"surface labels ({len(labels)}, given)", mu=mu, m=m,
                  grid=inputs.grid.__dict__, object_ref=model.dataset_ref,
                  mesh_digest=model.mesh_digest, mesh_path=model.path)  # fmt: skip
    return PlanResult(model.name, inputs.hand.name, None, inputs.robot_type, planner, rank,
                      grasps, evals, time.perf_counter() - t0, None, config)  # fmt: skip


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
