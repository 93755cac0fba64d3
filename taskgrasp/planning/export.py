"""Export a ``grasps`` dataset version for execution elsewhere: JSON in the object and file frames.

    taskgrasp grasps export grasps@1.1.0 --out grasps.json

Per grasp: the hand and its joint values by name, the wrist pose in the object frame
(``T_object_wrist``) and in the mesh file's frame (``T_file_wrist = T_file_object @
T_object_wrist``), each as a 4 x 4 matrix and as position + scalar-last quaternion, the contacts
(points, inward normals, hand links) in both frames, and the scores. Units and frame
conventions are written into the file itself (:data:`CONVENTIONS`).

Only ``grasps`` 1.1 versions record the file frame; a 1.0 version is refused with the fix.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from taskgrasp.data.refs import DatasetRef

from .thumb import PlanningInputError

__all__ = ["CONVENTIONS", "EXPORT_FORMAT", "export_grasps", "export_records", "pose_record"]

#: Identifier of the layout written by :func:`export_grasps`.
EXPORT_FORMAT = "taskgrasp.grasps/1"

#: Units and frame conventions, written into every exported file.
CONVENTIONS = {
    "units": {
        "length": "m",
        "angle": "rad (revolute joints); prismatic joints in m",
        "epsilon": "L1 epsilon of the grasp wrench space (unit contact forces, torque / "
        "characteristic length), dimensionless",
        "volume": "volume of the same grasp wrench space, dimensionless",
        "coverage": "task coverage Q(G, k0), fraction 0..1; null without a task",
        "k0": "N; null without a task",
        "effort": "motion effort Q_e; null when not computed or unreachable",
    },
    "frames": {
        "object": "origin at the centre of mass, axes along the principal axes of inertia "
        "(x = smallest moment)",
        "file": "the mesh file's own coordinates (its origin and axes), in metres (file "
        "coordinates times the import units); for a library object, its design frame",
        "wrist": "the hand model's base frame (the wrist)",
        "T_a_b": "4x4 homogeneous transform, row-major nested lists: p_a = T_a_b @ p_b",
        "quaternion_xyzw": "unit quaternion of the rotation of T_a_b, scalar last (x, y, z, w)",
        "normals": "unit contact normals pointing into the object",
    },
    "null": "a value that was not computed (JSON has no NaN)",
}


def _finite(x):
    """A float, or None for NaN (JSON has no NaN)."""
    x = float(x)
    return None if math.isnan(x) else x


def pose_record(T: np.ndarray) -> dict:
    """A pose as JSON: ``matrix`` (4 x 4 row-major lists), ``position`` (3,) m and
    ``quaternion_xyzw`` (4,) scalar last."""
    T = np.asarray(T, float)
    return {
        "matrix": T.tolist(),
        "position": T[:3, 3].tolist(),
        "quaternion_xyzw": Rotation.from_matrix(T[:3, :3]).as_quat().tolist(),
    }


def _transform(T: np.ndarray, points: np.ndarray, normals: np.ndarray):
    points = np.asarray(points, float).reshape(-1, 3)
    normals = np.asarray(normals, float).reshape(-1, 3)
    return points @ T[:3, :3].T + T[:3, 3], normals @ T[:3, :3].T


def _rows(values) -> list:
    """(n, 3) nested lists of floats."""
    return np.asarray(values, float).reshape(-1, 3).tolist()


def _check_version(manifest) -> None:
    if manifest.kind != "grasps":
        raise PlanningInputError(f"{manifest.ref} is a {manifest.kind} dataset, not grasps; "
                                 "give a grasps version (taskgrasp grasps list)")  # fmt: skip
    if "T_file_object" not in manifest.schema.names:
        raise PlanningInputError(
            f"{manifest.ref} was written before grasps 1.1 and records no mesh file frame; "
            "plan the object again (taskgrasp plan ...) to get a grasps@1.1.N version"
        )


def export_records(rows: list[dict]) -> list[dict]:
    """One JSON record per ``grasps`` 1.1 row (a dict of column -> Python value)."""
    out = []
    for r in rows:
        T_ow = np.asarray(r["T_object_wrist"], float).reshape(4, 4)
        T_fo = np.asarray(r["T_file_object"], float).reshape(4, 4)
        T_fw = T_fo @ T_ow
        p_o, n_o = r["contact_points"], r["contact_normals"]
        p_f, n_f = _transform(T_fo, p_o, n_o)
        out.append(
            {
                "hand": r["hand"],
                "object": r["object"],
                "object_ref": r["object_ref"],
                "mesh_digest": r["mesh_digest"],
                "mesh_path": r["mesh_path"],
                "task": r["task"],
                "grasp_type": r["grasp_type"],
                "planner": r["planner"],
                "rank_by": r["rank_by"],
                "rank": r["rank"],
                "scores": {
                    "epsilon": _finite(r["epsilon"]),
                    "volume": _finite(r["volume"]),
                    "coverage": _finite(r["coverage"]),
                    "k0": _finite(r["k0"]),
                    "effort": _finite(r["effort"]),
                    "force_closure": bool(r["force_closure"]),
                    "palm_contact": bool(r["palm_contact"]),
                },
                "joints": {
                    "names": list(r["joint_names"]),
                    "q": [float(v) for v in r["q"]],
                    "q_start": [float(v) for v in r["q_start"]],
                },
                "T_file_object": pose_record(T_fo),
                "T_object_wrist": pose_record(T_ow),
                "T_file_wrist": pose_record(T_fw),
                "contacts": {
                    "links": list(r["contact_links"]),
                    "object": {"points": _rows(p_o), "normals": _rows(n_o)},
                    "file": {"points": p_f.tolist(), "normals": n_f.tolist()},
                },
            }
        )
    return out


def export_grasps(store, ref: str, out: str | Path | None = None, *, fmt: str = "json") -> dict:
    """The grasps of ``ref`` as a JSON document, written to ``out`` when given.

    Parameters
    ----------
    store : DatasetStore
    ref : str
        ``grasps@1.1.N`` (or ``grasps`` for the newest version, or another name of kind grasps).
    out : str or Path, optional
        File to write (UTF-8 JSON, indented).
    fmt : {"json"}
        Output format.

    Returns
    -------
    dict
        ``format``, ``dataset``, ``digest``, ``source``, ``conventions``, ``grasps`` (list).

    Raises
    ------
    PlanningInputError
        A format other than json, a dataset that is not grasps, or a 1.0 version.
    DatasetError
        An unknown or damaged version.
    """
    if fmt != "json":
        raise PlanningInputError(f"export format {fmt!r} is not supported; formats: json")
    DatasetRef.parse(ref)  # a malformed ref fails here with the store's message
    manifest = store.manifest(store.resolve(ref))
    _check_version(manifest)
    table = store.load(manifest.ref)
    doc = {
        "format": EXPORT_FORMAT,
        "dataset": manifest.ref,
        "digest": manifest.digest,
        "source": manifest.provenance.source,
        "note": "SIMULATED grasps: closed and scored in taskgrasp's contact simulation, not "
        "executed on a robot",
        "conventions": CONVENTIONS,
        "grasps": export_records(table.to_pylist()),
    }
    if out is not None:
        out = Path(out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n", encoding="utf-8")
    return doc
