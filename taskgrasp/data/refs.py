"""Dataset identities: ``name@MAJOR.MINOR.PATCH``."""

from __future__ import annotations

import re
from dataclasses import dataclass

#: Matched with ``fullmatch`` (``$`` alone would accept a trailing newline).
_NAME = re.compile(r"[a-z][a-z0-9_]{0,63}")
_VERSION = re.compile(r"v?(\d+)\.(\d+)\.(\d+)")


@dataclass(frozen=True, order=True)
class Version:
    """A semantic version ``MAJOR.MINOR.PATCH`` of a dataset."""

    major: int
    minor: int
    patch: int

    @classmethod
    def parse(cls, text: str) -> Version:
        """Parse ``"1.2.3"`` (a leading ``v`` is accepted, as in the folder names)."""
        match = _VERSION.fullmatch(str(text))
        if match is None:
            raise ValueError(
                f"dataset version {text!r} is not MAJOR.MINOR.PATCH; write it like 1.0.0"
            )
        return cls(*(int(part) for part in match.groups()))

    def __str__(self) -> str:
        return f"{self.major}.{self.minor}.{self.patch}"

    @property
    def folder(self) -> str:
        """The version's folder name, ``v1.2.3``."""
        return f"v{self}"


def check_name(name: str) -> str:
    """Return ``name`` if it is a valid dataset name, else raise a ValueError saying why."""
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise ValueError(
            f"dataset name {name!r} is not valid: use lower-case letters, digits and "
            "underscores, starting with a letter (e.g. glove_trajectories)"
        )
    return name


@dataclass(frozen=True)
class DatasetRef:
    """A dataset name with an optional version (``None`` = the latest)."""

    name: str
    version: Version | None = None

    @classmethod
    def parse(cls, text: str) -> DatasetRef:
        """Parse ``"name"`` or ``"name@1.2.3"``."""
        name, sep, version = str(text).strip().partition("@")
        check_name(name)
        if sep and not version:
            raise ValueError(f"{text!r} has an '@' but no version; write NAME@1.0.0 or NAME")
        return cls(name, Version.parse(version) if version else None)

    def __str__(self) -> str:
        return self.name if self.version is None else f"{self.name}@{self.version}"
