"""What a plan reads: thumb labels, the task's wrench cluster and motion, the arm.

Labels come from the ``thumb_placements`` dataset (built on first use: it takes seconds), the
task from the ``twc`` and ``tms`` datasets (``taskgrasp datasets build twc`` / ``tms``; they
simulate every task, about a minute and a half each), the arm from ``conf/arm/<name>.yaml``.
Versions default to the recipes in ``conf/dataset/``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from taskgrasp import paths
from taskgrasp.catalog import build_dataset, load_recipe
from taskgrasp.data.errors import DatasetNotFoundError
from taskgrasp.models.arms import ARMS, Payload
from taskgrasp.models.objects import OBJECTS, get_object
from taskgrasp.models.objects.auto_labels import auto_labels
from taskgrasp.models.objects.label_datasets import labels_dataset_name
from taskgrasp.models.objects.label_transfer import best_match, transfer_labels
from taskgrasp.models.objects.labels import ThumbLabels, check_labels_on_surface
from taskgrasp.tasks.mapping import (
    check_task_tool,
    map_task_motion,
    map_task_wrenches,
    mapped_source,
)
from taskgrasp.tasks.sampling import downsample
from taskgrasp.tasks.tms import task_motion
from taskgrasp.tasks.twc import twc_arrays
from taskgrasp.tasks.wrench_spec import SOURCE as SPECIFIED
from taskgrasp.tasks.wrench_spec import wrench_spec_names, wrench_spec_ref, wrench_task

from .evaluate import TaskWrenches
from .thumb import PlanningInputError

__all__ = [
    "ArmSetup",
    "default_ref",
    "is_library_object",
    "load_arm",
    "load_labels",
    "load_task",
    "load_task_motion",
    "resolve_labels",
]

#: Datasets cheap enough to build on first use.
_AUTO_BUILD = ("thumb_placements",)


def default_ref(name: str) -> str:
    """``name@version`` of the recipe ``conf/dataset/<name>.yaml``."""
    from omegaconf import OmegaConf

    cfg = OmegaConf.load(paths.conf_dir() / "dataset" / f"{name}.yaml")
    return f"{name}@{cfg.version}"


def _table(store, name: str, ref: str | None = None):
    ref = ref or default_ref(name)
    try:
        return store.load(ref), store.manifest(ref)
    except DatasetNotFoundError:
        if name not in _AUTO_BUILD:
            raise DatasetNotFoundError(
                f"{ref} is not in {store.root}; build it with `taskgrasp datasets build {name}`"
            ) from None
    recipe = load_recipe(name, ref.split("@")[1])
    build_dataset(store, recipe, code_commit=paths.code_commit())
    return store.load(ref), store.manifest(ref)


def _labels_from_table(table, object_name: str, ref: str) -> ThumbLabels:
    import pyarrow.compute as pc

    rows = table.filter(pc.equal(table["object"], object_name)).sort_by("label_id")
    if rows.num_rows == 0:
        known = sorted(set(table["object"].to_pylist()))
        raise PlanningInputError(
            f"object {object_name!r} has no thumb labels in {ref}; labelled objects: "
            f"{', '.join(known)}"
        )

    def vec(col):
        return rows[col].combine_chunks().flatten().to_numpy().reshape(-1, 3)

    return ThumbLabels(
        object=object_name,
        positions=vec("position"),
        normals=vec("normal"),
        directions=vec("direction"),
        axes=np.array(rows["axis"].to_pylist()),
        regions=np.array(rows["region"].to_pylist()),
        sources=np.array(rows["source"].to_pylist()),
    )


def load_labels(store, object_name: str, ref: str | None = None) -> ThumbLabels:
    """The thumb labels of one object from the ``thumb_placements`` dataset."""
    table, manifest = _table(store, "thumb_placements", ref)
    return _labels_from_table(table, object_name, manifest.ref)


def is_library_object(obj) -> bool:
    """Whether ``obj`` is the library's own model of its name (whose labels go by the name)."""
    return obj.name in OBJECTS and obj is get_object(obj.name)


def _own_labels_ref(store, name: str) -> str | None:
    """``thumb_placements_<name>@<latest>`` when the store has labels of that object."""
    dataset = labels_dataset_name(name)
    try:
        versions = store.versions(dataset)
    except (OSError, ValueError):
        versions = []
    return f"{dataset}@{max(versions)}" if versions else None


def _rows_labels(store, obj, ref: str) -> ThumbLabels:
    """The labels of ``obj`` in the thumb-label dataset ``ref``, checked on its surface."""
    try:
        manifest = store.manifest(ref)
    except (DatasetNotFoundError, ValueError) as err:
        raise PlanningInputError(f"labels={ref}: {err}") from None
    if manifest.kind != "thumb_placements":
        raise PlanningInputError(
            f"labels={ref} is a {manifest.kind!r} dataset; expected thumb labels "
            f"(a thumb_placements or thumb_placements_<object> version)"
        )
    labels = _labels_from_table(store.load(ref), obj.name, ref)
    check_labels_on_surface(obj, labels)
    return labels


#: Automatic labels of ``labels=auto``: evenly spread over the reachable surface, so a few
#: tens cover an object, and a thumb search over them stays within a minute or so per hand.
AUTO_LABELS = 20


def _auto_count(labels: str) -> int:
    text = labels.partition(":")[2] or str(AUTO_LABELS)
    if not text.isdigit() or int(text) < 1:
        raise PlanningInputError(
            f"labels={labels}: expected auto or auto:<n> with n >= 1 labels (e.g. auto:40)"
        )
    return int(text)


def resolve_labels(
    store, obj, labels=None, *, labels_ref: str | None = None, seed: int = 0
) -> tuple[ThumbLabels, str]:
    """The thumb labels a plan searches ``obj`` with, and a one-line account of where from.

    Parameters
    ----------
    store : DatasetStore
    obj : ObjectModel
    labels : ThumbLabels or str, optional
        ``None``: the library's labels of a library object (``labels_ref`` or the recipe's
        ``thumb_placements``), else the latest ``thumb_placements_<name>`` of an imported one;
        ``"auto"``: :data:`AUTO_LABELS` automatic labels over the surface the thumb pad can
        touch, spread evenly (:func:`~taskgrasp.models.objects.auto_labels.auto_labels`,
        seeded by ``seed``), ``"auto:<n>"`` for ``n`` of them;
        ``"transfer:<object>"`` (``"transfer"``: the best-matching labelled library object):
        carried from a labelled library object by shape matching
        (:func:`~taskgrasp.models.objects.label_transfer.transfer_labels`); any other string
        is a dataset ref; a :class:`ThumbLabels` is used as it is.
    labels_ref : str, optional
        The library's ``thumb_placements`` version (library objects and transfer sources).
    seed : int

    Raises
    ------
    PlanningInputError
        No labels for the object (the message says how to get them), or an unknown source.
    LabelsMismatchError
        Labels that lie off ``obj``'s surface (they belong to another object).
    """
    if isinstance(labels, ThumbLabels):
        check_labels_on_surface(obj, labels)
        return labels, f"given ({len(labels)})"
    if labels is None:
        if is_library_object(obj):
            ref = labels_ref or default_ref("thumb_placements")
            return load_labels(store, obj.name, ref), ref
        labels = _own_labels_ref(store, obj.name)
        if labels is None:
            raise PlanningInputError(
                f"object {obj.name!r} has no thumb labels; give labels=auto (over the surface "
                "the thumb pad can touch), labels=transfer:<library object> (carried across by "
                "shape matching, e.g. transfer:power_drill; plain 'transfer' picks the best "
                "match) or labels=<thumb_placements ref>"
            )
    if labels == "auto" or labels.startswith("auto:"):
        found = auto_labels(obj, np.random.default_rng(seed), n=_auto_count(labels))
        return found, f"auto ({len(found)}, seed {seed})"
    if labels == "transfer" or labels.startswith("transfer:"):
        return _transferred(store, obj, labels.partition(":")[2], labels_ref, seed)
    return _rows_labels(store, obj, labels), labels


def _transferred(store, obj, source: str, labels_ref: str | None, seed: int):
    ref = labels_ref or default_ref("thumb_placements")
    table, _ = _table(store, "thumb_placements", ref)
    labelled = sorted(set(table["object"].to_pylist()))
    if not source:
        candidates = {n: get_object(n) for n in labelled}
        source = best_match(obj, candidates, rng=np.random.default_rng(seed))[0][0]
    if source not in labelled:
        raise PlanningInputError(
            f"labels=transfer:{source}: {source!r} has no labels in {ref}; labelled objects: "
            f"{', '.join(labelled)}"
        )
    result = transfer_labels(obj, get_object(source), _labels_from_table(table, source, ref),
                             rng=np.random.default_rng(seed))  # fmt: skip
    if len(result.labels) == 0:
        raise PlanningInputError(
            f"labels=transfer:{source}: none of {result.n_source} labels landed within "
            f"{result.tol * 1e3:g} mm of {obj.name}'s surface (registration rms "
            f"{result.rms * 1e3:.1f} mm); try another source object or labels=auto"
        )
    return result.labels, (
        f"transfer from {source} ({len(result.labels)} of {result.n_source}, rms "
        f"{result.rms * 1e3:.2f} mm)"
    )


def load_task(
    store,
    task: str,
    obj,
    *,
    f_max: float,
    n: int = 500,
    seed: int = 0,
    ref: str | None = None,
    task_from: str | None = None,
) -> TaskWrenches:
    """The wrenches a grasp of ``obj`` must supply for ``task`` (:meth:`TaskWrenches.from_twc`:
    negated, torques divided by the object's characteristic length).

    Parameters
    ----------
    task : str
        A task of the ``twc`` dataset, down-sampled to ``n`` rows (seeded), or
        ``wrench:<name|path>``: a wrench specification (``conf/task_wrench/``) sampled ``n``
        times for ``obj`` (:func:`taskgrasp.tasks.wrench_spec.wrench_task`).
    obj : ObjectModel
        The object planned on. A ``twc`` task must have been demonstrated with this very object
        (:func:`taskgrasp.tasks.mapping.check_task_tool`), unless ``task_from`` maps it.
    task_from : str, optional
        The library tool the task was demonstrated with: its wrenches are mapped onto ``obj``
        explicitly (principal frames matched, forces x mass ratio, torques x mass x size ratio;
        :func:`taskgrasp.tasks.mapping.map_task_wrenches`).
    """
    import pyarrow.compute as pc

    rng = np.random.default_rng(seed)
    spec = wrench_spec_ref(task)
    if spec is not None:
        if task_from is not None:
            raise PlanningInputError(
                f"task {task!r} is a wrench specification, built for any object; task_from "
                "maps a demonstrated task, so drop it"
            )
        w = wrench_task(spec, obj, rng, n=n)
        return TaskWrenches.from_twc(task, w, obj.characteristic_length, f_max=f_max,
                                     source=SPECIFIED)  # fmt: skip
    table, manifest = _table(store, "twc", ref)
    tasks = sorted(set(table["task"].to_pylist()))
    if task not in tasks:
        raise PlanningInputError(
            f"task {task!r} is not in {manifest.ref}; tasks: {', '.join(tasks)}, or "
            f"wrench:<spec> ({', '.join(wrench_spec_names())} or a YAML path)"
        )
    rows = table.filter(pc.equal(table["task"], task))
    used = rows["tool"][0].as_py()
    source_obj = _task_source(task, used, obj, task_from)
    w = downsample(twc_arrays(rows), n, rng)
    provenance = manifest.provenance.source
    if source_obj is not obj:
        w = map_task_wrenches(w, source_obj, obj)
        provenance = mapped_source(provenance)
    return TaskWrenches.from_twc(task, w, obj.characteristic_length, f_max=f_max,
                                 source=provenance)  # fmt: skip


def _task_source(task: str, used: str, obj, task_from: str | None):
    """The object a twc task's wrenches are in: ``obj`` itself, or the mapped ``task_from``."""
    if task_from is None:
        check_task_tool(used, obj)
        return obj
    if task_from != used:
        raise PlanningInputError(
            f"task {task!r} was demonstrated with {used!r}, not {task_from!r}; give "
            f"task_from={used}"
        )
    return get_object(used)


def load_task_motion(
    store,
    task: str,
    obj=None,
    *,
    twc_ref: str | None = None,
    tms_ref: str | None = None,
    task_from: str | None = None,
):
    """The first demonstration of ``task`` as a TaskMotion (tms + twc datasets), mapped onto
    ``obj`` when ``task_from`` is given (:func:`taskgrasp.tasks.mapping.map_task_motion`)."""
    import pyarrow.compute as pc

    if wrench_spec_ref(task) is not None:
        raise PlanningInputError(
            f"task {task!r} is a wrench specification: it has no motion, so there is no motion "
            "effort; rank by coverage (or epsilon), or use a demonstrated task with task_from"
        )
    tms, _ = _table(store, "tms", tms_ref)
    twc, _ = _table(store, "twc", twc_ref)
    rows = tms.filter(pc.equal(tms["task"], task))
    if rows.num_rows == 0:
        raise PlanningInputError(f"task {task!r} has no motion in the tms dataset")
    first = rows.sort_by([("demonstrator", "ascending"), ("trial", "ascending")])
    motion = task_motion(
        tms, twc, task, first["demonstrator"][0].as_py(), int(first["trial"][0].as_py())
    )
    if task_from is not None and obj is not None:
        return map_task_motion(motion, get_object(task_from), obj)
    return motion


@dataclass(frozen=True)
class ArmSetup:
    """An arm, where the task is in its base frame and what it carries (``conf/arm``)."""

    name: str
    spec: object
    T_base_task: np.ndarray
    T_flange_wrist: np.ndarray
    hand_payload: object
    weights: tuple
    max_step: float


def load_arm(name: str) -> ArmSetup:
    """Read ``conf/arm/<name>.yaml`` (the same file the Hydra experiments use)."""
    from omegaconf import OmegaConf

    path = paths.conf_dir() / "arm" / f"{name}.yaml"
    if not path.is_file():
        known = sorted(p.stem for p in path.parent.glob("*.yaml"))
        raise PlanningInputError(f"arm {name!r} is unknown; expected one of {', '.join(known)}")
    cfg = OmegaConf.load(path)
    spec = ARMS[cfg.name](pedestal=cfg.pedestal) if "pedestal" in cfg else ARMS[cfg.name]()

    def translation(xyz):
        T = np.eye(4)
        T[:3, 3] = np.asarray(list(xyz), float)
        return T

    hand = Payload(float(cfg.hand.mass), tuple(float(c) for c in cfg.hand.com), None,
                   str(cfg.hand.name))  # fmt: skip
    return ArmSetup(
        name, spec, translation(cfg.task_origin), translation(cfg.flange_to_wrist), hand,
        tuple(float(w) for w in cfg.weights), float(cfg.max_step),
    )  # fmt: skip
