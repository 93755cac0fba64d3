"""Imported objects as versioned datasets, so every later command finds them by name.

An object imported from a file is stored as the dataset ``object_<name>`` (kind
``imported_object``, schema :data:`taskgrasp.data.schemas.IMPORTED_OBJECT`, provenance source
``imported``): the original file bytes and sha256, the surface and collision parts in the file
frame (metres), ``T_file_object``, mass and inertia with their source, and how the parts were
made. Versions are immutable: storing the same content again returns the existing version,
different content becomes the next ``1.0.N``.

:func:`resolve_object` turns what a user types into a model: a library name (``mug``), a
stored name (``my_drill`` or ``my_drill@1.0.1``), or a path to a mesh/URDF file (imported,
stored under its name, returned). A stored object may not take a library object's name: the
library hammer's labels and task wrenches would silently be used for another mesh.
"""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pyarrow as pa
import trimesh

from taskgrasp.data.errors import DatasetIntegrityError, DatasetNotFoundError
from taskgrasp.data.manifest import Manifest, Provenance
from taskgrasp.data.refs import DatasetRef, Version
from taskgrasp.data.schemas import IMPORTED_OBJECT
from taskgrasp.data.store import DatasetStore

from .library import BUILDERS, get_object
from .mesh_import import FORMATS, check_mesh_path, import_object
from .model import ObjectModel, ObjectModelError, make_object_model
from .urdf_import import import_urdf

#: Dataset kind and name prefix of stored objects.
KIND = "imported_object"
PREFIX = "object_"
#: File extensions :func:`resolve_object` imports (meshes and URDF).
IMPORTABLE = (*FORMATS, "urdf")
#: Dataset names (without the prefix) taken by other datasets: ``object_set``.
_RESERVED = {"set"}
_NAME = re.compile(r"^[a-z][a-z0-9_]{0,55}$")


class ObjectNameError(ObjectModelError):
    """An object name that cannot be stored (a library name, or not a valid dataset name)."""


class UnknownObjectError(ObjectModelError):
    """A name that is neither a library object, a stored object nor a file."""


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def check_object_name(name: str) -> str:
    """``name`` if it can be a stored object's name, else an :class:`ObjectNameError`."""
    if name in BUILDERS:
        raise ObjectNameError(
            f"name {name!r} is a library object; pass --name my_{name} (import_object(..., "
            f"name='my_{name}')): a stored object must not shadow the library's {name}, whose "
            "labels and task wrenches belong to another mesh"
        )
    if name in _RESERVED or not _NAME.match(name):
        raise ObjectNameError(
            f"object name {name!r} cannot be stored; expected lower-case letters, digits and "
            f"underscores starting with a letter, at most 56 characters, not {sorted(_RESERVED)}"
            f". Fix: pass --name {suggest_name(name)}"
        )
    return name


def sanitize_name(stem: str) -> str:
    """A dataset-safe name made from a file stem (``Power-Drill`` -> ``power_drill``)."""
    name = re.sub(r"[^a-z0-9_]+", "_", stem.lower()).strip("_") or "object"
    return (name if name[0].isalpha() else f"obj_{name}")[:56]


def suggest_name(stem: str) -> str:
    """A storable name for a stem: sanitised, ``my_`` in front of a library/reserved name."""
    name = sanitize_name(stem)
    return f"my_{name}"[:56] if name in BUILDERS or name in _RESERVED else name


def dataset_name(name: str) -> str:
    """The dataset that holds object ``name``: ``object_<name>``."""
    return PREFIX + name


# -- files -----------------------------------------------------------------------------------


def _files(obj: ObjectModel, path: Path) -> tuple[bytes, list[dict]]:
    """The file's bytes and, for a URDF, the mesh files it references (path relative to it)."""
    data = path.read_bytes()
    extra: dict[str, dict] = {}
    info = obj.import_info
    for element in [*info.get("visual", []), *info.get("collision_elements", [])]:
        file = element.get("file")
        if not file:
            continue
        file = Path(file)
        try:
            key = file.resolve().relative_to(path.resolve().parent).as_posix()
        except ValueError:
            key = file.name
        if key not in extra:
            raw = file.read_bytes()
            extra[key] = {"name": key, "bytes": raw, "sha256": _sha256(raw)}
    return data, [extra[k] for k in sorted(extra)]


def files_digest(file_sha256: str, extra: list[dict]) -> str:
    """``sha256:<hex>`` of the file, or for a URDF with mesh files of the list of all files."""
    if not extra:
        return f"sha256:{file_sha256}"
    listing = [["", file_sha256], *[[f["name"], f["sha256"]] for f in extra]]
    return "sha256:" + _sha256(json.dumps(listing, separators=(",", ":")).encode())


# -- table -----------------------------------------------------------------------------------


def _design_parts(obj: ObjectModel) -> list[trimesh.Trimesh]:
    parts = []
    for part in obj.parts:
        p = part.copy()
        p.apply_transform(obj.T_design_object)
        parts.append(p)
    return parts


def _jsonable(value):
    """JSON stand-in for bytes (their sha256) and numpy scalars (float)."""
    return _sha256(value) if isinstance(value, bytes) else float(value)


def _json(value) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"), default=_jsonable)


def object_table(obj: ObjectModel, path: Path, data: bytes, extra: list[dict]) -> pa.Table:
    """The one-row :data:`IMPORTED_OBJECT` table of an imported object."""
    if obj.design_mesh is None or not obj.import_info:
        raise ObjectModelError(
            f"object {obj.name}: has no design mesh or import record; expected a model from "
            "import_object or import_urdf (library objects are not stored)"
        )
    info = obj.import_info
    parts = _design_parts(obj)
    sha = _sha256(data)
    row = {
        "name": obj.name,
        "file_name": path.name,
        "file_format": info.get("format", path.suffix.lower().lstrip(".")),
        "file_bytes": data,
        "file_sha256": sha,
        "extra_files": extra,
        "mesh_digest": files_digest(sha, extra),
        "original_path": str(path.resolve()),
        "units": info.get("units", "m"),
        "surface_vertices": np.asarray(obj.design_mesh.vertices, float).tolist(),
        "surface_faces": np.asarray(obj.design_mesh.faces).tolist(),
        "part_vertices": [np.asarray(p.vertices, float).tolist() for p in parts],
        "part_faces": [np.asarray(p.faces).tolist() for p in parts],
        "T_file_object": np.asarray(obj.T_design_object, float).reshape(-1).tolist(),
        "mass": float(obj.mass),
        "inertia": np.asarray(obj.inertia, float).reshape(-1).tolist(),
        "mass_source": obj.mass_source,
        "decomposition": info.get("collision", "hull"),
        "decomposition_params": _json(info.get("collision_params", {})),
        "hull_excess": float(info.get("hull_excess", float("nan"))),
        "import_info": _json(info),
        "licence": obj.licence,
        "description": obj.description,
    }
    return pa.Table.from_pylist([row], schema=IMPORTED_OBJECT)


def _content_key(table: pa.Table) -> str:
    """sha256 of everything stored except where the file was found (same file, same object)."""
    row = table.drop_columns(["original_path"]).to_pylist()[0]
    digest = hashlib.sha256()
    for key in sorted(row):
        value = row[key]
        digest.update(key.encode())
        digest.update(value if isinstance(value, bytes) else _json(value).encode())
    return digest.hexdigest()


# -- store and load --------------------------------------------------------------------------


def store_object(
    store: DatasetStore,
    obj: ObjectModel,
    path: str | Path | None = None,
    *,
    code_commit: str = "unknown",
    card: str | None = None,
    import_args: dict | None = None,
) -> Manifest:
    """Store an imported object as the next version of ``object_<obj.name>``.

    Parameters
    ----------
    store : DatasetStore
    obj : ObjectModel
        From :func:`import_object` or :func:`import_urdf` (its ``import_info`` is stored).
    path : str or Path, optional
        The file it was imported from (default ``obj.path``); its bytes are stored.
    code_commit : str
        Recorded in the provenance.
    card : str, optional
        Markdown dataset card (default: a generated one).
    import_args : dict, optional
        The import's keyword arguments, recorded so :func:`resolve_object` can find this
        version for the same file and arguments without importing again.

    Returns
    -------
    Manifest
        The new version, or the existing one when the same content is already stored (same
        bytes, units, parts, mass, licence; the file's location does not count).
    """
    name = check_object_name(obj.name)
    path = Path(path if path is not None else obj.path or "")
    check_mesh_path(path, IMPORTABLE, what="object file")
    data, extra = _files(obj, path)
    table = object_table(obj, path, data, extra)
    key = _content_key(table)
    dataset = dataset_name(name)
    versions = store.versions(dataset)
    for version in versions:
        manifest = store.manifest(DatasetRef(dataset, version))
        if manifest.kind != KIND:
            raise ObjectNameError(
                f"dataset {dataset} in {store.uri} is a {manifest.kind} dataset, not an "
                f"object; pass --name {name}_object"
            )
        if manifest.provenance.config.get("content_key") == key:
            return manifest
    version = (
        Version(1, 0, 0)
        if not versions
        else Version(versions[-1].major, versions[-1].minor, versions[-1].patch + 1)
    )
    row = table.to_pylist()[0]
    provenance = Provenance(
        generator="objects-import",
        source="imported",
        config={
            "content_key": key,
            "file": row["original_path"],
            "mesh_digest": row["mesh_digest"],
            "units": row["units"],
            "decomposition": row["decomposition"],
            "decomposition_params": json.loads(row["decomposition_params"]),
            "mass": row["mass"],
            "mass_source": row["mass_source"],
            "import_args": _json(import_args or {}),
        },
        code_commit=code_commit,
        licence=obj.licence,
    )
    return store.write(
        dataset, version, table, kind=KIND, provenance=provenance, card=card or _card(obj, row)
    )


def _card(obj: ObjectModel, row: dict) -> str:
    return (
        f"# {dataset_name(obj.name)}\n\nObject `{obj.name}` imported from `{row['file_name']}` "
        f"({row['file_format']}, units {row['units']}), digest {row['mesh_digest']}.\n\n"
        f"- mass {obj.mass:.6g} kg ({obj.mass_source})\n"
        f"- {len(obj.parts)} collision parts: {row['decomposition']} (hull excess "
        f"{100 * row['hull_excess']:.0f} %)\n- licence: {obj.licence or 'not given'}\n"
        f"- {obj.description}\n\nImported data (a user's file), not simulated or recorded.\n"
    )


def _parse_ref(text: str) -> DatasetRef:
    name, sep, version = text.partition("@")
    if name.startswith(PREFIX):
        name = name[len(PREFIX) :]
    return DatasetRef(dataset_name(name), Version.parse(version) if sep else None)


def _mesh(vertices, faces) -> trimesh.Trimesh:
    return trimesh.Trimesh(
        np.asarray(vertices, float).reshape(-1, 3),
        np.asarray(faces, np.int64).reshape(-1, 3),
        process=False,
    )


def load_stored_object(store: DatasetStore, ref: str) -> ObjectModel:
    """Rebuild a stored object (``name`` = latest, or ``name@1.0.1``).

    The file bytes are checked against their sha256 and the digest; the rebuilt mass
    properties are checked against the stored ones (the same code rebuilds the same model).

    Returns
    -------
    ObjectModel
        With ``mesh_digest`` and ``dataset_ref`` (``object_<name>@<version>``) set.
    """
    parsed = _parse_ref(ref)
    if not store.versions(parsed.name):
        name = parsed.name[len(PREFIX) :]
        raise UnknownObjectError(
            f"no stored object {name!r} in {store.uri} (stored: "
            f"{', '.join(stored_objects(store)) or 'none'}); import it with: taskgrasp objects "
            f"import PATH --name {name}"
        )
    dref = store.resolve(parsed)
    manifest = store.manifest(dref)
    if manifest.kind != KIND:
        raise UnknownObjectError(
            f"{dref} is a {manifest.kind} dataset, not a stored object ({KIND})"
        )
    row = store.load(dref).to_pylist()[0]
    where = f"{dref} in {store.uri}"
    _verify_files(row, where)
    surface = _mesh(row["surface_vertices"], row["surface_faces"])
    parts = [_mesh(v, f) for v, f in zip(row["part_vertices"], row["part_faces"], strict=True)]
    model = make_object_model(
        row["name"],
        surface,
        mass=row["mass"],
        mass_source=row["mass_source"],
        source="imported",
        parts=parts,
        path=row["original_path"],
        licence=row["licence"],
        description=row["description"],
    )
    stored_t = np.asarray(row["T_file_object"]).reshape(4, 4)
    stored_i = np.asarray(row["inertia"]).reshape(3, 3)
    scale = max(float(np.abs(stored_i).max()), 1e-300)
    if not (
        np.allclose(model.T_design_object, stored_t, rtol=0, atol=1e-9)
        and np.allclose(model.inertia, stored_i, rtol=0, atol=1e-9 * scale)
    ):
        raise DatasetIntegrityError(
            f"{where}: the rebuilt frame/inertia differ from the stored T_file_object/inertia; "
            "the version was written by a taskgrasp that computes mass properties differently. "
            "Re-import the file: taskgrasp objects import " + row["original_path"],
            row["original_path"],
        )
    return replace(
        model,
        mesh_digest=row["mesh_digest"],
        dataset_ref=f"{dref.name}@{dref.version}",
        import_info=json.loads(row["import_info"]),
    )


def _verify_files(row: dict, where: str) -> None:
    if _sha256(row["file_bytes"]) != row["file_sha256"]:
        raise DatasetIntegrityError(
            f"{where}: the stored bytes of {row['file_name']} do not match their sha256; "
            "re-import the file", row["file_name"],
        )  # fmt: skip
    for f in row["extra_files"]:
        if _sha256(f["bytes"]) != f["sha256"]:
            raise DatasetIntegrityError(
                f"{where}: the stored bytes of {f['name']} do not match their sha256", f["name"]
            )
    digest = files_digest(row["file_sha256"], row["extra_files"])
    if digest != row["mesh_digest"]:
        raise DatasetIntegrityError(
            f"{where}: mesh_digest {row['mesh_digest']} is not the digest of the stored files "
            f"({digest}); re-import the file",
            row["file_name"],
        )


def stored_objects(store: DatasetStore) -> list[str]:
    """Names of the objects stored in ``store`` (without the ``object_`` prefix), sorted."""
    names = []
    for dataset in store.names():
        if not dataset.startswith(PREFIX):
            continue
        manifest = store.manifest(DatasetRef(dataset, store.versions(dataset)[-1]))
        if manifest.kind == KIND:
            names.append(dataset[len(PREFIX) :])
    return names


# -- resolve ---------------------------------------------------------------------------------


def looks_like_path(spec: str) -> bool:
    """True for a spec that names a file (a separator, or an importable extension)."""
    return "/" in spec or "\\" in spec or Path(spec).suffix.lower().lstrip(".") in IMPORTABLE


def import_file(path: str | Path, **import_kwargs) -> ObjectModel:
    """:func:`import_urdf` for ``.urdf``, else :func:`import_object`; name from the stem."""
    path = Path(path)
    kwargs = dict(import_kwargs)
    kwargs["name"] = check_object_name(kwargs.get("name") or sanitize_name(path.stem))
    if path.suffix.lower() == ".urdf":
        kwargs.pop("units", None)
        return import_urdf(path, **kwargs)
    return import_object(path, **kwargs)


def _stored_import(store: DatasetStore, path: Path, import_kwargs: dict) -> str | None:
    """The stored version made from this very mesh file with these arguments, if any.

    Mesh files only (a URDF's content includes the meshes it names: imported again, and
    :func:`store_object` then finds the identical version).
    """
    if not path.is_file() or path.suffix.lower() == ".urdf":
        return None
    name = import_kwargs.get("name") or sanitize_name(path.stem)
    if name in BUILDERS or not _NAME.match(name):
        return None
    digest, args = f"sha256:{_sha256(path.read_bytes())}", _json(import_kwargs)
    for version in reversed(store.versions(dataset_name(name))):
        manifest = store.manifest(DatasetRef(dataset_name(name), version))
        config = manifest.provenance.config
        if manifest.kind == KIND and (config.get("mesh_digest"), config.get("import_args")) == (
            digest,
            args,
        ):
            return f"{name}@{version}"
    return None


def resolve_object(store: DatasetStore, spec: str, **import_kwargs) -> ObjectModel:
    """The object a user names: library name, stored name[@version], or a mesh/URDF path.

    A path is imported (``import_kwargs``: ``name``, ``units``, ``mass``, ``density``,
    ``decompose``, ``licence``, ...), stored in ``store`` under its name (same content: the
    existing version) and loaded back, so later commands find it by name.

    Raises
    ------
    UnknownObjectError
        Neither a library name, a stored object nor a file; the message lists both kinds of
        names and how to import.
    """
    spec = str(spec).strip()
    if looks_like_path(spec) or Path(spec).is_file():
        known = _stored_import(store, Path(spec), import_kwargs)
        if known is not None:
            return load_stored_object(store, known)
        obj = import_file(spec, **import_kwargs)
        manifest = store_object(store, obj, spec, import_args=import_kwargs)
        return load_stored_object(store, manifest.ref)
    name, sep, _ = spec.partition("@")
    name = name[len(PREFIX) :] if name.startswith(PREFIX) and name != "object_set" else name
    if name in BUILDERS and not sep:
        return get_object(name)
    try:
        stored = stored_objects(store)
    except (OSError, DatasetNotFoundError):
        stored = []
    if name in stored:
        return load_stored_object(store, spec)
    raise UnknownObjectError(
        f"object {spec!r} is not a library object, a stored object in {store.uri} or a file; "
        f"library: {', '.join(sorted(BUILDERS))}; stored: {', '.join(stored) or 'none'}. "
        "Import a mesh with: taskgrasp objects import PATH --name NAME (or give the path)"
    )
