"""The ``grasps`` dataset: a plan's top grasps as a versioned, checked table.

Each :func:`save_grasps` publishes a new immutable version ``grasps@1.0.N`` (the next free
patch; an existing version is never touched), source ``simulated`` (the grasps were closed and
scored in simulation), with the plan's arguments as provenance config.
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa

from taskgrasp import paths
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.refs import Version
from taskgrasp.data.schemas import GRASPS

__all__ = ["grasps_table", "save_grasps"]


def grasps_table(results) -> pa.Table:
    """Rows of the ``grasps`` schema for one or more :class:`PlanResult`."""
    rows = {f.name: [] for f in GRASPS}
    for r in results:
        k0 = r.task_wrenches.k0 if r.task_wrenches is not None else np.nan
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
                evaluations=r.n_evaluations,
            )  # fmt: skip
            for k, v in values.items():
                rows[k].append(v)
    return pa.Table.from_pydict(rows, schema=GRASPS)


def save_grasps(store, results, *, name: str = "grasps", code_commit: str | None = None):
    """Publish the grasps of ``results`` (PlanResult or list) as the next ``name@1.0.N``."""
    results = results if isinstance(results, list | tuple) else [results]
    versions = [v for v in store.versions(name) if (v.major, v.minor) == (1, 0)]
    version = Version(1, 0, max(v.patch for v in versions) + 1) if versions else Version(1, 0, 0)
    provenance = Provenance(
        generator="taskgrasp.planning.plan",
        source="simulated",
        config={"plans": [r.config for r in results]},
        seed=results[0].config.get("seed"),
        code_commit=code_commit or paths.code_commit(),
        licence="MIT",
    )
    card = paths.project_root() / "datasets" / "grasps" / "README.md"
    return store.write(
        name,
        version,
        grasps_table(results),
        kind="grasps",
        provenance=provenance,
        card=card.read_text(encoding="utf-8") if card.is_file() else None,
    )
