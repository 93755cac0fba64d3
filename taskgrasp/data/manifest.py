"""The manifest of a dataset version (``meta/info.json``): schema, files, checksums, provenance."""

from __future__ import annotations

import base64
import hashlib
import json
import warnings
from dataclasses import asdict, dataclass, field
from typing import Any

import pyarrow as pa

from .errors import DatasetFormatError, DatasetIntegrityError, UnverifiedManifestWarning
from .refs import Version

#: Layout/format version of ``info.json`` written by this taskgrasp. Bump on incompatible change.
FORMAT_VERSION = 1

#: Where the data came from. Synthetic and simulated data must never pass as recorded data.
SOURCES = ("synthetic", "simulated", "recorded", "imported")


@dataclass(frozen=True)
class Provenance:
    """How a dataset version was made.

    Parameters
    ----------
    generator : str
        What produced the rows, e.g. ``"glove_synthetic"`` (a recipe builder) or
        ``"import-glove"``.
    source : str
        One of :data:`SOURCES`.
    config : dict
        The generator's resolved parameters (JSON-serialisable).
    seed : int or None
        Seed of the random generator, if any.
    code_commit : str
        Git commit of the code that wrote the version (``"unknown"`` outside a checkout;
        suffixed ``+dirty`` when the work tree had uncommitted changes).
    licence : str or None
        Licence of the data (required in spirit for imported data).
    created_at : str
        ISO 8601 UTC time of writing. Not part of the content digest.
    """

    generator: str
    source: str
    config: dict[str, Any] = field(default_factory=dict)
    seed: int | None = None
    code_commit: str = "unknown"
    licence: str | None = None
    created_at: str = ""

    def __post_init__(self):
        if self.source not in SOURCES:
            raise ValueError(
                f"provenance source {self.source!r} is not one of {', '.join(SOURCES)}"
            )


@dataclass(frozen=True)
class FileEntry:
    """One file of a version: path relative to the version folder, sha256, size, rows."""

    path: str
    sha256: str
    size: int
    rows: int | None = None


def schema_to_json(schema: pa.Schema) -> dict[str, Any]:
    """A readable description of ``schema`` plus its exact Arrow IPC serialisation."""
    return {
        "fields": [{"name": f.name, "type": str(f.type), "nullable": f.nullable} for f in schema],
        "arrow_ipc_base64": base64.b64encode(schema.serialize().to_pybytes()).decode("ascii"),
    }


def schema_from_json(description: dict[str, Any]) -> pa.Schema:
    """Inverse of :func:`schema_to_json` (from the exact IPC bytes)."""
    raw = base64.b64decode(description["arrow_ipc_base64"])
    return pa.ipc.read_schema(pa.py_buffer(raw))


def content_digest(schema: pa.Schema, data_files: list[FileEntry]) -> str:
    """sha256 over the schema and the ordered (path, sha256, rows) of the data files.

    Provenance (time, commit) is left out, so the same recipe built twice with the same
    libraries gives the same digest.
    """
    canonical = json.dumps(
        {
            "schema": schema_to_json(schema)["fields"],
            "files": [[f.path, f.sha256, f.rows] for f in data_files],
        },
        sort_keys=True,
        separators=(",", ":"),
    )
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


def manifest_checksum(body: dict[str, Any]) -> str:
    """sha256 over the canonical JSON of every entry of ``info.json`` but ``manifest_sha256``.

    It covers what the content digest leaves out (provenance, counts, meta files, the digest
    itself), so a hand edit of any of them is caught on every read, while the content digest
    stays the same for the same recipe built twice.
    """
    rest = {k: v for k, v in body.items() if k != "manifest_sha256"}
    canonical = json.dumps(rest, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


def _check_object(body: Any, where: str) -> None:
    if not isinstance(body, dict):
        kind = {list: "array", str: "string", int: "number", float: "number"}.get(type(body))
        raise DatasetFormatError(
            f"{where} holds a JSON {kind or type(body).__name__}, not an object; the version "
            "is damaged: restore info.json from a copy or rebuild the version"
        )


def _check_body(body: dict[str, Any], where: str) -> None:
    """Raise naming ``where`` unless the checksum and the row counts of ``body`` agree."""
    recorded = body.get("manifest_sha256")
    if recorded is None:
        warnings.warn(
            f"{where} has no manifest_sha256 (written before it existed): its provenance and "
            "counts are not checked; rebuild it as a new version to add one",
            UnverifiedManifestWarning,
            stacklevel=3,
        )
    elif recorded != manifest_checksum(body):
        raise DatasetIntegrityError(
            f"{where} fails its manifest_sha256 check: info.json was edited (provenance, "
            "counts, checksums or file list); restore it from a copy or rebuild the version",
            where,
        )
    files = body.get("data_files")
    if not isinstance(files, list) or not all(isinstance(f, dict) for f in files):
        return  # garbled: reported by the parser
    rows = [f.get("rows") for f in files]
    if all(isinstance(r, int) for r in rows):
        total = sum(rows)
        if body.get("num_rows") != total:
            raise DatasetIntegrityError(
                f"{where}: num_rows is {body.get('num_rows')!r} but its data files hold {total} "
                "rows: info.json was edited; restore it from a copy or rebuild the version",
                where,
            )


@dataclass(frozen=True)
class Manifest:
    """Parsed ``meta/info.json`` of one dataset version."""

    name: str
    version: str
    kind: str
    schema: pa.Schema
    num_rows: int
    data_files: tuple[FileEntry, ...]
    meta_files: tuple[FileEntry, ...]
    digest: str
    provenance: Provenance
    format_version: int = FORMAT_VERSION

    @property
    def ref(self) -> str:
        """``name@version``."""
        return f"{self.name}@{self.version}"

    @property
    def version_obj(self) -> Version:
        """The version as a :class:`~taskgrasp.data.refs.Version`."""
        return Version.parse(self.version)

    @property
    def data_bytes(self) -> int:
        """Total size of the Parquet files in bytes."""
        return sum(f.size for f in self.data_files)

    def to_json(self) -> str:
        """Serialise as the text of ``info.json``."""
        body = {
            "name": self.name,
            "version": self.version,
            "kind": self.kind,
            "format_version": self.format_version,
            "num_rows": self.num_rows,
            "digest": self.digest,
            "schema": schema_to_json(self.schema),
            "data_files": [asdict(f) for f in self.data_files],
            "meta_files": [asdict(f) for f in self.meta_files],
            "provenance": asdict(self.provenance),
        }
        body["manifest_sha256"] = manifest_checksum(body)
        return json.dumps(body, indent=2, sort_keys=False) + "\n"

    @classmethod
    def from_json(cls, text: str, where: str) -> Manifest:
        """Parse the text of ``info.json`` found at ``where`` (used in error messages)."""
        try:
            body = json.loads(text)
        except json.JSONDecodeError as err:
            raise DatasetFormatError(
                f"{where} is not valid JSON ({err}); the version is damaged: rebuild it "
                "under a new version number or restore it from a copy"
            ) from None
        _check_object(body, where)
        found = body.get("format_version")
        if found != FORMAT_VERSION:
            raise DatasetFormatError(
                f"{where} was written in format {found}; this taskgrasp reads format "
                f"{FORMAT_VERSION}. Rebuild the dataset with this taskgrasp, or install the "
                "taskgrasp release that wrote it"
            )
        _check_body(body, where)
        try:
            return cls(
                name=body["name"],
                version=body["version"],
                kind=body["kind"],
                schema=schema_from_json(body["schema"]),
                num_rows=int(body["num_rows"]),
                data_files=tuple(FileEntry(**f) for f in body["data_files"]),
                meta_files=tuple(FileEntry(**f) for f in body["meta_files"]),
                digest=body["digest"],
                provenance=Provenance(**body["provenance"]),
                format_version=found,
            )
        except (KeyError, TypeError, ValueError, pa.ArrowInvalid) as err:
            raise DatasetFormatError(
                f"{where} lacks or garbles a required entry ({err!r}); the version is damaged"
            ) from None
