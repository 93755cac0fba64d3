"""``taskgrasp objects import|list|show``: your own objects as stored, versioned datasets.

    taskgrasp objects import scans/drill.obj --name my_drill --mass 1.2 --licence CC-BY-4.0
    taskgrasp objects import robot/mug.urdf --decompose coacd
    taskgrasp objects list
    taskgrasp objects show my_drill

An imported object is stored as ``object_<name>`` in the dataset store (``--root``), so later
commands find it by name (``taskgrasp plan object=my_drill``). ``--decompose auto`` (default)
splits a concave single-part mesh into convex parts (CoACD) when its hull holds over 20 % extra
volume; ``hull`` keeps the hull (with a warning); ``vhacd`` uses pybullet's V-HACD.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np

from taskgrasp import paths
from taskgrasp.data.store import DatasetStore

from .decompose import hull_excess
from .library import BUILDERS, get_object
from .mesh_import import DECOMPOSE_CHOICES, UNITS
from .model import ObjectModel
from .stored import import_file, load_stored_object, resolve_object, store_object, stored_objects

__all__ = ["add_objects_parser"]


def _store(args) -> DatasetStore:
    return DatasetStore(args.root)


def _warn_one_line(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"taskgrasp: warning: {message}", file=sys.stderr)


def cmd_import(args) -> int:
    kwargs = {"name": args.name, "mass": args.mass, "density": args.density,
              "decompose": args.decompose, "licence": args.licence}  # fmt: skip
    if Path(args.path).suffix.lower() == ".urdf":
        if args.link:
            kwargs["link"] = args.link
    else:
        kwargs["units"] = args.units
    with warnings.catch_warnings():
        warnings.showwarning = _warn_one_line
        warnings.simplefilter("always", UserWarning)
        obj = import_file(args.path, **kwargs)
    store = _store(args)
    before = {str(v) for v in store.versions(f"object_{obj.name}")}
    manifest = store_object(
        store, obj, args.path, code_commit=paths.code_commit(), import_args=kwargs
    )
    state = "already stored as" if manifest.version in before else "stored as"
    info = obj.import_info
    print(
        f"{obj.name}: {state} {manifest.ref} in {store.uri}; mass {obj.mass:.4g} kg "
        f"({obj.mass_source}); {len(obj.parts)} collision parts ({info.get('collision')}, hull "
        f"excess {100 * info.get('hull_excess', float('nan')):.0f} %); digest "
        f"{manifest.provenance.config['mesh_digest'][:19]}"
    )
    print(f"use it with: taskgrasp plan object={obj.name} ...")
    return 0


def _row(obj: ObjectModel, source: str, ref: str) -> list:
    collision = obj.import_info.get("collision", "procedural")
    return [obj.name, source, f"{obj.mass:.4g}", len(obj.parts), collision,
            f"{100 * hull_excess(obj.mesh):.0f}", ref]  # fmt: skip


def cmd_list(args) -> int:
    from tabulate import tabulate

    store = _store(args)
    rows = [_row(get_object(n), "library", "-") for n in sorted(BUILDERS)]
    for name in stored_objects(store):
        obj = load_stored_object(store, name)
        rows.append(_row(obj, "imported", obj.dataset_ref))
    print(
        tabulate(
            rows,
            headers=["object", "source", "mass kg", "parts", "collision", "hull excess %", "ref"],
        )
    )
    n_stored = len(rows) - len(BUILDERS)
    print(
        f"{len(BUILDERS)} library objects, {n_stored} stored in {store.uri}; import one with: "
        "taskgrasp objects import PATH --name NAME"
    )
    return 0


def _matrix(m: np.ndarray, fmt: str) -> str:
    return "; ".join(" ".join(format(v, fmt) for v in row) for row in np.asarray(m))


def cmd_show(args) -> int:
    obj = resolve_object(_store(args), args.name)
    print(f"{obj.name}  ({obj.source}; {obj.dataset_ref or 'library object'})")
    print(f"mass: {obj.mass:.6g} kg ({obj.mass_source}); density {obj.density:.4g} kg/m^3; "
          f"volume {obj.volume * 1e6:.4g} cm^3")  # fmt: skip
    print(f"dimensions (object x, y, z): {_matrix([obj.dimensions * 1000], '.1f')} mm")
    print(f"inertia about the COM, object frame (kg m^2): {_matrix(obj.inertia, '.4e')}")
    print(f"collision parts: {len(obj.parts)} (hull excess {100 * hull_excess(obj.mesh):.0f} %)")
    print(f"T_file_object (row-major, m): {_matrix(obj.T_design_object, '.6g')}")
    print(f"digest: {obj.mesh_digest or '-'}  file: {obj.path or '-'}  licence: {obj.licence}")
    print(f"description: {obj.description}")
    return 0


def add_objects_parser(commands) -> None:
    """Register ``objects`` (import, list, show) on the ``taskgrasp`` command's sub-parsers."""
    root = argparse.ArgumentParser(add_help=False)
    root.add_argument(
        "--root",
        default=argparse.SUPPRESS,
        help="dataset store (default: the global --root)",
    )
    objects = commands.add_parser(
        "objects",
        help="import your own mesh/URDF objects; list and show objects",
        description=__doc__.split("\n\n", 1)[1],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = objects.add_subparsers(dest="action", required=True)
    imp = sub.add_parser("import", parents=[root], help="import a mesh or URDF file and store it")
    imp.add_argument("path", metavar="PATH", help="OBJ, STL, PLY, GLB or URDF file")
    imp.add_argument("--name", help="object name (default: the file name); not a library name")
    mass = imp.add_mutually_exclusive_group()
    mass.add_argument("--mass", type=float, metavar="KG", help="mass in kg")
    mass.add_argument("--density", type=float, metavar="KGM3", help="density in kg/m^3")
    imp.add_argument("--units", choices=list(UNITS), default="m", help="units of the file")
    imp.add_argument("--decompose", choices=list(DECOMPOSE_CHOICES), default="auto",
                     help="collision parts of a single-part mesh (default auto)")  # fmt: skip
    imp.add_argument("--licence", metavar="TEXT", help="licence of the file, e.g. CC-BY-4.0")
    imp.add_argument("--link", help="URDF: the link to take when several have geometry")
    imp.set_defaults(func=cmd_import)
    sub.add_parser("list", parents=[root], help="library and stored objects").set_defaults(
        func=cmd_list
    )
    show = sub.add_parser("show", parents=[root], help="mass, inertia, parts, frame of NAME")
    show.add_argument("name", metavar="NAME[@VERSION]")
    show.set_defaults(func=cmd_show)
