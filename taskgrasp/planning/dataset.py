"""The ``grasps`` dataset: a plan's top grasps as a versioned, checked table.

Each :func:`save_grasps` publishes a new immutable version ``grasps@1.1.N`` (the next free
patch; an existing version is never touched), source ``simulated`` (the grasps were closed and
scored in simulation), with the plan's arguments as provenance config. Each row records what
the grasp was planned on: the object's reference (``library:<name>`` for a library object, the
stored object's ``object_<name>@1.0.N`` for an imported one), the mesh file's sha256 digest
and path, and ``T_file_object`` (``p_file = T_file_object @ p_object``), so a grasp can be put
back in the mesh file's own frame (:mod:`taskgrasp.planning.export`).

Versions ``grasps@1.0.N`` (written before 1.1) keep their schema
(:data:`taskgrasp.data.schemas.GRASPS_1_0`) and still load; they record the object frame only.
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa

from taskgrasp import paths
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.schemas import GRASPS
from taskgrasp.models.hands import HANDS

from .thumb import PlanningInputError

__all__ = ["GRASPS_VERSION", "grasps_table", "object_identity", "publish_grasps", "save_grasps"]

#: ``(major, minor)`` of the versions :func:`save_grasps` publishes.
GRASPS_VERSION = (1, 1)
#: Hand registry keys by model name.
_HAND_KEYS = {"barrett_bh8_280": "barrett", "shadow_hand": "shadow", "parallel_jaw": "parallel_jaw"}


def object_identity(obj) -> dict:
    """What a grasps row records about the object a plan used.

    Parameters
    ----------
    obj : ObjectModel

    Returns
    -------
    dict
        ``object_ref`` (the stored object's ``dataset_ref``, else ``library:<name>`` for a
        procedural library object, else ``file:<path>`` for an imported model not stored),
        ``mesh_digest`` (None for library objects), ``mesh_path`` (None for library objects)
        and ``T_file_object`` (16 floats, row-major; the design frame of a library object).
    """
    if obj.dataset_ref:
        ref = obj.dataset_ref
    elif obj.source == "imported":
        ref = f"file:{obj.path}"
    else:
        ref = f"library:{obj.name}"
    return dict(
        object_ref=ref,
        mesh_digest=obj.mesh_digest,
        mesh_path=obj.path,
        T_file_object=np.asarray(obj.T_design_object, float).ravel().tolist(),
    )


def _joint_names(hand_model_name: str, cache: dict) -> list[str]:
    if hand_model_name not in cache:
        key = _HAND_KEYS.get(hand_model_name)
        if key is None:
            raise PlanningInputError(f"hand model {hand_model_name!r} is unknown; hand models: "
                                     f"{', '.join(_HAND_KEYS)}")  # fmt: skip
        cache[hand_model_name] = list(HANDS[key]().joint_names)
    return cache[hand_model_name]


def _plan_object(result, obj):
    """The ObjectModel a plan used: ``obj``, else ``result.obj`` (plan() always sets it)."""
    obj = obj if obj is not None else result.obj
    if obj is None:
        raise PlanningInputError(
            f"grasps of {result.object!r}: the plan result carries no object model, so the "
            "grasps dataset cannot tell which mesh they were planned on; pass obj=<the "
            "ObjectModel> to save_grasps"
        )
    return obj


def grasps_table(results, objects=None) -> pa.Table:
    """Rows of the ``grasps`` schema (1.1) for one or more :class:`PlanResult`.

    ``objects`` (one ObjectModel per result, or None) as in :func:`save_grasps`.
    """
    objects = objects if objects is not None else [None] * len(results)
    if len(objects) != len(results):
        raise ValueError(f"{len(results)} plan results but {len(objects)} objects; give one "
                         "ObjectModel per result")  # fmt: skip
    rows = {f.name: [] for f in GRASPS}
    names: dict = {}
    for r, obj in zip(results, objects, strict=True):
        k0 = r.task_wrenches.k0 if r.task_wrenches is not None else np.nan
        identity = object_identity(_plan_object(r, obj))
        for g in r.grasps:
            m = g.meta
            c = g.contacts
            values = dict(
                object=g.object, hand=g.hand, task=g.task, grasp_type=g.grasp_type,
                planner=r.planner, rank_by=r.rank, rank=g.rank, label=g.label,
                thumb_sign=int(m.get("sign", 0)), pitch=float(m.get("pitch", np.nan)),
                flexion=float(m.get("flexion", np.nan)), spread=float(m.get("spread", np.nan)),
                T_object_wrist=np.asarray(g.T_object_wrist, float).ravel().tolist(),
                q_start=np.asarray(g.q_start, float).tolist(), q=np.asarray(g.q, float).tolist(),
                epsilon=g.epsilon, volume=g.volume, coverage=g.coverage, k0=k0, effort=g.effort,
                force_closure=g.force_closure, palm_contact=g.palm_contact,
                contact_points=c.points.tolist(), contact_normals=c.normals.tolist(),
                contact_links=list(c.links), evaluation=g.evaluation,
                evaluations=r.n_evaluations, joint_names=_joint_names(g.hand, names),
                **identity,
            )  # fmt: skip
            for k, v in values.items():
                rows[k].append(v)
    return pa.Table.from_pydict(rows, schema=GRASPS)


def save_grasps(
    store, results, *, obj=None, name: str = "grasps", code_commit: str | None = None
):  # fmt: skip
    """Publish the grasps of ``results`` (PlanResult or list) as the next ``name@1.1.N``.

    Parameters
    ----------
    store : DatasetStore
    results : PlanResult or list of PlanResult
    obj : ObjectModel or list of ObjectModel, optional
        The object each plan used (one per result). Default: the result's ``obj`` attribute
        when it has one, else the library object of its name; an object that is neither
        (an imported mesh) must be given.
    name : str
        Dataset name.
    code_commit : str, optional
        Recorded in the provenance (default: this checkout's commit).

    Returns
    -------
    Manifest
    """
    results = list(results) if isinstance(results, list | tuple) else [results]
    objects = None if obj is None else list(obj) if isinstance(obj, list | tuple) else [obj]
    return publish_grasps(store, grasps_table(results, objects), [r.config for r in results],
                          name=name, code_commit=code_commit)  # fmt: skip


def publish_grasps(
    store, table: pa.Table, plans: list[dict], *, name: str = "grasps", code_commit=None
):  # fmt: skip
    """Publish a :func:`grasps_table` (of plans made elsewhere, e.g. in worker processes) as
    the next ``name@1.1.N``; ``plans`` are the plans' configs (``PlanResult.config``), kept in
    the provenance. Returns the Manifest."""
    provenance = Provenance(
        generator="taskgrasp.planning.plan",
        source="simulated",
        config={"plans": plans},
        seed=plans[0].get("seed") if plans else None,
        code_commit=code_commit or paths.code_commit(),
        licence="MIT",
    )
    card = paths.project_root() / "datasets" / "grasps" / "README.md"
    card_text = card.read_text(encoding="utf-8") if card.is_file() else None
    return store.write_next(name, GRASPS_VERSION, table, kind="grasps", provenance=provenance,
                            card=card_text)  # fmt: skip
