"""Fingerprints of what an experiment run depends on (no MLflow here; ``_tracking`` stores them).

A run's fingerprint is a sha256 over five parts, each hashed on its own so a mismatch can say
which part changed:

- ``config``: the fully composed, resolved config (after every override), as canonical JSON,
  without the keys that say where to log or whether to run (:data:`NOT_INPUTS`);
- ``code``: the bytes of every file under :data:`CODE_FOLDERS` that git tracks or would track
  (untracked files not ignored count too), read from the working copy, so uncommitted edits
  count; outside a git checkout, every file of those folders except caches;
- ``packages``: the Python version and the installed versions of taskgrasp's declared
  dependencies (numpy, scipy, pybullet, pin, trimesh, scikit-learn, ...);
- ``files``: the bytes of the files and folders the config names outside the code folders
  (e.g. ``objects_dir=../shared/meshes/ocrtoc``, relative to the project root);
- ``datasets``: the content digest of every dataset version the run read, and of each default
  recipe version (``conf/dataset/*.yaml``: the planner reads those without being told).

Content, not the commit id: a commit that changes none of these files keeps the fingerprint,
and an edit that is not committed yet changes it.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
import subprocess
import sys
from collections.abc import Iterator, Mapping
from importlib import metadata
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf

from taskgrasp import paths

#: Folders whose files are the code of a run (relative to the project root).
CODE_FOLDERS = ("taskgrasp", "experiments", "conf", "data")
#: Top-level config keys that are not inputs of the computation.
NOT_INPUTS = ("tracking", "skip_unchanged")
#: Packages always listed (taskgrasp's declared dependencies are added to these).
KEY_PACKAGES = ("numpy", "scipy", "pybullet", "pin", "trimesh", "scikit-learn", "pandas", "pyarrow")
#: A folder named by the config with more files than this is not hashed: the run is never reused.
MAX_FOLDER_FILES = 10_000
UNHASHABLE = "unhashable"


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _canonical(value: Any) -> str:
    """Canonical JSON (sorted keys; non-finite floats spelled out, as JSON has none)."""

    def clean(node: Any) -> Any:
        if isinstance(node, Mapping):
            return {str(k): clean(v) for k, v in node.items()}
        if isinstance(node, list | tuple):
            return [clean(v) for v in node]
        if isinstance(node, float) and not math.isfinite(node):
            return f"float:{node}"
        return node

    return json.dumps(clean(value), sort_keys=True, separators=(",", ":"), default=str)


def config_part(resolved: Mapping[str, Any]) -> str:
    """sha256 of a resolved config without the keys of :data:`NOT_INPUTS`."""
    return _sha256(_canonical({k: v for k, v in resolved.items() if k not in NOT_INPUTS}).encode())


def _code_files(root: Path, folders: tuple[str, ...]) -> list[Path]:
    """The files of ``folders`` git tracks or would track; every non-cache file without git."""
    try:
        listed = subprocess.run(
            ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard", "--", *folders],
            cwd=root, capture_output=True, check=True,
        ).stdout  # fmt: skip
        names = sorted({n for n in listed.decode().split("\0") if n})
        return [root / n for n in names if (root / n).is_file()]  # deleted files are gone
    except (OSError, subprocess.CalledProcessError):
        files = (p for f in folders if (root / f).is_dir() for p in (root / f).rglob("*"))
        return sorted(
            p for p in files if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc"
        )


def code_part(root: Path | None = None, folders: tuple[str, ...] = CODE_FOLDERS) -> str:
    """sha256 over the relative path and the bytes of every code file (working copy).

    Parameters
    ----------
    root : Path, optional
        The project root (default :func:`taskgrasp.paths.project_root`).
    folders : tuple of str
        Folders relative to ``root`` (default :data:`CODE_FOLDERS`).
    """
    root = root or paths.project_root()
    digest = hashlib.sha256()
    for path in _code_files(root, folders):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(_sha256(path.read_bytes()).encode() + b"\n")
    return digest.hexdigest()


def package_versions(extra: tuple[str, ...] = KEY_PACKAGES) -> dict[str, str]:
    """``{distribution: version}`` of Python, ``extra`` and taskgrasp's declared dependencies.

    A package that is not installed is listed as ``"absent"``.
    """
    names = set(extra)
    try:
        for requirement in metadata.requires("taskgrasp") or ():
            if "extra ==" not in requirement:
                names.add(re.match(r"[A-Za-z0-9_.\-]+", requirement).group(0))
    except metadata.PackageNotFoundError:
        pass
    versions = {"python": sys.version.split()[0]}
    for name in sorted(names):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "absent"
    return versions


def packages_part(versions: Mapping[str, str] | None = None) -> str:
    """sha256 of :func:`package_versions` (or of ``versions``)."""
    return _sha256(_canonical(dict(versions or package_versions())).encode())


def _strings(node: Any) -> Iterator[str]:
    if isinstance(node, Mapping):
        for value in node.values():
            yield from _strings(value)
    elif isinstance(node, list | tuple):
        for value in node:
            yield from _strings(value)
    elif isinstance(node, str):
        yield node


def named_paths(resolved: Mapping[str, Any], root: Path | None = None) -> list[Path]:
    """Existing files and folders named by the config's string values, outside the code folders.

    A value counts when it contains a ``/`` and names an existing path (relative values are
    read from the project root, as the experiments do). The root itself and paths inside
    :data:`CODE_FOLDERS` (hashed as code) are left out.
    """
    root = (root or paths.project_root()).resolve()
    code = [root / f for f in CODE_FOLDERS]
    found = set()
    for key, value in resolved.items():
        if key in NOT_INPUTS:
            continue
        for text in _strings(value):
            if "/" not in text or "://" in text or "\n" in text:
                continue
            path = (root / text).resolve()
            if not path.exists() or path in (root, Path("/")):
                continue
            if any(path == c or c in path.parents for c in code):
                continue
            found.add(path)
    return sorted(found)


def files_part(resolved: Mapping[str, Any], root: Path | None = None) -> str:
    """sha256 over the paths and bytes of what :func:`named_paths` finds.

    Returns :data:`UNHASHABLE` when a named folder holds more than :data:`MAX_FOLDER_FILES`
    files (such a run is never reused).
    """
    digest = hashlib.sha256()
    for path in named_paths(resolved, root):
        if path.is_dir():
            files = []
            for entry in path.rglob("*"):
                if entry.is_file():
                    files.append(entry)
                    if len(files) > MAX_FOLDER_FILES:
                        return UNHASHABLE
            files.sort()
        else:
            files = [path]
        for file in files:
            digest.update(str(file).encode() + b"\0" + _sha256(file.read_bytes()).encode() + b"\n")
    return digest.hexdigest()


def recipe_refs(conf: Path | None = None) -> list[str]:
    """``name@version`` of every default dataset recipe (``conf/dataset/*.yaml``)."""
    folder = (conf or paths.conf_dir()) / "dataset"
    refs = []
    for path in sorted(folder.glob("*.yaml")):
        recipe = OmegaConf.load(path)
        refs.append(f"{recipe.name}@{recipe.version}")
    return refs


def datasets_part(digests: Mapping[str, str]) -> str:
    """sha256 of ``{name@version: content digest}`` (``"absent"`` for a missing version)."""
    return _sha256(_canonical(dict(digests)).encode())


PARTS = ("config", "code", "packages", "files", "datasets")


def combine(parts: Mapping[str, str]) -> str | None:
    """The fingerprint of the five :data:`PARTS` (None when one is :data:`UNHASHABLE`).

    Raises
    ------
    KeyError
        When a part is missing.
    """
    values = [parts[name] for name in PARTS]
    if UNHASHABLE in values:
        return None
    return _sha256("\n".join(f"{n}={v}" for n, v in zip(PARTS, values, strict=True)).encode())


def fingerprint(
    resolved: Mapping[str, Any],
    dataset_digests: Mapping[str, str],
    code: str,
    packages: Mapping[str, str],
    files: str = "",
) -> str | None:
    """The fingerprint of a run from its inputs (the pure form, used by the tests).

    Parameters
    ----------
    resolved : mapping
        The resolved config.
    dataset_digests : mapping
        ``{name@version: content digest}`` of every dataset read.
    code : str
        :func:`code_part` of the source.
    packages : mapping
        ``{distribution: version}``.
    files : str
        :func:`files_part` of the files the config names.

    Returns
    -------
    str or None
        64 hex digits; None when ``files`` is :data:`UNHASHABLE`.
    """
    return combine(
        {
            "config": config_part(resolved),
            "code": code,
            "packages": packages_part(packages),
            "files": files,
            "datasets": datasets_part(dataset_digests),
        }
    )
