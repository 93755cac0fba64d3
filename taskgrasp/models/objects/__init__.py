"""Object models: the procedural library, mesh/URDF import, stored objects, labels, datasets.

``OBJECTS[name]()`` builds a library object (cached: the same :class:`ObjectModel` object is
returned on later calls; treat it as read-only).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pyarrow as pa

from taskgrasp.data.schemas import OBJECT_SET

from .decompose import HULL_EXCESS_WARN, compare_decompositions, hull_excess
from .label_datasets import labels_table
from .labels import label_object
from .library import BUILDERS, PRIMITIVES, TABLE4, TASK_TOOLS, category, get_object
from .mesh_import import ConvexHullWarning, MassValueError, import_object
from .model import (
    MeshFormatError,
    MeshUnitsError,
    NonManifoldError,
    NotWatertightError,
    ObjectModel,
    ObjectModelError,
    ZeroVolumeError,
    mass_properties,
)
from .stored import (
    ObjectNameError,
    UnknownObjectError,
    load_stored_object,
    resolve_object,
    store_object,
    stored_objects,
)
from .urdf_import import InertiaMismatchWarning, UrdfError, import_urdf

__all__ = [
    "HULL_EXCESS_WARN",
    "OBJECTS",
    "PRIMITIVES",
    "TABLE4",
    "TASK_TOOLS",
    "ConvexHullWarning",
    "InertiaMismatchWarning",
    "MassValueError",
    "MeshFormatError",
    "MeshUnitsError",
    "NonManifoldError",
    "NotWatertightError",
    "ObjectModel",
    "ObjectModelError",
    "ObjectNameError",
    "UnknownObjectError",
    "UrdfError",
    "ZeroVolumeError",
    "compare_decompositions",
    "get_object",
    "hull_excess",
    "import_object",
    "import_urdf",
    "load_stored_object",
    "mass_properties",
    "object_set_table",
    "resolve_object",
    "store_object",
    "stored_objects",
    "thumb_placements_table",
]


def _factory(name: str) -> Callable[[], ObjectModel]:
    return lambda: get_object(name)


#: Library objects by name: ``OBJECTS["mug"]()`` -> :class:`ObjectModel`.
OBJECTS: dict[str, Callable[[], ObjectModel]] = {name: _factory(name) for name in BUILDERS}


def _vec(rows: list, width: int) -> pa.FixedSizeListArray:
    flat = np.asarray(rows, dtype=np.float64).reshape(-1)
    return pa.FixedSizeListArray.from_arrays(pa.array(flat, pa.float64()), width)


def _names(params: dict[str, Any]) -> list[str]:
    names = list(params.get("objects") or OBJECTS)
    unknown = [n for n in names if n not in OBJECTS]
    if unknown:
        raise ValueError(f"objects {unknown} are not in the library; known: {', '.join(OBJECTS)}")
    return names


def object_set_table(params: dict[str, Any], rng: np.random.Generator) -> pa.Table:
    """Rows of the ``object_set`` dataset: one per library object (``params['objects']``)."""
    del rng  # procedural objects are deterministic
    models = [get_object(n) for n in _names(params)]
    columns = {
        "name": [m.name for m in models],
        "category": [category(m.name) for m in models],
        "dimensions": _vec([m.dimensions for m in models], 3),
        "mass": [m.mass for m in models],
        "volume": [m.volume for m in models],
        "density": [m.density for m in models],
        "inertia": _vec([m.inertia for m in models], 9),
        "characteristic_length": [m.characteristic_length for m in models],
        "n_faces": [len(m.mesh.faces) for m in models],
        "n_parts": [len(m.parts) for m in models],
        "source": [m.source for m in models],
        "mass_source": [m.mass_source for m in models],
        "description": [m.description for m in models],
    }
    return pa.Table.from_pydict(columns, schema=OBJECT_SET)


def thumb_placements_table(params: dict[str, Any], rng: np.random.Generator) -> pa.Table:
    """Rows of the ``thumb_placements`` dataset: labels of each object, drawn from ``rng``."""
    return labels_table([label_object(get_object(name), rng) for name in _names(params)])
