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

import contextlib
import datetime as _dt
import errno
import hashlib
import os
import re
import signal
import socket
import threading
import uuid
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path

import pyarrow as pa
import pyarrow.fs as pafs
import pyarrow.parquet as pq

from .errors import (
    DatasetError,
    DatasetExistsError,
    DatasetFormatError,
    DatasetIntegrityError,
    DatasetNotFoundError,
    DatasetSchemaError,
    DatasetStoreError,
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


def _is_name(text: str) -> bool:
    try:
        check_name(text)
    except ValueError:
        return False
    return True


def _is_version(text: str) -> bool:
    try:
        Version.parse(text)
    except ValueError:
        return False
    return text.startswith("v")


def _utc_now() -> str:
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")


#: Timeouts of URI stores, so an unreachable endpoint fails in seconds instead of hanging.
URI_CONNECT_TIMEOUT_S, URI_REQUEST_TIMEOUT_S, URI_RETRY_LIMIT_S = 3.0, 10.0, 3.0
_URI_SCHEMES = ("file", "s3", "gs", "gcs")

_FIXES = {
    errno.ENOSPC: "the disk is full: free space or point --root / TASKGRASP_DATASETS elsewhere",
    errno.EDQUOT: "the disk quota is exceeded: free space or point --root elsewhere",
    errno.EROFS: "the store is read-only: point --root / TASKGRASP_DATASETS to a writable folder",
    errno.EACCES: "no permission: point --root / TASKGRASP_DATASETS to a folder you may write",
    errno.EPERM: "no permission: point --root / TASKGRASP_DATASETS to a folder you may write",
    errno.ENOTDIR: "a path of the store is a file, not a folder: give --root a folder",
    errno.EEXIST: "a file is in the way: give --root a folder",
}


def _io_error(err: OSError, path: str, action: str, fix: str | None = None) -> DatasetStoreError:
    """One line naming the path, the cause and the fix of an I/O failure."""
    fix = fix or _FIXES.get(err.errno, "check the path, its permissions and free space")
    cause = " ".join((err.strerror or str(err)).split())
    if len(cause) > 240:  # remote stores answer with pages of retry diagnostics
        cause = cause[:237] + "..."
    return DatasetStoreError(f"cannot {action} {path}: {cause} ({fix})")


def _filesystem_from_uri(uri: str) -> tuple[pafs.FileSystem, str]:
    """The pyarrow filesystem of ``uri``, with connect/request timeouts on S3 and GCS.

    Other schemes (hdfs://, ...) are refused: their calls cannot be bounded in time.
    """
    scheme = uri.split("://", 1)[0].lower()
    if scheme not in _URI_SCHEMES:
        raise DatasetStoreError(
            f"store URI {uri}: taskgrasp cannot bound the time a {scheme}:// call may take; "
            f"use a local folder or one of {', '.join(s + '://' for s in _URI_SCHEMES)}"
        )
    try:
        fs, path = pafs.FileSystem.from_uri(uri)
    except (pa.ArrowException, OSError, ValueError) as err:
        first = str(err).splitlines()[0] if str(err) else type(err).__name__
        raise DatasetStoreError(
            f"store URI {uri} is not usable ({first}); give a folder or a URI such as "
            "s3://bucket/prefix?endpoint_override=host:9000"
        ) from None
    if isinstance(fs, pafs.S3FileSystem):
        options = fs.__reduce__()[1][0]
        retry = pafs.AwsStandardS3RetryStrategy(max_attempts=2)
        fs = pafs.S3FileSystem(
            **{
                **options,
                "connect_timeout": URI_CONNECT_TIMEOUT_S,
                "request_timeout": URI_REQUEST_TIMEOUT_S,
            },
            retry_strategy=retry,
        )
    elif type(fs).__name__ == "GcsFileSystem":
        options = fs.__reduce__()[1][0]
        limit = _dt.timedelta(seconds=URI_RETRY_LIMIT_S)
        fs = type(fs)(**{**options, "retry_time_limit": limit})
    return fs, path


def _owner_tag() -> str:
    """``<host>-<pid>`` of this process: staging folders carry it so ``clean`` can tell
    a live writer's folder from a dead one's."""
    return f"{socket.gethostname()}-{os.getpid()}"


_STAGING = re.compile(r"\.staging-v[0-9.]+-(?:(?P<host>.+)-(?P<pid>\d+)-)?[0-9a-f]{12}")


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def staging_owner(folder_name: str) -> tuple[str | None, int | None, bool]:
    """``(host, pid, alive)`` of the writer of a staging folder (alive: it may still write).

    A folder of another host counts as alive (its process cannot be checked from here); a
    folder written before the owner was recorded counts as dead.
    """
    match = _STAGING.fullmatch(folder_name)
    if match is None or match["host"] is None:
        return None, None, False
    host, pid = match["host"], int(match["pid"])
    if host != socket.gethostname():
        return host, pid, True
    return host, pid, _pid_alive(pid)


class _Terminated(BaseException):
    """SIGTERM arrived while a version was being written."""


@contextlib.contextmanager
def _sigterm_cleans_up():
    """While writing, turn SIGTERM into an exception so the write's cleanup runs; then
    deliver the signal again to the handler that was installed before."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.getsignal(signal.SIGTERM)
    if previous in (signal.SIG_IGN, None):
        yield
        return

    def terminated(signum, frame):
        raise _Terminated()

    signal.signal(signal.SIGTERM, terminated)
    try:
        yield
    except _Terminated:
        signal.signal(signal.SIGTERM, previous)
        signal.raise_signal(signal.SIGTERM)  # the default action ends the process here
        raise DatasetStoreError("SIGTERM while writing; nothing was published") from None
    finally:
        signal.signal(signal.SIGTERM, previous)


def _fsync_path(path: str, directory: bool = False) -> None:
    fd = os.open(path, os.O_RDONLY | (os.O_DIRECTORY if directory else 0))
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_tree(folder: str) -> None:
    """fsync every folder under ``folder`` (bottom up) and ``folder`` itself (local disk)."""
    for dirpath, _, _ in sorted(os.walk(folder), key=lambda w: -len(w[0])):
        _fsync_path(dirpath, directory=True)


@dataclass(frozen=True)
class StoreEntry:
    """One folder found by :meth:`DatasetStore.survey`.

    ``state`` is ``ok`` (a published version whose manifest checks out), ``broken`` (a
    version whose ``info.json`` is unreadable, garbled, edited or describes another version),
    ``incomplete`` (a version folder without ``meta/info.json``), ``leftover`` (a staging
    folder; ``owner_alive`` says whether its writer may still run) or ``foreign`` (a folder
    that is no dataset, e.g. ``lost+found``). ``detail`` says why.
    """

    path: str
    label: str
    state: str
    detail: str = ""
    manifest: Manifest | None = None
    owner_alive: bool = False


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
            self.fs, self.root = _filesystem_from_uri(root)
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
        try:
            if self.fs.get_file_info(path).type != pafs.FileType.Directory:
                return []
            return self.fs.get_file_info(pafs.FileSelector(path, recursive=False))
        except OSError as err:
            raise _io_error(err, path, "list") from None

    def check_root(self) -> None:
        """Raise :class:`DatasetStoreError` if the store root exists but is not a folder."""
        try:
            kind = self.fs.get_file_info(self.root).type
        except OSError as err:
            fix = "check the endpoint, the network and the credentials, or use a local --root"
            raise _io_error(err, self.uri, "reach the store", fix) from None
        if kind not in (pafs.FileType.Directory, pafs.FileType.NotFound):
            raise DatasetStoreError(
                f"the store {self.uri} is a file, not a folder; give --root (or "
                "TASKGRASP_DATASETS) a folder"
            )

    def check_writable(self, name: str) -> None:
        """Create ``<root>/<name>/`` and a probe file in it, so an unwritable store fails
        before minutes of generating rows. Raises :class:`DatasetStoreError` naming the path."""
        self.check_root()
        folder = self._join(check_name(name))
        probe = f"{folder}/.probe-{_owner_tag()}"
        try:
            self.fs.create_dir(folder, recursive=True)
            with self.fs.open_output_stream(probe) as out:
                out.write(b"probe")
            self.fs.delete_file(probe)
        except OSError as err:
            raise _io_error(err, folder, "write to") from None

    def names(self) -> list[str]:
        """Names of the datasets that have at least one published version (folders that are
        no dataset name, e.g. ``lost+found``, are skipped; :meth:`survey` reports them)."""
        return sorted(
            info.base_name
            for info in self._children(self.root)
            if info.type == pafs.FileType.Directory
            and _is_name(info.base_name)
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

    def survey(self) -> list[StoreEntry]:
        """Every folder of the store with its state, without failing on damage.

        Checks each published version's manifest (format, manifest checksum, row counts,
        content digest, schema) but reads no data file; ``verify`` reads them.

        Returns
        -------
        list of StoreEntry
            Sorted by path.
        """
        self.check_root()
        entries = []
        for info in self._children(self.root):
            if info.type != pafs.FileType.Directory or info.base_name.startswith("."):
                continue
            if not _is_name(info.base_name):
                entries.append(
                    StoreEntry(info.path, info.base_name, "foreign", "not a dataset name; skipped")
                )
                continue
            entries.extend(self._survey_dataset(info.base_name))
        return sorted(entries, key=lambda e: e.path)

    def _survey_dataset(self, name: str) -> list[StoreEntry]:
        entries = []
        for info in self._children(self._join(name)):
            if info.type != pafs.FileType.Directory:
                continue  # e.g. the dataset card README.md beside the versions
            folder = info.base_name
            if folder.startswith(".staging-"):
                host, pid, alive = staging_owner(folder)
                owner = f"writer {host} pid {pid}" if host else "writer not recorded"
                state = "running" if alive else "gone"
                entries.append(
                    StoreEntry(
                        info.path,
                        f"{name}/{folder}",
                        "leftover",
                        f"staging folder ({owner}, {state})",
                        owner_alive=alive,
                    )
                )
            elif _is_version(folder):
                entries.append(self._survey_version(name, Version.parse(folder), info.path))
            elif not folder.startswith("."):
                entries.append(
                    StoreEntry(
                        info.path,
                        f"{name}/{folder}",
                        "foreign",
                        "not a version folder (vMAJOR.MINOR.PATCH); skipped",
                    )
                )
        return entries

    def _survey_version(self, name: str, version: Version, path: str) -> StoreEntry:
        label = f"{name}@{version}"
        if not self._exists(f"{path}/meta/info.json"):
            return StoreEntry(
                path,
                label,
                "incomplete",
                "no meta/info.json: an unfinished "
                "write, or info.json was deleted; restore it or remove the folder",
            )
        try:
            manifest = self._read_manifest(DatasetRef(name, version))
            self._check_manifest(manifest, f"{path}/meta/info.json")
        except (DatasetError, OSError) as err:
            return StoreEntry(path, label, "broken", str(err))
        return StoreEntry(path, label, "ok", manifest=manifest)

    def clean(self, *, dry_run: bool = True) -> list[tuple[StoreEntry, str]]:
        """Remove staging folders whose writer is gone (kill -9, power cut).

        A staging folder whose writer still runs on this host, or was written on another host,
        is kept. Incomplete version folders are reported, never removed: their data may be
        recoverable by restoring ``meta/info.json``.

        Parameters
        ----------
        dry_run : bool
            Only say what would be removed (default).

        Returns
        -------
        list of (StoreEntry, str)
            Each leftover or incomplete folder and what was (or would be) done with it.
        """
        done = []
        for entry in self.survey():
            if entry.state == "leftover" and not entry.owner_alive:
                if not dry_run:
                    try:
                        self.fs.delete_dir(entry.path)
                    except OSError as err:
                        raise _io_error(err, entry.path, "remove") from None
                done.append((entry, "would remove" if dry_run else "removed"))
            elif entry.state == "leftover":
                done.append((entry, "kept (its writer may still run)"))
            elif entry.state == "incomplete":
                done.append((entry, "kept (restore meta/info.json or remove it by hand)"))
        return done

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
        return self._read_manifest(self.resolve(ref))

    def _read_manifest(self, ref: DatasetRef) -> Manifest:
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
        self.check_writable(name)
        with _sigterm_cleans_up():
            return self._write_version(
                name, version, table, expected, kind, provenance, card, rows_per_file
            )

    def next_version(self, name: str, series: tuple[int, int]) -> Version:
        """The first unused ``major.minor.N`` of ``name`` in ``series = (major, minor)``."""
        patches = [v.patch for v in self.versions(name) if (v.major, v.minor) == tuple(series)]
        return Version(*series, max(patches) + 1 if patches else 0)

    def write_next(
        self, name: str, series: tuple[int, int], table: pa.Table, *, attempts: int = 5, **kwargs
    ) -> Manifest:
        """:meth:`write` ``table`` as the next free version of ``name`` in ``series``.

        Writers running at once (a sweep) may pick the same number: the loser takes the next
        one, up to ``attempts`` times. ``kwargs`` are those of :meth:`write`.
        """
        for attempt in range(attempts):
            try:
                return self.write(name, self.next_version(name, series), table, **kwargs)
            except DatasetExistsError:
                if attempt == attempts - 1:
                    raise

    def _write_version(self, name, version, table, expected, kind, provenance, card, rows_per_file):
        ref, final = f"{name}@{version}", self.version_path(name, version)
        renames_atomically = isinstance(self.fs, pafs.LocalFileSystem)
        target = (  # where the files go: a staging folder, or in place on object stores
            self._join(name, f".staging-{version.folder}-{_owner_tag()}-{uuid.uuid4().hex[:12]}")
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
                self._publish(target, final, ref)
        except BaseException as err:
            published = not renames_atomically and self._exists(f"{target}/meta/info.json")
            if self._exists(target) and not published:
                self.fs.delete_dir(target)
            if isinstance(err, OSError):
                raise _io_error(err, target, f"write {ref} to") from None
            raise
        return manifest

    def _publish(self, staging: str, final: str, ref: str) -> None:
        """fsync the staged files' folders, rename the staging folder to ``final``, fsync the
        parent; a rename that loses a race with another writer is reported as existing."""
        _fsync_tree(staging)
        if self._exists(final):  # another writer published meanwhile
            raise DatasetExistsError(
                f"{ref} already exists at {final}: another writer "
                "published it meanwhile; nothing of this write was kept"
            )
        try:
            os.rename(staging, final)
        except OSError as err:
            if self._exists(f"{final}/meta/info.json"):
                raise DatasetExistsError(
                    f"{ref} already exists at {final}: another writer published it meanwhile; "
                    "nothing of this write was kept"
                ) from None
            raise _io_error(err, final, f"publish {ref} as") from None
        _fsync_path(final.rsplit("/", 1)[0], directory=True)

    def _write_bytes(self, folder: str, relpath: str, data: bytes | pa.Buffer) -> FileEntry:
        path = f"{folder}/{relpath}"
        self.fs.create_dir(path.rsplit("/", 1)[0], recursive=True)
        if isinstance(self.fs, pafs.LocalFileSystem):
            with open(path, "wb") as out:  # a local file is fsynced before it is published
                out.write(memoryview(data))
                out.flush()
                os.fsync(out.fileno())
        else:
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
