"""``taskgrasp grasps list`` and ``taskgrasp grasps export REF [--format json] [--out FILE]``.

    taskgrasp grasps list
    taskgrasp grasps export grasps@1.1.0 --out my_drill_grasps.json

``export`` writes the grasps of one ``grasps`` version with the wrist pose in the object frame
and in the mesh file's frame, joint values by name, contacts and scores
(:mod:`taskgrasp.planning.export`); without ``--out`` the JSON goes to stdout.
"""

from __future__ import annotations

import json

from taskgrasp.data.refs import DatasetRef
from taskgrasp.data.store import DatasetStore

from .export import export_grasps
from .thumb import PlanningInputError

__all__ = ["add_grasps_parser", "cmd_grasps_export", "cmd_grasps_list"]


def _grasp_versions(store) -> list:
    """Manifests of every version of kind ``grasps`` in the store."""
    out = []
    for name in store.names():
        for version in store.versions(name):
            m = store.manifest(DatasetRef(name, version))
            if m.kind == "grasps":
                out.append(m)
    return out


def cmd_grasps_list(args) -> int:
    from tabulate import tabulate

    store = DatasetStore(args.root)
    rows = []
    for m in _grasp_versions(store):
        t = store.load(m.ref, columns=["object", "hand"])
        frame = "object + file" if "T_file_object" in m.schema.names else "object only"
        rows.append([m.ref, m.num_rows, ", ".join(sorted(set(t["object"].to_pylist()))),
                     ", ".join(sorted(set(t["hand"].to_pylist()))), frame,
                     m.provenance.created_at])  # fmt: skip
    if not rows:
        print(f"no grasps in {store.uri}; plan some with: taskgrasp plan object=mug hand=barrett")
        return 0
    print(tabulate(rows, headers=["dataset", "grasps", "objects", "hands", "frames", "created"]))
    return 0


def cmd_grasps_export(args) -> int:
    store = DatasetStore(args.root)
    if not _grasp_versions(store):
        raise PlanningInputError(
            f"no grasps in {store.uri}; plan some first: taskgrasp plan object=mug hand=barrett"
        )
    doc = export_grasps(store, args.ref, args.out, fmt=args.format)
    if args.out is None:
        print(json.dumps(doc, indent=1, allow_nan=False))
    else:
        print(f"exported {len(doc['grasps'])} grasps of {doc['dataset']} to {args.out} "
              "(object and mesh-file frames, metres; SIMULATED)")  # fmt: skip
    return 0


def add_grasps_parser(commands) -> None:
    """Register ``grasps`` (``list``, ``export``) on the ``taskgrasp`` command's sub-parsers."""
    p = commands.add_parser("grasps", help="list planned grasps, export them as JSON")
    sub = p.add_subparsers(dest="action", required=True)
    sub.add_parser("list", help="every grasps version in the store").set_defaults(
        func=cmd_grasps_list
    )
    ex = sub.add_parser(
        "export", help="one grasps version as JSON (object and mesh-file frames)",
        description=__doc__.split("\n\n", 2)[2],
    )  # fmt: skip
    ex.add_argument("ref", metavar="NAME[@VERSION]", help="e.g. grasps@1.1.0 (newest: grasps)")
    ex.add_argument("--format", default="json", choices=["json"], help="output format")
    ex.add_argument("--out", help="file to write (default: stdout)")
    ex.set_defaults(func=cmd_grasps_export)
