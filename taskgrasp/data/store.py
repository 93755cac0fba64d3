"""A store of immutable, versioned Parquet datasets on a local path or any pyarrow filesystem.

Layout of one version (close to LeRobot's)::

    <root>/<name>/v<MAJOR.MINOR.PATCH>/meta/info.json
    <root>/<name>/v<MAJOR.MINOR.PATCH>/meta/README.md          (the dataset card, optional)
    <root>/<name>/v<MAJOR.MINOR.PATCH>/data/chunk-000/file-000.parquet ...

On a local disk a version is written into a hidden staging folder next to it and published by
one rename, so a reader sees either the whole version or none of it; a crash mid-write leaves
only the staging folder, which listing ignores. Object stores have no atomic directory rename
(pyarrow copies object by object), so there the files are written in place and
``meta/info.json`` last: single-object writes are atomic, and a version counts only once its
``info.json`` exists. Loading checks the format version, every file's sha256 and size,
the row counts and the Arrow schema (types and fixed vector lengths).
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import os
import uuid
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path

import pyarrow as pa
import pyarrow.fs as pafs
import pyarrow.parquet as pq

from .errors import (
    DatasetExistsError,
    DatasetFormatError,
    DatasetIntegrityError,
    DatasetNotFoundError,
    DatasetSchemaError,
)
from .manifest import FileEntry, Manifest, Provenance, content_digest
from .refs import DatasetRef, Version, check_name
from .schemas import SCHEMAS, schema_for

#: Rows per Parquet file; a chunk folder holds at most FILES_PER_CHUNK files.
ROWS_PER_FILE = 500_000
FILES_PER_CHUNK = 1000
#: Fixed writer options: the same table always gives the same bytes (with the same pyarrow).
_PARQUET_OPTIONS = dict(compression="zstd", compression_level=3, row_group_size=100_000)

# One hashing thread runs beside pyarrow's decoder: sha256 releases the GIL on large buffers.
_HASHER = ThreadPoolExecutor(max_workers=1, thread_name_prefix="taskgrasp-sha256")


def _sha256(data: bytes | memoryview | pa.Buffer) -> str:
    return hashlib.sha256(memoryview(data)).hexdigest()


def check_table_schema(table: pa.Table, expected: pa.Schema, what: str) -> None:
    """Raise :class:`DatasetSchemaError` naming every way ``table`` differs from ``expected``.

    Parameters
    ----------
    table : pyarrow.Table
        The rows to write.
    expected : pyarrow.Schema
        The contract: names, order, types (incl. fixed list lengths) and nullability.
    what : str
        The dataset being written, for the message.
    """
    problems = []
    found = {f.name: f for f in table.schema}
    for f in expected:
        got = found.get(f.name)
        if got is None:
            problems.append(f"column {f.name!r} ({f.type}) is missing")
        elif not got.type.equals(f.type):
            problems.append(f"column {f.name!r} is {got.type}, expected {f.type}")
        elif not f.nullable and table.column(f.name).null_count:
            problems.append(f"column {f.name!r} has {table.column(f.name).null_count} nulls")
    extra = [n for n in table.schema.names if n not in expected.names]
    if extra:
        problems.append(f"unexpected columns {extra}")
    if not problems and table.schema.names != expected.names:
        problems.append(f"columns are in the order {table.schema.names}, expected {expected.names}")
    if problems:
        raise DatasetSchemaError(
            f"{what}: the table does not match its schema: {'; '.join(problems)}. Build the "
            "table with pyarrow.Table.from_arrays(..., schema=<the dataset's schema>)"
        )


def _utc_now() -> str:
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")


class DatasetStore:
    """Versioned datasets under ``root``.

    Parameters
    ----------
    root : str or os.PathLike
        A local folder, or a URI that :func:`pyarrow.fs.FileSystem.from_uri` understands
        (``file:///...``, ``s3://bucket/prefix``, ``gs://...``, ``hdfs://...``).
    filesystem : pyarrow.fs.FileSystem, optional
        Use this filesystem with ``root`` as a path inside it (e.g. an fsspec filesystem
        wrapped in :class:`pyarrow.fs.PyFileSystem`).
    """

    def __init__(self, root: str | os.PathLike, filesystem: pafs.FileSystem | None = None):
        root = os.fspath(root)
        if filesystem is not None:
            self.fs, self.root = filesystem, root.rstrip("/")
        elif "://" in root:
            self.fs, self.root = pafs.FileSystem.from_uri(root)
            self.root = self.root.rstrip("/")
        else:
            self.fs, self.root = pafs.LocalFileSystem(), Path(root).resolve().as_posix()
        self.uri = root

    # -- paths and listing -------------------------------------------------------------------

    def _join(self, *parts: str) -> str:
        return "/".join([self.root, *parts])

    def version_path(self, name: str, version: Version) -> str:
        """Path of a version folder inside the store's filesystem."""
        return self._join(name, version.folder)

    def _exists(self, path: str) -> bool:
        return self.fs.get_file_info(path).type != pafs.FileType.NotFound

    def _children(self, path: str) -> list[pafs.FileInfo]:
        if self.fs.get_file_info(path).type != pafs.FileType.Directory:
            return []
        return self.fs.get_file_info(pafs.FileSelector(path, recursive=False))

    def names(self) -> list[str]:
        """Names of the datasets that have at least one published version."""
        return sorted(
            info.base_name
            for info in self._children(self.root)
            if info.type == pafs.FileType.Directory
            and not info.base_name.startswith(".")
            and self.versions(info.base_name)
        )

    def versions(self, name: str) -> list[Version]:
        """Published versions of ``name``, oldest first (staging folders are ignored)."""
        found = []
        for info in self._children(self._join(check_name(name))):
            if info.type != pafs.FileType.Directory or not info.base_name.startswith("v"):
                continue
            try:
                version = Version.parse(info.base_name)
            except ValueError:
                continue
            if self._exists(f"{info.path}/meta/info.json"):
                found.append(version)
        return sorted(found)

    def resolve(self, ref: str | DatasetRef) -> DatasetRef:
        """Fill in the latest version when ``ref`` has none; check that the version exists."""
        ref = DatasetRef.parse(ref) if isinstance(ref, str) else ref
        versions = self.versions(ref.name)
        if not versions:
            known = ", ".join(self.names()) or "none"
            raise DatasetNotFoundError(
                f"dataset {ref.name!r} has no version in {self.uri} (datasets there: {known}). "
                f"Build it with: taskgrasp datasets build {ref.name}"
            )
        if ref.version is None:
            return DatasetRef(ref.name, versions[-1])
        if ref.version not in versions:
            have = ", ".join(str(v) for v in versions)
            raise DatasetNotFoundError(
                f"{ref} is not in {self.uri}; versions of {ref.name} there: {have}"
            )
        return ref

    def manifest(self, ref: str | DatasetRef) -> Manifest:
        """Read and parse ``meta/info.json`` of a version (latest when none is given)."""
        ref = self.resolve(ref)
        where = f"{self.version_path(ref.name, ref.version)}/meta/info.json"
        try:
            with self.fs.open_input_stream(where) as stream:
                text = stream.read().decode("utf-8")
        except (OSError, UnicodeDecodeError) as err:
            raise DatasetFormatError(f"cannot read {where}: {err}") from None
        manifest = Manifest.from_json(text, where)
        if (manifest.name, manifest.version) != (ref.name, str(ref.version)):
            raise DatasetFormatError(
                f"{where} describes {manifest.ref}, not {ref}: the folder was renamed or copied "
                "by hand; put it back under its own name"
            )
        return manifest

    # -- writing -----------------------------------------------------------------------------

    def write(
        self,
        name: str,
        version: str | Version,
        table: pa.Table,
        *,
        kind: str,
        provenance: Provenance,
        card: str | None = None,
        schema: pa.Schema | None = None,
        rows_per_file: int = ROWS_PER_FILE,
    ) -> Manifest:
        """Publish ``table`` as the new, immutable version ``name@version``.

        Parameters
        ----------
        name, version : str
            Identity of the new version. An existing version is never overwritten.
        table : pyarrow.Table
            The rows; must match ``schema`` exactly.
        kind : str
            The schema's key in :data:`taskgrasp.data.schemas.SCHEMAS` (an older ``major.minor``
            of a kind listed in ``SCHEMA_HISTORY`` takes its historic schema).
        provenance : Provenance
            How the rows were made; ``created_at`` is filled in when empty.
        card : str, optional
            Markdown dataset card, stored as ``meta/README.md``.
        schema : pyarrow.Schema, optional
            The contract for a kind that is not registered in ``SCHEMAS``.
        rows_per_file : int
            Rows per Parquet file.

        Returns
        -------
        Manifest
            The published manifest.
        """
        check_name(name)
        version = Version.parse(version) if isinstance(version, str) else version
        ref = f"{name}@{version}"
        expected = schema if schema is not None else schema_for(kind, version)
        if expected is None:
            raise DatasetSchemaError(
                f"{ref}: no schema is registered for kind {kind!r} (registered: "
                f"{', '.join(SCHEMAS)}); pass schema=... for a new kind"
            )
        check_table_schema(table, expected, ref)
        if rows_per_file < 1:
            raise ValueError(f"rows_per_file must be >= 1, got {rows_per_file}")
        final = self.version_path(name, version)
        if self._exists(f"{final}/meta/info.json"):
            raise DatasetExistsError(
                f"{ref} already exists at {final}; versions are immutable. Build a new "
                "version instead (e.g. --version with a higher number)"
            )
        if self._exists(final):
            raise DatasetExistsError(
                f"{final} holds an unfinished write of {ref} (no meta/info.json); delete that "
                "folder, then write the version again"
            )
        table = table.cast(expected)
        renames_atomically = isinstance(self.fs, pafs.LocalFileSystem)
        target = (  # where the files go: a staging folder, or in place on object stores
            self._join(name, f".staging-{version.folder}-{uuid.uuid4().hex[:12]}")
            if renames_atomically
            else final
        )
        try:
            data_files = self._write_data(target, table, rows_per_file)
            meta_files = []
            if card is not None:
                meta_files.append(self._write_bytes(target, "meta/README.md", card.encode()))
            provenance = (
                provenance if provenance.created_at else replace(provenance, created_at=_utc_now())
            )
            manifest = Manifest(
                name=name,
                version=str(version),
                kind=kind,
                schema=expected,
                num_rows=table.num_rows,
                data_files=tuple(data_files),
                meta_files=tuple(meta_files),
                digest=content_digest(expected, data_files),
                provenance=provenance,
            )
            self._write_bytes(target, "meta/info.json", manifest.to_json().encode())
            if renames_atomically:
                if self._exists(final):  # another writer published meanwhile
                    raise DatasetExistsError(f"{ref} was published by another writer meanwhile")
                self.fs.move(target, final)
        except BaseException:
            published = not renames_atomically and self._exists(f"{target}/meta/info.json")
            if self._exists(target) and not published:
                self.fs.delete_dir(target)
            raise
        return manifest

    def _write_bytes(self, folder: str, relpath: str, data: bytes | pa.Buffer) -> FileEntry:
        path = f"{folder}/{relpath}"
        self.fs.create_dir(path.rsplit("/", 1)[0], recursive=True)
        with self.fs.open_output_stream(path) as out:
            out.write(data)
        return FileEntry(path=relpath, sha256=_sha256(data), size=len(data))

    def _write_data(self, staging: str, table: pa.Table, rows_per_file: int) -> list[FileEntry]:
        entries = []
        starts = range(0, max(table.num_rows, 1), rows_per_file)
        for index, start in enumerate(starts):
            part = table.slice(start, rows_per_file)
            sink = pa.BufferOutputStream()
            pq.write_table(part, sink, **_PARQUET_OPTIONS)
            relpath = (
                f"data/chunk-{index // FILES_PER_CHUNK:03d}/file-{index % FILES_PER_CHUNK:03d}"
                ".parquet"
            )
            entry = self._write_bytes(staging, relpath, sink.getvalue())
            entries.append(replace(entry, rows=part.num_rows))
        return entries

    # -- reading and verifying ---------------------------------------------------------------

    def _read_checked(self, root: str, entry: FileEntry, verify: bool) -> pa.Buffer:
        path = f"{root}/{entry.path}"
        try:
            with self.fs.open_input_file(path) as handle:
                data = handle.read_buffer()
        except (OSError, FileNotFoundError) as err:
            raise DatasetIntegrityError(f"{path} cannot be read ({err})", path) from None
        if verify and data.size != entry.size:
            raise DatasetIntegrityError(
                f"{path} is {data.size} bytes, the manifest says {entry.size}: the file was "
                "truncated or replaced; restore it from a copy or rebuild the dataset",
                path,
            )
        return data

    def _parse(self, path: str, data: pa.Buffer, manifest: Manifest, columns) -> pa.Table:
        try:
            table = pq.read_table(pa.BufferReader(data), columns=columns)
        except (pa.ArrowException, OSError) as err:
            raise DatasetIntegrityError(
                f"{path} is not a readable Parquet file ({err}); restore it from a copy or "
                "rebuild the dataset",
                path,
            ) from None
        expected = manifest.schema
        if columns is not None:
            expected = pa.schema([expected.field(c) for c in columns])
        if not table.schema.equals(expected, check_metadata=False):
            raise DatasetSchemaError(
                f"{path} has schema ({table.schema}) but {manifest.ref} declares "
                f"({expected}); the file does not belong to this version"
            )
        return table

    def _check_manifest(self, manifest: Manifest, where: str) -> None:
        registered = schema_for(manifest.kind, manifest.version_obj)
        if registered is not None and not registered.equals(manifest.schema):
            raise DatasetSchemaError(
                f"{where}: {manifest.ref} has schema ({manifest.schema}) but this taskgrasp's "
                f"{manifest.kind!r} schema is ({registered}); rebuild it with this taskgrasp"
            )
        digest = content_digest(manifest.schema, list(manifest.data_files))
        if digest != manifest.digest:
            raise DatasetIntegrityError(
                f"{where}: the content digest {manifest.digest[:12]}... does not match its file "
                f"list ({digest[:12]}...): info.json was edited by hand",
                where,
            )

    def load(
        self, ref: str | DatasetRef, *, verify: bool = True, columns: list[str] | None = None
    ) -> pa.Table:
        """Read a version into one table.

        Parameters
        ----------
        ref : str or DatasetRef
            ``name`` (latest version) or ``name@1.2.3``.
        verify : bool
            Check each file's size and sha256 while it is parsed (default). A mismatch raises
            :class:`DatasetIntegrityError` naming the file.
        columns : list of str, optional
            Read only these columns (the whole file is still checksummed).

        Returns
        -------
        pyarrow.Table
            All rows in file order.
        """
        ref = self.resolve(ref)
        manifest = self.manifest(ref)
        root = self.version_path(ref.name, ref.version)
        if verify:
            self._check_manifest(manifest, f"{root}/meta/info.json")
        tables = []
        for entry in manifest.data_files:
            path = f"{root}/{entry.path}"
            data = self._read_checked(root, entry, verify)
            pending = _HASHER.submit(_sha256, data) if verify else None
            table = self._parse(path, data, manifest, columns)
            if pending is not None and pending.result() != entry.sha256:
                raise DatasetIntegrityError(
                    f"{path} fails its sha256 check (the file changed after {manifest.ref} was "
                    "published); restore it from a copy or rebuild the dataset",
                    path,
                )
            if verify and table.num_rows != entry.rows:
                raise DatasetIntegrityError(
                    f"{path} has {table.num_rows} rows, the manifest says {entry.rows}", path
                )
            tables.append(table)
        if not tables:
            return manifest.schema.empty_table()
        return pa.concat_tables(tables)

    def verify(self, ref: str | DatasetRef) -> Manifest:
        """Check every file of a version: checksums, sizes, rows, schema, no stray files.

        Returns
        -------
        Manifest
            The manifest, when everything checks out.

        Raises
        ------
        DatasetIntegrityError, DatasetSchemaError, DatasetFormatError
            Naming the first offending file.
        """
        ref = self.resolve(ref)
        manifest = self.manifest(ref)
        root = self.version_path(ref.name, ref.version)
        self.load(ref, verify=True)
        for entry in manifest.meta_files:
            path = f"{root}/{entry.path}"
            if _sha256(self._read_checked(root, entry, True)) != entry.sha256:
                raise DatasetIntegrityError(f"{path} fails its sha256 check", path)
        listed = {e.path for e in manifest.data_files + manifest.meta_files} | {"meta/info.json"}
        present = {
            info.path[len(root) + 1 :]
            for info in self.fs.get_file_info(pafs.FileSelector(root, recursive=True))
            if info.type == pafs.FileType.File
        }
        stray = sorted(present - listed)
        if stray:
            path = f"{root}/{stray[0]}"
            raise DatasetIntegrityError(
                f"{path} is not part of {manifest.ref} (files not in the manifest: {stray}); "
                "remove it, or build a new version that includes it",
                path,
            )
        return manifest
