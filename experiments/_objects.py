"""Shared by ``plan_objects`` and ``benchmark_objects``: mesh folders, masses, one plan row.

A *plan spec* is one ``{hand, grasp_type, planner}`` mapping of the config, planned with
:func:`taskgrasp.planning.plan` as ``taskgrasp plan`` does: the thumb planners on the object's
automatic labels (:func:`taskgrasp.models.objects.auto_labels.auto_labels`), every planner for
the config's task (a wrench specification, built for any object). A request the planner
refuses gives a row whose ``status`` says why (never a score).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf

from taskgrasp import paths
from taskgrasp.models.objects import get_object
from taskgrasp.models.objects.auto_labels import auto_labels
from taskgrasp.planning import PlanningInputError, plan
from taskgrasp.planning.batch import import_mesh, library_meshes, mesh_files, summary_row
from taskgrasp.planning.plan import THUMB_PLANNERS


def project_path(text: str) -> Path:
    """A path from the config: absolute as given, else relative to the project root."""
    path = Path(str(text)).expanduser()
    return path if path.is_absolute() else (paths.project_root() / path).resolve()


def mesh_stems(folder: str) -> str:
    """The mesh file stems of ``folder`` joined by commas (a Hydra sweep over the files).

    A missing or empty folder gives ``null`` (one job, which then names the problem in one
    line instead of a traceback from inside Hydra's sweeper).
    """
    try:
        return ",".join(p.stem for p in mesh_files(project_path(folder)))
    except PlanningInputError:
        return "null"


def register_resolvers() -> None:
    """``${mesh_stems:<folder>}`` for ``hydra.sweeper.params``."""
    if not OmegaConf.has_resolver("mesh_stems"):
        OmegaConf.register_new_resolver("mesh_stems", mesh_stems)


def object_files(folder, names, fallback, workdir) -> tuple[list[tuple[str, Path]], str]:
    """The meshes to plan: ``names`` (None = all) of ``folder``, or, when the folder is absent
    and ``fallback`` lists library objects, those exported to OBJ files under ``workdir``.

    Returns
    -------
    files : list of (name, path)
    source : str
        ``scan`` (the folder's files) or ``library_export`` (procedural library shapes written
        as OBJ: a stand-in, not scans).
    """
    folder = project_path(folder)
    if folder.is_dir() or not fallback:
        names = None if names is None else list(names)
        return [(p.stem, p) for p in mesh_files(folder, names)], "scan"
    written = library_meshes(list(fallback), Path(workdir) / "library_meshes")
    return list(written.items()), "library_export"


def mass_of(name: str, source: str, masses: dict) -> tuple[float | None, str]:
    """The mass to import with (kg) and where it comes from.

    A scan listed in ``masses`` takes that published mass; a library export takes the
    library's own mass; anything else the importer's default density (None).
    """
    if source == "library_export":
        return float(get_object(name).mass), "library object's mass"
    if name in masses and masses[name] is not None:
        return float(masses[name]), "published YCB mass (MODELS.md)"
    return None, "default density x volume"


def plan_spec(model, spec, labels, *, max_labels, seed, top_n=5, task=None):
    """Plan one spec on ``model`` (for ``task``: a wrench specification ``wrench:<name>``, or
    None) with the thumb ``labels`` of the thumb planners.

    Returns
    -------
    row : dict
        ``hand``, ``grasp_type``, ``planner``, ``status`` (``ok`` or why nothing was planned)
        and the numbers of :func:`~taskgrasp.planning.batch.summary_row` (NaN when not planned).
    result : PlanResult or None
    """
    hand, grasp_type, planner = spec["hand"], spec.get("grasp_type"), spec["planner"]
    row = {"hand": hand, "grasp_type": grasp_type or "-", "planner": planner}
    t0 = time.perf_counter()
    try:
        thumb = planner in THUMB_PLANNERS
        result = plan(model.name, hand, task, grasp_type, planner=planner, obj=model,
                      labels=labels if thumb else None, max_labels=max_labels if thumb else None,
                      seed=seed, top_n=top_n)  # fmt: skip
    except PlanningInputError as err:
        nan = float("nan")
        row.update(status=f"not planned: {err}", success=nan, epsilon=nan,
                   force_closure_grasps=nan, evaluations=nan,
                   seconds=time.perf_counter() - t0)  # fmt: skip
        return row, None
    return {**row, "status": "ok", **summary_row(result)}, result


def parts_volume_ratio(model) -> float:
    """Summed volume of the collision parts over the surface's volume (1 = the parts fill the
    surface exactly; a concave object's convex hull is above 1; overlapping parts count twice)."""
    return float(sum(p.volume for p in model.parts) / model.volume)


def single_part_file(path: Path, workdir) -> Path:
    """Write the union surface of a (multi-part) mesh file as one single-part OBJ file in the
    same frame, so the importer's decomposition applies to it (as to a visual scan)."""
    model, _ = import_mesh(path)
    out = Path(workdir) / "single_part" / f"{path.stem}.obj"
    out.parent.mkdir(parents=True, exist_ok=True)
    model.design_mesh.export(out, file_type="obj")
    return out


def import_row(name, path, source, *, masses, decompose, labels_n, seed, density=None,
               baseline=None):  # fmt: skip
    """Import one file (and, with ``decompose``, again with the decomposition), label it.

    Parameters
    ----------
    name, path, source : str, Path, str
        The object, its file and ``scan`` or ``library_export``.
    masses : dict
        Published masses by name (kg), see :func:`mass_of`.
    decompose : str or None
        ``import_object(decompose=...)`` of the planned model; None = one import with the
        importer's default.
    labels_n, seed : int
        Automatic surface labels (seeded by ``seed`` and the file's digest).
    density : float, optional
        kg/m^3 of an object without a mass (None = the importer's default).
    baseline : str, optional
        ``decompose`` of the first, timed baseline import when ``decompose`` is set (e.g.
        ``hull``: what the decomposition costs against the hull).

    Returns
    -------
    row : dict
        ``object``, ``file``, ``digest``, ``source``, ``mass_kg``, ``mass_source``, ``parts``,
        ``parts_volume_ratio``, ``import_s`` (the baseline import), ``decompose``,
        ``decompose_parts``, ``decompose_volume_ratio``, ``import_decompose_s`` (NaN without
        ``decompose``).
    model : ObjectModel
        The one planned on (the decomposed one when ``decompose`` is set).
    labels : ThumbLabels
    """
    mass, mass_source = mass_of(name, source, masses)
    if mass is not None:
        density = None
    elif density is not None:
        mass_source = f"density {float(density):g} kg/m^3 x volume"
    kw = dict(mass=mass, density=density, name=name)
    model, seconds = import_mesh(path, **kw, decompose=baseline if decompose else None)
    nan = float("nan")
    row = {
        "object": name,
        "file": str(path),
        "digest": model.mesh_digest,
        "source": source,
        "mass_kg": model.mass,
        "mass_source": mass_source,
        "parts": len(model.parts),
        "parts_volume_ratio": parts_volume_ratio(model),
        "import_s": seconds,
        "decompose": decompose or "default",
        "decompose_parts": nan,
        "decompose_volume_ratio": nan,
        "import_decompose_s": nan,
    }
    if decompose:
        model, seconds = import_mesh(path, **kw, decompose=decompose)
        row.update(decompose_parts=len(model.parts), import_decompose_s=seconds,
                   decompose_volume_ratio=parts_volume_ratio(model))  # fmt: skip
    rng = np.random.default_rng([int(seed), int(model.mesh_digest[7:15], 16)])
    return row, model, auto_labels(model, rng, n=labels_n)
