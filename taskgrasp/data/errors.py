"""Exceptions of the dataset store. Each message names the thing, what was expected and the fix."""

from __future__ import annotations


class DatasetError(Exception):
    """Base class of every dataset-store error (a user-facing problem, not a bug)."""


class DatasetNotFoundError(DatasetError):
    """A dataset name or version does not exist in the store."""


class DatasetExistsError(DatasetError):
    """A version that already exists was written again (versions are immutable)."""


class DatasetSchemaError(DatasetError):
    """A table or file does not match the dataset's schema."""


class DatasetFormatError(DatasetError):
    """``meta/info.json`` is missing, unreadable or written in another format version."""


class DatasetIntegrityError(DatasetError):
    """A file's checksum, size or row count differs from the manifest.

    Attributes
    ----------
    path : str
        The offending file.
    """

    def __init__(self, message: str, path: str):
        super().__init__(message)
        self.path = path


class RecipeError(DatasetError):
    """A dataset recipe (``conf/dataset/<name>.yaml``) is missing, does not parse or is invalid."""


class DatasetStoreError(DatasetError, OSError):
    """The store itself cannot be used: an I/O error (read-only, disk full, not a folder, an
    unreachable URI store); the message names the path and the fix."""


class UnverifiedManifestWarning(UserWarning):
    """A version written before ``manifest_sha256`` existed: its provenance and counts are not
    covered by a checksum."""
